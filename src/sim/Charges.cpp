// Connected explosive charges by union-find over a uniform cell grid (see Charges.hpp).
#include "sim/Charges.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "core/UnionFind.hpp"

namespace blastsph {

namespace {

struct CellHash {
    std::size_t operator()(const Eigen::Vector3i& c) const {
        return static_cast<std::size_t>(c[0]) * 73856093u ^ static_cast<std::size_t>(c[1]) * 19349663u ^
               static_cast<std::size_t>(c[2]) * 83492791u;
    }
};

}  // namespace

void forEachLink(const std::vector<Vec3>& x, const std::vector<double>& spacing, const std::vector<bool>& isMember,
                 double linkFactor, const std::function<void(std::size_t, std::size_t)>& f) {
    const std::size_t n = x.size();
    double maxSpacing = 0;
    for (std::size_t a = 0; a < n; ++a)
        if (isMember[a]) maxSpacing = std::max(maxSpacing, spacing[a]);
    if (maxSpacing == 0) return;
    // cells of side linkFactor * maxSpacing: every link lies within one cell of its ends
    const double cell = linkFactor * maxSpacing;
    auto cellOf = [&](const Vec3& p) {
        return Eigen::Vector3i(static_cast<int>(std::floor(p[0] / cell)), static_cast<int>(std::floor(p[1] / cell)),
                               static_cast<int>(std::floor(p[2] / cell)));
    };
    std::unordered_map<Eigen::Vector3i, std::vector<std::size_t>, CellHash> cells;
    for (std::size_t a = 0; a < n; ++a)
        if (isMember[a]) cells[cellOf(x[a])].push_back(a);
    for (std::size_t a = 0; a < n; ++a) {
        if (!isMember[a]) continue;
        const Eigen::Vector3i c = cellOf(x[a]);
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const auto it = cells.find(c + Eigen::Vector3i(dx, dy, dz));
                    if (it == cells.end()) continue;
                    for (std::size_t b : it->second) {
                        if (b <= a) continue;
                        const double link = linkFactor * std::max(spacing[a], spacing[b]);
                        if ((x[a] - x[b]).squaredNorm() <= link * link * (1 + 1e-12)) f(a, b);
                    }
                }
    }
}

std::vector<int> explosiveCharges(const std::vector<Vec3>& x, const std::vector<double>& spacing,
                                  const std::vector<bool>& isExplosive, double linkFactor) {
    const std::size_t n = x.size();
    std::vector<int> charge(n, -1);
    UnionFind uf(n);
    forEachLink(x, spacing, isExplosive, linkFactor, [&](std::size_t a, std::size_t b) { uf.unite(a, b); });
    std::vector<int> number(n, -1);
    int next = 0;
    for (std::size_t a = 0; a < n; ++a) {
        if (!isExplosive[a]) continue;
        const std::size_t root = uf.find(a);  // the smallest index of the charge: seen first
        if (number[root] < 0) number[root] = next++;
        charge[a] = number[root];
    }
    return charge;
}

std::vector<BlastHole> blastHoles(const std::vector<Vec3>& x, const std::vector<double>& mass,
                                  const std::vector<double>& spacing, const std::vector<int>& chargeOf, int dim) {
    const int charges = chargeOf.empty() ? 0 : std::max(0, *std::max_element(chargeOf.begin(), chargeOf.end()) + 1);
    std::vector<BlastHole> holes(static_cast<std::size_t>(charges));
    std::vector<double> m(holes.size(), 0.0);
    for (std::size_t a = 0; a < x.size(); ++a)
        if (chargeOf[a] >= 0) {
            const auto c = static_cast<std::size_t>(chargeOf[a]);
            holes[c].centre += mass[a] * x[a];
            m[c] += mass[a];
        }
    for (std::size_t c = 0; c < holes.size(); ++c) holes[c].centre /= m[c];
    if (dim != 3) return holes;
    std::vector<Eigen::Matrix3d> cov(holes.size(), Eigen::Matrix3d::Zero());
    for (std::size_t a = 0; a < x.size(); ++a)
        if (chargeOf[a] >= 0) {
            const auto c = static_cast<std::size_t>(chargeOf[a]);
            const Vec3 r = x[a] - holes[c].centre;
            cov[c] += mass[a] * r * r.transpose();
        }
    std::vector<Vec3> axis(holes.size());
    for (std::size_t c = 0; c < holes.size(); ++c) {
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov[c] / m[c]);
        Vec3 e = eig.eigenvectors().col(2);  // eigenvalues ascend
        if (std::abs(e.z()) > BlastHole::kHorizontal) {
            if (e.z() < 0) e = -e;  // upwards
        } else {
            const double big = e.cwiseAbs().maxCoeff();
            for (int k = 0; k < 3; ++k)
                if (std::abs(e[k]) >= big - 1e-9) {  // horizontal: the first of the largest positive
                    if (e[k] < 0) e = -e;
                    break;
                }
        }
        for (int k = 0; k < 3; ++k)
            if (std::abs(e[k]) < 1e-12) e[k] = 0.0;  // round-off of a lattice-aligned charge (and no -0)
        axis[c] = e.normalized();
    }
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> sMin(holes.size(), inf), sMax(holes.size(), -inf), across(holes.size(), 0.0),
        dx(holes.size(), 0.0);
    for (std::size_t a = 0; a < x.size(); ++a)
        if (chargeOf[a] >= 0) {
            const auto c = static_cast<std::size_t>(chargeOf[a]);
            const Vec3 r = x[a] - holes[c].centre;
            const double s = r.dot(axis[c]);
            sMin[c] = std::min(sMin[c], s - 0.5 * spacing[a]);
            sMax[c] = std::max(sMax[c], s + 0.5 * spacing[a]);
            across[c] = std::max(across[c], (r - s * axis[c]).norm() + 0.5 * spacing[a]);
            dx[c] = std::max(dx[c], spacing[a]);
        }
    for (std::size_t c = 0; c < holes.size(); ++c) {
        const double half = 0.5 * (sMax[c] - sMin[c]);
        if (half > kElongated * across[c] && 2.0 * half >= kMinLayers * dx[c]) {
            holes[c].centre += 0.5 * (sMin[c] + sMax[c]) * axis[c];
            holes[c].axis = axis[c];
            holes[c].halfLength = half;
            holes[c].spacing = dx[c];
        }
    }
    return holes;
}

}  // namespace blastsph
