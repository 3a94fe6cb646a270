// Fragments, crushed-zone radius and radial cracks of a damaged rock state. Definitions and units:
// see Fragments.hpp.
#include "analysis/Fragments.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "core/UnionFind.hpp"
#include "io/AtomicFile.hpp"
#include "sph/NeighborGrid.hpp"

namespace blastsph {
namespace {

constexpr double kPi = std::numbers::pi;

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

template <int D>
double volumeOf(const Particles<D>& P, std::size_t a) {
    return P.rho[a] > 0.0 && P.mass[a] > 0.0 ? P.mass[a] / P.rho[a] : 0.0;
}

/// Delta_a = (m/rho)^(1/D), h where the volume is undefined.
template <int D>
double spacingOf(const Particles<D>& P, std::size_t a) {
    const double V = volumeOf(P, a);
    return V > 0.0 ? std::pow(V, 1.0 / D) : P.h[a];
}

double equivalentDiameter(int dim, double size) {
    if (dim == 1) return size;
    if (dim == 2) return std::sqrt(4.0 * size / kPi);
    return std::cbrt(6.0 * size / kPi);
}

template <int D>
void checkInput(const Particles<D>& P, const FragmentOptions& opt) {
    const std::size_t n = P.x.size();
    const bool ok = P.v.size() == n && P.mass.size() == n && P.rho.size() == n && P.h.size() == n &&
                    P.damage.size() == n && P.material.size() == n && P.id.size() == n;
    if (!ok) throw std::invalid_argument("findFragments: x, v, mass, rho, h, damage, material, id differ in size");
    if (!opt.holeRadii.empty() && opt.holeRadii.size() != opt.holes.size())
        throw std::invalid_argument("findFragments: holeRadii must be empty or have one entry per hole");
    for (const BlastHole& h : opt.holes) {
        const bool compact = h.axis.isZero(0.0);
        if (!compact && !(D == 3 && std::abs(h.axis.norm() - 1.0) < 1e-9 && h.spacing > 0.0 && h.halfLength > h.spacing))
            throw std::invalid_argument("findFragments: a hole's axis must be 0 or, in 3D, a unit vector, with a "
                                        "positive spacing and a half-length longer than it");
    }
    if (!(opt.bondBlockRadius >= 0.0)) throw std::invalid_argument("findFragments: bondBlockRadius must be >= 0");
    if (opt.profilePlanes < 0) throw std::invalid_argument("findFragments: profilePlanes must be >= 0");
}

// ---------------------------------------------------------------------------------------------
// Crushed-zone radius (header: "Crushed-zone radius R_c").

struct RadialSample {
    double d, volume;
    bool crushed;
    double peak = 0;  ///< peak particle speed (0 where not known)
};

/// R_c of the header; toEdge: f never dropped below 0.5 (R_c is the farthest rock's distance).
double crushedRadius(const std::vector<RadialSample>& s, double rw, double hbar, bool& toEdge) {
    toEdge = false;
    if (s.empty()) return rw;
    std::vector<double> d(s.size()), all(s.size() + 1, 0.0), crushed(s.size() + 1, 0.0);
    for (std::size_t i = 0; i < s.size(); ++i) {
        d[i] = s[i].d;
        all[i + 1] = all[i] + s[i].volume;
        crushed[i + 1] = crushed[i] + (s[i].crushed ? s[i].volume : 0.0);
    }
    const double dmax = d.back();
    double rPrev = 0.0, fPrev = -1.0;  // fPrev < 0: no sample with f >= 0.5 yet
    for (long i = 0;; ++i) {
        const double r = rw + static_cast<double>(i) * 0.25 * hbar;
        if (r > dmax + hbar) break;
        const auto lo = std::lower_bound(d.begin(), d.end(), r - hbar) - d.begin();
        const auto hi = std::lower_bound(d.begin(), d.end(), r + hbar) - d.begin();
        const double va = all[hi] - all[lo];
        if (!(va > 0.0)) continue;
        const double f = (crushed[hi] - crushed[lo]) / va;
        if (f < 0.5) return fPrev < 0.0 ? rw : rPrev + (r - rPrev) * (fPrev - 0.5) / (fPrev - f);
        rPrev = r;
        fPrev = f;
    }
    toEdge = fPrev >= 0.0;
    return std::max(rw, dmax);
}

// ---------------------------------------------------------------------------------------------
// Radial cracks (header: "Radial cracks"), 2D.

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

/// Which points of the plane are exterior void: farther than hbar from every particle and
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
    bool at(const Eigen::Vector2d& q) const {
        const long i = static_cast<long>(std::floor((q[0] - origin_[0]) / cell_));
        const long j = static_cast<long>(std::floor((q[1] - origin_[1]) / cell_));
        return i < 0 || j < 0 || i >= n_ || j >= n_ || exterior_[index(i, j)];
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
/// hbar but another particle (another hole's rock, gas, stemming) or lies in a void enclosed by
/// the rock; "void" has no particle within hbar and is exterior (ExteriorVoid).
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
/// holds the hole's rock (damage rockDamage), others every other particle of the plane.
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

// ---------------------------------------------------------------------------------------------

/// In-plane axes (u, w) normal to a unit axis, (u, w, axis) right-handed (header: "Radial cracks").
std::pair<Vec3, Vec3> planeAxes(const Vec3& axis) {
    if (std::abs(axis.z()) <= BlastHole::kHorizontal) {  // horizontal: w up
        const Vec3 w = Vec3::UnitZ();
        return {w.cross(axis).normalized(), w};
    }
    const int k = std::abs(axis[0]) > 0.9 ? 1 : 0;  // x, unless the axis is within 25.8 degrees of it
    const Vec3 u = (Vec3::Unit(k) - axis[k] * axis).normalized();
    return {u, axis.cross(u)};
}

/// Distance of the point x from a hole: from its centre (compact), from its axis segment
/// (cylindrical; header "Several holes").
double holeDistance(const BlastHole& h, const Vec3& x) {
    const Vec3 r = x - h.centre;
    if (h.axis.isZero(0.0)) return r.norm();
    const double along = std::clamp(r.dot(h.axis), -h.halfLength, h.halfLength);
    return (r - along * h.axis).norm();
}

/// One plane through a hole, in its in-plane coordinates (2D: the plane itself, absolute
/// coordinates; 3D: the layer |along - s| < slab about the plane normal to the axis at s, (u, w)
/// about the axis): the hole's measured rock there and every other particle there.
struct PlaneLayer {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    std::vector<Eigen::Vector2d> rockX, otherX;
    std::vector<double> rockDamage;
    std::vector<RadialSample> samples;  ///< the layer's rock by distance from the centre, sorted
    double wall = 0;                    ///< the nearest rock's distance less half its spacing
};

/// Where a hole's planes lie: its centre, its unit axis (zero in 2D) with the in-plane axes (u, w)
/// of planeAxes, and the half-thickness of a plane's layer.
struct PlaneFrame {
    Vec3 c, axis, u, w;
    double slab = 0;
};

template <int D>
PlaneLayer planeLayer(const Particles<D>& P, const std::vector<std::size_t>& mine, const std::vector<char>& isMine,
                      const PlaneFrame& f, double s, const FragmentOptions& opt) {
    PlaneLayer L;
    const bool cylinder = !f.axis.isZero(0.0);
    if (!cylinder) L.centre = Eigen::Vector2d(f.c.head<2>());
    auto project = [&](std::size_t a, Eigen::Vector2d& q) {  // (2D holes and cylinders only)
        if (!cylinder) {
            if constexpr (D == 2) q = P.x[a];
            return true;
        }
        const Vec3 r = embed<D>(typename Dim<D>::Vec(P.x[a] - f.c.template head<D>())) - s * f.axis;
        if (!(std::abs(r.dot(f.axis)) < f.slab)) return false;
        q = Eigen::Vector2d(r.dot(f.u), r.dot(f.w));
        return true;
    };
    double dmin = std::numeric_limits<double>::infinity();
    Eigen::Vector2d q;
    for (std::size_t a : mine) {
        if (!project(a, q)) continue;
        L.rockX.push_back(q);
        L.rockDamage.push_back(P.damage[a]);
        const double d = (q - L.centre).norm();
        L.samples.push_back({d, volumeOf(P, a), P.damage[a] > opt.crushedThreshold});
        if (d < dmin) {
            dmin = d;
            L.wall = std::max(0.0, d - 0.5 * spacingOf(P, a));
        }
    }
    std::stable_sort(L.samples.begin(), L.samples.end(),
                     [](const RadialSample& a, const RadialSample& b) { return a.d < b.d; });
    for (std::size_t a = 0; a < P.size(); ++a)
        if (!isMine[a] && project(a, q)) L.otherX.push_back(q);
    return L;
}

/// The radial cracks of a layer (radialCracks) into hole, with its holeRadius and crushedRadius
/// set, out to the distance dmax.
void traceLayer(HoleReport& hole, const PlaneLayer& L, double dmax, double hbar, const FragmentOptions& opt) {
    // The other particles within the circles' reach: where none is near, a sample is void.
    const double reach = dmax + hbar;
    std::vector<Eigen::Vector2d> others;
    for (const Eigen::Vector2d& q : L.otherX)
        if ((q - L.centre).norm() <= reach) others.push_back(q);
    radialCracks(hole, L.centre, L.rockDamage, NearestPoint2(L.rockX, hbar), NearestPoint2(others, hbar),
                 ExteriorVoid(L.rockX, others, L.centre, reach + hbar, hbar), dmax, hbar, opt);
    hole.cracksTraced = true;
}

/// Peak particle velocity against distance (header "Peak particle velocity"); samples sorted by d,
/// annulus(r0, r1) the volume of the space between distances r0 and r1 from the hole.
void peakVelocityProfile(const std::vector<RadialSample>& samples, double hbar,
                         const std::function<double(double, double)>& annulus, HoleReport& hole) {
    const double width = 2.0 * hbar;
    std::vector<double> ring;
    std::vector<char> complete;
    auto ringOf = [&](const RadialSample& q) { return static_cast<long>(std::floor((q.d - hole.holeRadius) / width)); };
    for (std::size_t i = 0; i < samples.size();) {
        const long k = ringOf(samples[i]);
        double sumD = 0.0, largest = 0.0, volume = 0.0;
        ring.clear();
        for (; i < samples.size() && ringOf(samples[i]) == k; ++i) {
            sumD += samples[i].d;
            volume += samples[i].volume;
            largest = std::max(largest, samples[i].peak);
            ring.push_back(samples[i].peak);
        }
        const double r0 = hole.holeRadius + static_cast<double>(k) * width;
        complete.push_back(volume >= 0.9 * annulus(r0, r0 + width));
        hole.ppvDistance.push_back(sumD / static_cast<double>(ring.size()));
        hole.ppvMedian.push_back(median(ring));
        hole.ppvMax.push_back(largest);
    }
    // log PPV = log K - beta log d, least squares over the rings beyond the crushed zone, up to the
    // first that a face cuts or that the wave has not reached
    hole.ppvFitFrom = std::max(hole.crushedRadius, hole.holeRadius) + hbar;
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t r = 0; r < hole.ppvDistance.size(); ++r) {
        if (hole.ppvDistance[r] < hole.ppvFitFrom) continue;
        if (!complete[r] || !(hole.ppvMedian[r] > 0.0) || (n > 0 && hole.ppvMedian[r] < 0.5 * hole.ppvMedian[r - 1])) break;
        hole.ppvFitTo = hole.ppvDistance[r];
        const double x = std::log(hole.ppvDistance[r]), y = std::log(hole.ppvMedian[r]);
        n += 1;
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
    }
    hole.ppvRings = static_cast<int>(n);
    if (n < 3 || !(n * sxx - sx * sx > 0.0)) return;
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    hole.ppvExponent = -slope;
    hole.ppvCoefficient = std::exp((sy - slope * sx) / n);
    hole.ppvFitted = true;
}

/// A cylindrical hole's profile along its axis (header "Profile along a cylindrical hole").
template <int D>
void profileAlongAxis(const Particles<D>& P, const std::vector<std::size_t>& mine, const std::vector<char>& isMine,
                      const PlaneFrame& frame, double measured, double hbar, const FragmentOptions& opt, std::size_t k,
                      HoleReport& hole) {
    for (int i = 0; i < opt.profilePlanes; ++i) {
        PlaneProfile row;
        row.along = measured * ((2.0 * i + 1.0) / opt.profilePlanes - 1.0);
        const PlaneLayer L = planeLayer(P, mine, isMine, frame, row.along, opt);
        row.rockParticles = static_cast<long>(L.rockX.size());
        if (!L.samples.empty()) {
            HoleReport plane;
            plane.holeRadius = !opt.holeRadii.empty() ? opt.holeRadii[k] : L.wall;
            plane.crushedRadius = crushedRadius(L.samples, plane.holeRadius, hbar, plane.crushedToEdge);
            traceLayer(plane, L, L.samples.back().d, hbar, opt);
            row.holeRadius = plane.holeRadius;
            row.crushedRadius = plane.crushedRadius;
            row.crushedToEdge = plane.crushedToEdge;
            row.crackCount = plane.crackCount;
            row.cracksToFace = plane.cracksToFace;
            row.maxCrackLength = plane.maxCrackLength;
        }
        hole.profile.push_back(row);
    }
}

template <int D>
void analyseHoles(const Particles<D>& P, const std::vector<char>& solid, double hbar, const FragmentOptions& opt,
                  FragmentReport& report) {
    const std::size_t n = P.size();
    // Rock in particle-id order, so that every result is independent of storage order.
    std::vector<std::size_t> rock;
    for (std::size_t a = 0; a < n; ++a)
        if (solid[a]) rock.push_back(a);
    std::stable_sort(rock.begin(), rock.end(), [&](std::size_t a, std::size_t b) { return P.id[a] < P.id[b]; });
    // Several holes: each rock particle belongs to the nearest (ties: the first).
    std::vector<std::size_t> owner(rock.size(), 0);
    if (opt.holes.size() > 1) {
        std::vector<BlastHole> inD = opt.holes;
        for (BlastHole& h : inD) h.centre.tail<3 - D>().setZero();  // the first D coordinates (header)
        for (std::size_t i = 0; i < rock.size(); ++i) {
            const Vec3 x = embed<D>(P.x[rock[i]]);
            double best = std::numeric_limits<double>::infinity();
            for (std::size_t k = 0; k < inD.size(); ++k)
                if (const double d = holeDistance(inD[k], x); d < best) {
                    best = d;
                    owner[i] = k;
                }
        }
    }
    // The lattice spacing of the rock as set up (0 where not known: then the hole's own)
    double rockSpacing = 0.0;
    if (P.spacing.size() == n)
        for (std::size_t a : rock) rockSpacing = std::max(rockSpacing, P.spacing[a]);
    for (std::size_t k = 0; k < opt.holes.size(); ++k) {
        const BlastHole& geometry = opt.holes[k];
        const bool cylinder = !geometry.axis.isZero(0.0);
        HoleReport hole;
        hole.centre = geometry.centre;
        hole.axis = geometry.axis;
        hole.halfLength = cylinder ? geometry.halfLength : 0.0;
        hole.spacing = cylinder ? std::max(geometry.spacing, rockSpacing) : 0.0;
        // Cylinder: the rock beside the charge, a spacing in from each end (the rock beyond an end
        // sits at least half a spacing farther out, on the axis), and the mid-plane layer(s).
        const double measured = geometry.halfLength - hole.spacing;
        PlaneFrame frame{geometry.centre, cylinder ? geometry.axis : Vec3::Zero(), Vec3::Zero(), Vec3::Zero(),
                         0.75 * hole.spacing};
        if (cylinder) std::tie(frame.u, frame.w) = planeAxes(geometry.axis);
        const Vec3 c = geometry.centre;
        std::vector<RadialSample> samples;
        samples.reserve(rock.size());
        std::vector<std::size_t> mine;  // the hole's measured rock, in id order
        double dmin = std::numeric_limits<double>::infinity(), wallFromNearest = 0.0;
        for (std::size_t i = 0; i < rock.size(); ++i) {
            if (owner[i] != k) continue;
            const std::size_t a = rock[i];
            const Vec3 r = embed<D>(typename Dim<D>::Vec(P.x[a] - c.template head<D>()));
            double d = r.norm();
            if (cylinder) {
                const double along = r.dot(geometry.axis);
                if (std::abs(along) > measured) continue;
                d = (r - along * geometry.axis).norm();
            }
            mine.push_back(a);
            samples.push_back({d, volumeOf(P, a), P.damage[a] > opt.crushedThreshold,
                               P.peakSpeed.size() == n ? P.peakSpeed[a] : 0.0});
            ++hole.measuredParticles;
            if (d < dmin) {
                dmin = d;
                wallFromNearest = std::max(0.0, d - 0.5 * spacingOf(P, a));
            }
        }
        hole.holeRadius = !opt.holeRadii.empty() ? opt.holeRadii[k] : wallFromNearest;
        std::vector<char> isMine(n, 0);  // for the planes: which particles are the hole's measured rock
        for (std::size_t a : mine) isMine[a] = 1;
        std::stable_sort(samples.begin(), samples.end(),
                         [](const RadialSample& a, const RadialSample& b) { return a.d < b.d; });
        hole.crushedRadius = crushedRadius(samples, hole.holeRadius, hbar, hole.crushedToEdge);
        if (P.peakSpeed.size() == n) {
            // the volume of space between two distances from the hole, where its rock is measured
            const double length = 2.0 * measured;
            auto annulus = [&](double r0, double r1) {
                if (cylinder) return kPi * (r1 * r1 - r0 * r0) * length;
                if (D == 1) return 2.0 * (r1 - r0);
                if (D == 2) return kPi * (r1 * r1 - r0 * r0);
                return 4.0 / 3.0 * kPi * (r1 * r1 * r1 - r0 * r0 * r0);
            };
            peakVelocityProfile(samples, hbar, annulus, hole);
        }
        if (!samples.empty() && (D == 2 || cylinder)) {
            const PlaneLayer mid = planeLayer(P, mine, isMine, frame, 0.0, opt);
            if (!mid.rockX.empty()) traceLayer(hole, mid, samples.back().d, hbar, opt);
        }
        if (cylinder && !samples.empty()) profileAlongAxis(P, mine, isMine, frame, measured, hbar, opt, k, hole);
        report.holes.push_back(std::move(hole));
    }
}

}  // namespace

template <int D>
FragmentReport findFragments(const Particles<D>& P, const std::vector<int>& solidMaterials, const FragmentOptions& opt) {
    checkInput(P, opt);
    const std::size_t n = P.x.size();
    FragmentReport report;
    report.dim = D;
    report.damageThreshold = opt.damageThreshold;
    report.fragmentOf.assign(n, -1);

    std::vector<char> solid(n, 0), intact(n, 0);
    std::vector<double> rockH;
    for (std::size_t a = 0; a < n; ++a) {
        solid[a] = std::find(solidMaterials.begin(), solidMaterials.end(), P.material[a]) != solidMaterials.end();
        intact[a] = solid[a] && P.damage[a] < opt.damageThreshold;
        if (!solid[a]) continue;
        if (!(P.h[a] > 0.0)) throw std::invalid_argument("findFragments: rock particle with h <= 0");
        if (!P.x[a].allFinite()) throw std::invalid_argument("findFragments: rock particle with a non-finite position");
        rockH.push_back(P.h[a]);
        ++report.solidParticles;
        report.solidMass += P.mass[a];
    }
    report.hbar = median(rockH);

    // Bonds between intact kernel neighbours, unless cut by a non-intact particle (header). Rock
    // cut into bodies by open joints is bonded across a joint only where the faces touch, as in
    // the simulation's neighbour lists (docs/design.md, "Joints").
    NeighborGrid<D> grid;
    const bool cut = P.body.size() == n && P.cutByOpenJoints();
    std::vector<double> spacing(n);
    for (std::size_t a = 0; a < n && cut; ++a) spacing[a] = spacingOf(P, a);
    const typename NeighborGrid<D>::Bodies bodies{P.body, spacing};
    grid.build(P.x, P.h, cut ? &bodies : nullptr);
    // Non-intact neighbours of every intact particle (CSR): the candidates that may cut its bonds.
    // They come from all kernel neighbours, across open joints too: a damaged particle of the
    // other body can lie inside a bond that spans the joint where its faces touch.
    NeighborGrid<D> allNeighbours;
    if (cut) allNeighbours.build(P.x, P.h, nullptr);
    const NeighborGrid<D>& candidates = cut ? allNeighbours : grid;
    std::vector<std::size_t> brokenStart(n + 1, 0);
    std::vector<std::uint32_t> broken;
    std::vector<double> blockRadius2(n, 0.0);
    for (std::size_t a = 0; a < n; ++a) {
        if (!intact[a]) {
            const double r = opt.bondBlockRadius * spacingOf(P, a);
            blockRadius2[a] = r * r;
        } else if (opt.bondBlockRadius > 0.0) {
            for (const std::uint32_t* b = candidates.begin(a); b != candidates.end(a); ++b)
                if (!intact[*b]) broken.push_back(*b);
        }
        brokenStart[a + 1] = broken.size();
    }
    auto cutBy = [&](std::size_t from, std::size_t a, std::size_t b) {
        const typename Dim<D>::Vec ab = P.x[b] - P.x[a];
        const double L2 = ab.squaredNorm();
        if (!(L2 > 0.0)) return false;
        for (std::size_t q = brokenStart[from]; q < brokenStart[from + 1]; ++q) {
            const std::size_t c = broken[q];
            const typename Dim<D>::Vec ac = P.x[c] - P.x[a];
            const double t = ac.dot(ab) / L2;
            if (t <= 0.0 || t >= 1.0) continue;
            if ((ac - t * ab).squaredNorm() < blockRadius2[c]) return true;
        }
        return false;
    };
    UnionFind uf(n);
    for (std::size_t a = 0; a < n; ++a) {
        if (!intact[a]) continue;
        for (const std::uint32_t* q = grid.begin(a); q != grid.end(a); ++q) {
            const std::size_t b = *q;
            if (b <= a || !intact[b]) continue;
            if (!cutBy(a, a, b) && !cutBy(b, a, b)) uf.unite(a, b);
        }
    }

    // Fragments numbered in the order of their smallest particle id; sums in particle-id order.
    std::vector<std::size_t> order;
    for (std::size_t a = 0; a < n; ++a)
        if (intact[a]) order.push_back(a);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return P.id[a] < P.id[b]; });
    std::vector<int> fragmentOfRoot(n, -1);
    for (std::size_t a : order) {
        const std::size_t r = uf.find(a);
        if (fragmentOfRoot[r] < 0) {
            fragmentOfRoot[r] = static_cast<int>(report.fragments.size());
            Fragment f;
            f.id = fragmentOfRoot[r];
            f.firstParticle = P.id[a];
            report.fragments.push_back(f);
        }
        const int id = fragmentOfRoot[r];
        report.fragmentOf[a] = id;
        Fragment& f = report.fragments[static_cast<std::size_t>(id)];
        ++f.particles;
        f.mass += P.mass[a];
        f.size += volumeOf(P, a);
        f.centroid += P.mass[a] * embed<D>(P.x[a]);
        f.velocity += P.mass[a] * embed<D>(P.v[a]);
        ++report.intactParticles;
        report.intactMass += P.mass[a];
    }
    for (Fragment& f : report.fragments) {
        if (f.mass > 0.0) {
            f.centroid /= f.mass;
            f.velocity /= f.mass;
        }
        f.diameter = equivalentDiameter(D, f.size);
    }

    analyseHoles(P, solid, report.hbar, opt, report);
    return report;
}

