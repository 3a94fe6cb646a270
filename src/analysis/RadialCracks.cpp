// Radial cracks round a blast hole in a plane (Fragments.hpp, "Radial cracks"): damaged arcs on
// circles round the hole, linked from circle to circle into cracks, and where a crack reaches a
// free face (an exterior void). Internal to src/analysis: Fragments.cpp calls it per hole and
// plane layer.
#include "analysis/RadialCracks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/UnionFind.hpp"

namespace blastsph {
namespace {

constexpr double kPi = std::numbers::pi;

/// Nearest point within a radius, on a uniform cell list (cell count bounded like NeighborGrid).
class NearestPoint2 {
public:
    NearestPoint2(const std::vector<Eigen::Vector2d>& p, double cell) : p_(p) {
        Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = Eigen::Vector2d::Constant(-1e300);
        for (const auto& q : p_) { lo = lo.cwiseMin(q); hi = hi.cwiseMax(q); }
        if (p_.empty()) lo = hi = Eigen::Vector2d::Zero();
        cell_ = cell > 0.0 ? cell : 1.0;
        const double maxCells = 4.0 * static_cast<double>(p_.size()) + 64.0;
        while ((std::floor((hi[0] - lo[0]) / cell_) + 1) * (std::floor((hi[1] - lo[1]) / cell_) + 1) > maxCells)
            cell_ *= 1.25;
        origin_ = lo;
        nx_ = static_cast<long>(std::floor((hi[0] - lo[0]) / cell_)) + 1;
        ny_ = static_cast<long>(std::floor((hi[1] - lo[1]) / cell_)) + 1;
        start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
        std::vector<long> cellOf(p_.size());
        for (std::size_t i = 0; i < p_.size(); ++i) {
            cellOf[i] = cellIndex(cellCoord(p_[i][0], origin_[0], nx_), cellCoord(p_[i][1], origin_[1], ny_));
            ++start_[static_cast<std::size_t>(cellOf[i]) + 1];
        }
        for (std::size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
        items_.resize(p_.size());
        std::vector<long> fill(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < p_.size(); ++i) items_[static_cast<std::size_t>(fill[cellOf[i]]++)] = i;
    }

    /// Index of the nearest point with distance < rmax (ties: the lowest index), or -1.
    long nearest(const Eigen::Vector2d& q, double rmax) const {
        if (p_.empty()) return -1;
        const long reach = static_cast<long>(std::ceil(rmax / cell_));
        const long cx = static_cast<long>(std::floor((q[0] - origin_[0]) / cell_));
        const long cy = static_cast<long>(std::floor((q[1] - origin_[1]) / cell_));
        long best = -1;
        double best2 = rmax * rmax;
        for (long j = std::max(0L, cy - reach); j <= std::min(ny_ - 1, cy + reach); ++j)
            for (long i = std::max(0L, cx - reach); i <= std::min(nx_ - 1, cx + reach); ++i) {
                const long c = cellIndex(i, j);
                for (long s = start_[c]; s < start_[c + 1]; ++s) {
                    const std::size_t k = items_[static_cast<std::size_t>(s)];
                    const double r2 = (p_[k] - q).squaredNorm();
                    if (r2 < best2 || (r2 == best2 && best >= 0 && static_cast<long>(k) < best)) {
                        best2 = r2;
                        best = static_cast<long>(k);
                    }
                }
            }
        return best;
    }

private:
    long cellCoord(double v, double o, long n) const {
        return std::clamp(static_cast<long>(std::floor((v - o) / cell_)), 0L, n - 1);
    }
    long cellIndex(long i, long j) const { return i + nx_ * j; }

    const std::vector<Eigen::Vector2d>& p_;
    double cell_ = 1;
    Eigen::Vector2d origin_;
    long nx_ = 1, ny_ = 1;
    std::vector<long> start_;
    std::vector<std::size_t> items_;
};

/// Which points of the plane are exterior void: farther than hbar from every (solid) particle and
/// connected, through such points, to the edge of a square round the circles (a free face, an open
/// joint through the block), as opposed to a void enclosed by the rock (an opened crack). A raster
/// of cells of hbar/4 (coarser for a very large square), a cell empty when its centre is at least
/// hbar from every particle, flooded from the empty cells on the square's edge.
class ExteriorVoid {
public:
    ExteriorVoid(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
                 const Eigen::Vector2d& centre, double halfWidth, double hbar) {
        cell_ = 0.25 * hbar;
        while (std::pow(2.0 * halfWidth / cell_ + 3.0, 2) > 4e7) cell_ *= 1.5;
        n_ = static_cast<long>(std::ceil(2.0 * halfWidth / cell_)) + 3;
        origin_ = centre - Eigen::Vector2d::Constant(0.5 * static_cast<double>(n_) * cell_);
        std::vector<char> empty(static_cast<std::size_t>(n_ * n_), 1);
        const long reach = static_cast<long>(std::ceil(hbar / cell_));
        for (const auto* pts : {&a, &b})
            for (const Eigen::Vector2d& q : *pts) {
                const long ci = static_cast<long>(std::floor((q[0] - origin_[0]) / cell_));
                const long cj = static_cast<long>(std::floor((q[1] - origin_[1]) / cell_));
                for (long j = std::max(0L, cj - reach); j <= std::min(n_ - 1, cj + reach); ++j)
                    for (long i = std::max(0L, ci - reach); i <= std::min(n_ - 1, ci + reach); ++i)
                        if ((cellCentre(i, j) - q).squaredNorm() < hbar * hbar) empty[index(i, j)] = 0;
            }
        exterior_.assign(empty.size(), 0);
        std::vector<long> stack;
        auto seed = [&](long i, long j) {
            if (empty[index(i, j)] && !exterior_[index(i, j)]) {
                exterior_[index(i, j)] = 1;
                stack.push_back(i + n_ * j);
            }
        };
        for (long k = 0; k < n_; ++k) {
            seed(k, 0);
            seed(k, n_ - 1);
            seed(0, k);
            seed(n_ - 1, k);
        }
        while (!stack.empty()) {
            const long c = stack.back();
            stack.pop_back();
            const long i = c % n_, j = c / n_;
            if (i > 0) seed(i - 1, j);
            if (i + 1 < n_) seed(i + 1, j);
            if (j > 0) seed(i, j - 1);
            if (j + 1 < n_) seed(i, j + 1);
        }
    }
    /// Whether a point farther than hbar from every particle is exterior: its cell or one of the
    /// eight round it is. Its own cell alone is not enough: the cell's centre can lie within hbar
    /// of a particle while the point does not, and the void next to a face then read as enclosed
    /// by a sample's width, which made the damaged band along the face a crack that joined the
    /// cracks reaching it, depending on where the hole sat on the raster. A void enclosed by rock
    /// is at least 2 hbar of non-empty cells from the exterior, so a neighbour cannot reach it.
    bool at(const Eigen::Vector2d& q) const {
        const long i = static_cast<long>(std::floor((q[0] - origin_[0]) / cell_));
        const long j = static_cast<long>(std::floor((q[1] - origin_[1]) / cell_));
        for (long b = j - 1; b <= j + 1; ++b)
            for (long a = i - 1; a <= i + 1; ++a)
                if (a < 0 || b < 0 || a >= n_ || b >= n_ || exterior_[index(a, b)]) return true;
        return false;
    }

private:
    std::size_t index(long i, long j) const { return static_cast<std::size_t>(i + n_ * j); }
    Eigen::Vector2d cellCentre(long i, long j) const {
        return origin_ + cell_ * Eigen::Vector2d(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5);
    }
    double cell_ = 1;
    long n_ = 1;
    Eigen::Vector2d origin_;
    std::vector<char> exterior_;
};

struct Arc {
    double a0, a1;  ///< angular interval [a0, a1], a0 in [0, 2 pi), a1 > a0 (may pass 2 pi)
    int circle;
    bool face;      ///< borders a void run: the damaged rock reaches a free surface on this circle
};

/// A sample: the nearest of the hole's rock is intact or damaged; "outside" has none of it within
/// hbar but another solid particle (another hole's rock) or lies in a void enclosed by the rock;
/// "void" has no solid particle within hbar and is exterior (ExteriorVoid).
enum Sample : char { Intact = 0, Damaged = 1, Outside = 2, Void = 3 };

/// Damaged arcs on one circle (header: runs of damaged samples, short outside or void runs between
/// two damaged runs count as damaged, no arcs without an intact sample; an arc next to a void run
/// is a face arc), and the void runs left (voids, each with face = true).
void circleArcs(const std::vector<char>& s, double r, double hbar, int circle, std::vector<Arc>& out,
                std::vector<Arc>& voids) {
    const long M = static_cast<long>(s.size());
    long k0 = -1;
    for (long k = 0; k < M; ++k)
        if (s[k] == Intact) { k0 = k; break; }
    if (k0 < 0) return;
    struct Run { char state; long start, len; };
    std::vector<Run> runs;  // in the order starting at the intact sample k0 (so run 0 is intact)
    for (long k = 0; k < M; ++k) {
        const char st = s[(k0 + k) % M];
        if (runs.empty() || runs.back().state != st) runs.push_back({st, k, 1});
        else ++runs.back().len;
    }
    const double sampleArc = 2.0 * kPi * r / static_cast<double>(M);
    for (std::size_t i = 1; i + 1 < runs.size(); ++i)
        if ((runs[i].state == Outside || runs[i].state == Void) && runs[i - 1].state == Damaged &&
            runs[i + 1].state == Damaged && static_cast<double>(runs[i].len) * sampleArc <= 4.0 * hbar)
            runs[i].state = Damaged;
    auto angleOf = [&](long start) { return 2.0 * kPi * static_cast<double>((k0 + start) % M) / static_cast<double>(M); };
    auto span = [&](long len) { return 2.0 * kPi * static_cast<double>(len) / static_cast<double>(M); };
    for (const Run& run : runs)
        if (run.state == Void) voids.push_back({angleOf(run.start), angleOf(run.start) + span(run.len), circle, true});
    for (std::size_t i = 0; i < runs.size();) {
        if (runs[i].state != Damaged) { ++i; continue; }
        const long start = runs[i].start;
        const bool voidBefore = runs[i - 1].state == Void;  // i >= 1: run 0 is intact
        long len = 0;
        for (; i < runs.size() && runs[i].state == Damaged; ++i) len += runs[i].len;
        const bool voidAfter = i < runs.size() && runs[i].state == Void;  // after the last: run 0
        out.push_back({angleOf(start), angleOf(start) + span(len), circle, voidBefore || voidAfter});
    }
}

bool arcsOverlap(const Arc& a, const Arc& b, double tol) {
    for (double shift : {-2.0 * kPi, 0.0, 2.0 * kPi})
        if (a.a0 - tol < b.a1 + shift + tol && b.a0 + shift - tol < a.a1 + tol) return true;
    return false;
}

double midAngle(const Arc& a) {
    const double t = 0.5 * (a.a0 + a.a1);
    return std::atan2(std::sin(t), std::cos(t));
}

/// The cracks round the hole centred at c (in the locators' plane coordinates), out to dmax. rock
/// holds the hole's rock (damage rockDamage), others every other solid particle of the plane.
void radialCracks(HoleReport& hole, const Eigen::Vector2d& c, const std::vector<double>& rockDamage,
                  const NearestPoint2& rock, const NearestPoint2& others, const ExteriorVoid& exterior,
                  double dmax, double hbar, const FragmentOptions& opt) {
    const double rs = hole.crushedRadius + hbar, dr = 0.5 * hbar;
    std::vector<Arc> arcs, voids;
    std::vector<std::size_t> circleStart{0}, voidStart{0};
    std::vector<char> s;
    for (int j = 0;; ++j) {
        const double r = rs + j * dr;
        if (r > dmax) break;
        const long M = std::max(64L, static_cast<long>(std::ceil(2.0 * kPi * r / (0.25 * hbar))));
        s.assign(static_cast<std::size_t>(M), Outside);
        for (long k = 0; k < M; ++k) {
            const double t = 2.0 * kPi * (static_cast<double>(k) + 0.5) / static_cast<double>(M);
            const Eigen::Vector2d q = c + r * Eigen::Vector2d(std::cos(t), std::sin(t));
            if (const long b = rock.nearest(q, hbar); b >= 0)
                s[k] = rockDamage[static_cast<std::size_t>(b)] >= opt.damageThreshold ? Damaged : Intact;
            else if (others.nearest(q, hbar) < 0 && exterior.at(q))
                s[k] = Void;
        }
        circleArcs(s, r, hbar, j, arcs, voids);
        circleStart.push_back(arcs.size());
        voidStart.push_back(voids.size());
        hole.circleRadius.push_back(r);
        hole.circleArcs.push_back(static_cast<int>(circleStart[j + 1] - circleStart[j]));
    }
    // Cracks are the components of the linked interior (non-face) arcs. A face arc linked to one of
    // a crack's arcs, or a void run within two circles of one overlapping it, is where that crack
    // reaches a free surface (the second: a crack meeting an undamaged face). Face arcs link nothing
    // further, so a crack does not run on along a damaged face, nor do two cracks join through one.
    const int nCircles = static_cast<int>(hole.circleRadius.size());
    UnionFind uf(arcs.size());
    std::vector<long> faceCircle(arcs.size(), -1);  // per interior arc: the first face circle it links to
    auto touchFace = [&](std::size_t interior, const Arc& face) {
        if (faceCircle[interior] < 0 || face.circle < faceCircle[interior]) faceCircle[interior] = face.circle;
    };
    for (int j = 0; j < nCircles; ++j)
        for (int jj = j + 1; jj <= std::min(nCircles - 1, j + 2); ++jj) {
            const double tol = hbar / hole.circleRadius[j];
            for (std::size_t a = circleStart[j]; a < circleStart[j + 1]; ++a)
                for (std::size_t b = circleStart[jj]; b < circleStart[jj + 1]; ++b) {
                    if ((arcs[a].face && arcs[b].face) || !arcsOverlap(arcs[a], arcs[b], tol)) continue;
                    if (arcs[a].face) touchFace(b, arcs[a]);
                    else if (arcs[b].face) touchFace(a, arcs[b]);
                    else uf.unite(a, b);
                }
        }
    for (int j = 0; j < nCircles; ++j)
        for (int jj = std::max(0, j - 2); jj <= std::min(nCircles - 1, j + 2); ++jj) {
            if (jj == j) continue;
            const double tol = hbar / hole.circleRadius[std::min(j, jj)];
            for (std::size_t a = circleStart[j]; a < circleStart[j + 1]; ++a)
                for (std::size_t v = voidStart[jj]; v < voidStart[jj + 1]; ++v)
                    if (!arcs[a].face && arcsOverlap(arcs[a], voids[v], tol)) touchFace(a, voids[v]);
        }
    // Components: arcs are stored circle by circle, so the first arc met of a component lies on its
    // innermost circle; its outermost arc is the first one met on its largest circle.
    std::vector<long> inner(arcs.size(), -1), outer(arcs.size(), -1), face(arcs.size(), -1);
    for (std::size_t a = 0; a < arcs.size(); ++a) {
        if (arcs[a].face) continue;
        const std::size_t r = uf.find(a);
        if (inner[r] < 0) inner[r] = static_cast<long>(a);
        if (outer[r] < 0 || arcs[a].circle > arcs[outer[r]].circle) outer[r] = static_cast<long>(a);
        if (faceCircle[a] >= 0 && (face[r] < 0 || faceCircle[a] < face[r])) face[r] = faceCircle[a];
    }
    double sum = 0.0;
    for (std::size_t r = 0; r < arcs.size(); ++r) {
        if (inner[r] < 0) continue;
        const Arc& in = arcs[inner[r]];
        const Arc& out = arcs[outer[r]];
        RadialCrack crack;
        crack.rInner = hole.circleRadius[in.circle];
        crack.rOuter = hole.circleRadius[out.circle];
        crack.tipAngle = midAngle(out);
        crack.reachesFace = face[r] >= 0;
        if (crack.reachesFace) {
            crack.faceRadius = hole.circleRadius[static_cast<std::size_t>(face[r])];
            crack.rOuter = std::max(crack.rOuter, crack.faceRadius);
        }
        if (crack.rOuter - crack.rInner < opt.minCrackLength * hbar * (1.0 - 1e-12)) continue;
        crack.angle = midAngle(in);
        crack.fromCrushedZone = crack.rInner <= rs + hbar * (1.0 + 1e-12);
        crack.length = crack.fromCrushedZone ? crack.rOuter - hole.holeRadius : crack.rOuter - crack.rInner;
        if (crack.fromCrushedZone) {
            ++hole.crackCount;
            hole.cracksToFace += crack.reachesFace;
            sum += crack.length;
            hole.maxCrackLength = std::max(hole.maxCrackLength, crack.length);
        }
        hole.cracks.push_back(crack);
    }
    hole.meanCrackLength = hole.crackCount > 0 ? sum / hole.crackCount : 0.0;
    std::stable_sort(hole.cracks.begin(), hole.cracks.end(),
                     [](const RadialCrack& a, const RadialCrack& b) { return a.angle < b.angle; });
    hole.referenceRadius = std::max(1.5 * hole.crushedRadius, rs);
    const long jr = std::lround((hole.referenceRadius - rs) / dr);
    hole.arcsAtReference = jr >= 0 && jr < nCircles ? hole.circleArcs[static_cast<std::size_t>(jr)] : 0;
}

}  // namespace

void traceRadialCracks(HoleReport& hole, const Eigen::Vector2d& centre, const std::vector<Eigen::Vector2d>& rockX,
                       const std::vector<double>& rockDamage, const std::vector<Eigen::Vector2d>& others, double dmax,
                       double voidHalfWidth, double hbar, const FragmentOptions& opt) {
    radialCracks(hole, centre, rockDamage, NearestPoint2(rockX, hbar), NearestPoint2(others, hbar),
                 ExteriorVoid(rockX, others, centre, voidHalfWidth, hbar), dmax, hbar, opt);
}

}  // namespace blastsph
