// Fragments, crushed-zone radius, peak particle velocity and the holes' plane layers of a damaged
// rock state (the radial cracks of a layer: RadialCracks.cpp; the report's files:
// FragmentsOutput.cpp). Definitions and units: see Fragments.hpp.
#include "analysis/Fragments.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "analysis/RadialCracks.hpp"
#include "core/UnionFind.hpp"
#include "sph/NeighborGrid.hpp"

namespace blastsph {
namespace {

constexpr double kPi = std::numbers::pi;

/// The median: the middle value, or the mean of the two middle ones for an even count (0 when empty).
double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2 == 1) return *mid;
    return 0.5 * (*mid + *std::max_element(v.begin(), mid));  // the lower middle: the largest below mid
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
    double peak = 0;           ///< peak particle speed (0 where not known)
    bool negativeSide = false; ///< 1D: the particle lies on the -x side of the hole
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
/// about the axis): the hole's measured rock there and every other solid particle there.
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
                      const std::vector<char>& solid, const PlaneFrame& f, double s, const FragmentOptions& opt) {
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
        if (!isMine[a] && solid[a] && project(a, q)) L.otherX.push_back(q);  // fluids do not close a void
    return L;
}

/// The radial cracks of a layer (radialCracks) into hole, with its holeRadius and crushedRadius
/// set, out to the distance dmax.
void traceLayer(HoleReport& hole, const PlaneLayer& L, double dmax, double hbar, const FragmentOptions& opt) {
    // The other solid particles within the circles' reach: where none is near, a sample is void.
    const double reach = dmax + hbar;
    std::vector<Eigen::Vector2d> others;
    for (const Eigen::Vector2d& q : L.otherX)
        if ((q - L.centre).norm() <= reach) others.push_back(q);
    traceRadialCracks(hole, L.centre, L.rockX, L.rockDamage, others, dmax, reach + hbar, hbar, opt);
    hole.cracksTraced = true;
}

/// Peak particle velocity against distance (header "Peak particle velocity"); samples sorted by d,
/// annulus(r0, r1) the volume of the space between distances r0 and r1 from the hole. bySide (1D):
/// a ring is complete when each side of the hole holds rock over the ring's width less one
/// particle, all that a lattice must put there (a ring of 2.4 spacings holds two or three).
void peakVelocityProfile(const std::vector<RadialSample>& samples, double hbar,
                         const std::function<double(double, double)>& annulus, bool bySide, HoleReport& hole) {
    const double width = 2.0 * hbar;
    std::vector<double> ring;
    std::vector<char> complete;
    auto ringOf = [&](const RadialSample& q) { return static_cast<long>(std::floor((q.d - hole.holeRadius) / width)); };
    for (std::size_t i = 0; i < samples.size();) {
        const long k = ringOf(samples[i]);
        double sumD = 0.0, largest = 0.0, volume = 0.0;
        std::array<double, 2> sideVolume{0.0, 0.0}, sideParticle{0.0, 0.0};  // 1D: +x and -x sides
        ring.clear();
        for (; i < samples.size() && ringOf(samples[i]) == k; ++i) {
            sumD += samples[i].d;
            volume += samples[i].volume;
            const int side = samples[i].negativeSide ? 1 : 0;
            sideVolume[side] += samples[i].volume;
            sideParticle[side] = std::max(sideParticle[side], samples[i].volume);
            largest = std::max(largest, samples[i].peak);
            ring.push_back(samples[i].peak);
        }
        const double r0 = hole.holeRadius + static_cast<double>(k) * width;
        const auto sideFull = [&](int s) { return sideVolume[s] > 0.0 && sideVolume[s] >= width - sideParticle[s]; };
        complete.push_back(bySide ? sideFull(0) && sideFull(1) : volume >= 0.9 * annulus(r0, r0 + width));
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
                      const std::vector<char>& solid, const PlaneFrame& frame, double measured, double hbar,
                      const FragmentOptions& opt, std::size_t k, HoleReport& hole) {
    for (int i = 0; i < opt.profilePlanes; ++i) {
        PlaneProfile row;
        row.along = measured * ((2.0 * i + 1.0) / opt.profilePlanes - 1.0);
        const PlaneLayer L = planeLayer(P, mine, isMine, solid, frame, row.along, opt);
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
        hole.firesAt = geometry.firesAt;
        hole.fired = std::isfinite(geometry.firesAt) && opt.time >= geometry.firesAt;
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
                               P.peakSpeed.size() == n ? P.peakSpeed[a] : 0.0, D == 1 && r.x() < 0.0});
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
            // (not asked for in 1D, whose rings are judged side by side)
            const double length = 2.0 * measured;
            auto annulus = [&](double r0, double r1) {
                if (cylinder) return kPi * (r1 * r1 - r0 * r0) * length;
                if (D == 2) return kPi * (r1 * r1 - r0 * r0);
                return 4.0 / 3.0 * kPi * (r1 * r1 * r1 - r0 * r0 * r0);
            };
            peakVelocityProfile(samples, hbar, annulus, D == 1, hole);
        }
        if (!samples.empty() && (D == 2 || cylinder)) {
            const PlaneLayer mid = planeLayer(P, mine, isMine, solid, frame, 0.0, opt);
            if (!mid.rockX.empty()) traceLayer(hole, mid, samples.back().d, hbar, opt);
        }
        if (cylinder && !samples.empty()) profileAlongAxis(P, mine, isMine, solid, frame, measured, hbar, opt, k, hole);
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

}  // namespace blastsph