template FragmentReport findFragments<1>(const Particles<1>&, const std::vector<int>&, const FragmentOptions&);
template FragmentReport findFragments<2>(const Particles<2>&, const std::vector<int>&, const FragmentOptions&);
template FragmentReport findFragments<3>(const Particles<3>&, const std::vector<int>&, const FragmentOptions&);

std::string fragmentsCsv(const FragmentReport& report) {
    std::string csv = "id,first_particle_id,particles,mass,size,diameter,x,y,z,vx,vy,vz\n";
    for (const Fragment& f : report.fragments)
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", f.id, f.firstParticle, f.particles, f.mass,
                           f.size, f.diameter, f.centroid[0], f.centroid[1], f.centroid[2], f.velocity[0],
                           f.velocity[1], f.velocity[2]);
    return csv;
}

JsonObject fragmentsJson(const FragmentReport& report) {
    double largest = 0.0;
    long multi = 0;
    for (const Fragment& f : report.fragments) {
        largest = std::max(largest, f.mass);
        multi += f.particles > 1;
    }
    JsonObject j;
    j.add("dimension", static_cast<long>(report.dim))
        .add("damage_threshold", report.damageThreshold)
        .add("smoothing_length", report.hbar)
        .add("solid_particles", report.solidParticles)
        .add("intact_particles", report.intactParticles)
        .add("solid_mass", report.solidMass)
        .add("intact_mass", report.intactMass)
        .add("fragments", static_cast<long>(report.fragments.size()))
        .add("fragments_of_several_particles", multi)
        .add("largest_fragment_mass", largest)
        .add("largest_fragment_fraction", report.solidMass > 0.0 ? largest / report.solidMass : 0.0);
    JsonObject holes;
    for (std::size_t k = 0; k < report.holes.size(); ++k) {
        const HoleReport& h = report.holes[k];
        std::vector<double> lengths, angles, tips;
        std::vector<bool> toFace;
        for (const RadialCrack& c : h.cracks)
            if (c.fromCrushedZone) {
                lengths.push_back(c.length);
                angles.push_back(c.angle);
                tips.push_back(c.tipAngle);
                toFace.push_back(c.reachesFace);
            }
        JsonObject o;
        o.add("centre", std::vector<double>{h.centre[0], h.centre[1], h.centre[2]});
        if (!h.axis.isZero(0.0))
            o.add("axis", std::vector<double>{h.axis[0], h.axis[1], h.axis[2]})
                .add("half_length", h.halfLength)
                .add("spacing", h.spacing);
        o.add("rock_particles_measured", h.measuredParticles)
            .add("hole_radius", h.holeRadius)
            .add("crushed_radius", h.crushedRadius)
            .add("crushed_to_edge", h.crushedToEdge)
            .add("cracks_traced", h.cracksTraced)
            .add("crack_count", static_cast<long>(h.crackCount))
            .add("crack_lengths", lengths)
            .add("crack_angles", angles)
            .add("crack_tip_angles", tips)
            .add("crack_reaches_free_face", toFace)
            .add("cracks_to_free_face", static_cast<long>(h.cracksToFace))
            .add("max_crack_length", h.maxCrackLength)
            .add("mean_crack_length", h.meanCrackLength)
            .add("other_cracks", static_cast<long>(h.cracks.size()) - h.crackCount)
            .add("reference_radius", h.referenceRadius)
            .add("arcs_at_reference_radius", static_cast<long>(h.arcsAtReference));
        if (!h.profile.empty()) {
            std::vector<double> along, rock, wall, crushed, cracks, toFace, longest;
            std::vector<bool> toEdge;
            for (const PlaneProfile& p : h.profile) {
                along.push_back(p.along);
                rock.push_back(static_cast<double>(p.rockParticles));
                wall.push_back(p.holeRadius);
                crushed.push_back(p.crushedRadius);
                toEdge.push_back(p.crushedToEdge);
                cracks.push_back(p.crackCount);
                toFace.push_back(p.cracksToFace);
                longest.push_back(p.maxCrackLength);
            }
            JsonObject profile;
            profile.add("along", along)
                .add("rock_particles", rock)
                .add("hole_radius", wall)
                .add("crushed_radius", crushed)
                .add("crushed_to_edge", toEdge)
                .add("crack_count", cracks)
                .add("cracks_to_free_face", toFace)
                .add("max_crack_length", longest);
            o.add("profile", profile);
        }
        if (!h.ppvDistance.empty()) {
            JsonObject ppv;
            ppv.add("distance", h.ppvDistance)
                .add("median", h.ppvMedian)
                .add("max", h.ppvMax)
                .add("fit_from", h.ppvFitFrom)
                .add("fit_to", h.ppvFitTo)
                .add("rings_fitted", static_cast<long>(h.ppvRings))
                .add("fitted", h.ppvFitted);
            if (h.ppvFitted) ppv.add("coefficient", h.ppvCoefficient).add("exponent", h.ppvExponent);
            o.add("peak_particle_velocity", ppv);
        }
        holes.add(std::to_string(k), o);
    }
    j.add("holes", holes);
    return j;
}

VtuField fragmentVtuField(const FragmentReport& report) {
    VtuField f{"fragment", 1, {}};
    f.data.assign(report.fragmentOf.begin(), report.fragmentOf.end());
    return f;
}

void writeFragmentReport(const std::filesystem::path& dir, const FragmentReport& report) {
    writeFileAtomically(dir / "fragments.csv", fragmentsCsv(report));
    writeFileAtomically(dir / "fragments.json", fragmentsJson(report).str() + "\n");
}

}  // namespace blastsph
