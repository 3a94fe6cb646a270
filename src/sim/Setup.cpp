#include "sim/Setup.hpp"

#include "material/GradyKipp.hpp"
#include "sim/Charges.hpp"
#include "sim/DeckedLighting.hpp"
#include "sim/SetupReport.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <limits>
#include <unistd.h>

namespace blastsph {

/// Lattice indices [i0, i1] of a region's bounding box: points at origin + (i + 1/2) spacing.
template <int D>
static void latticeRange(const RegionSpec& r, Eigen::Vector3i& i0, Eigen::Vector3i& i1) {
    Vec3 lo, hi;
    r.shape.bounds(lo, hi);
    i0.setZero();
    i1.setZero();
    for (int k = 0; k < D; ++k) {
        i0[k] = static_cast<int>(std::ceil((lo[k] - r.latticeOrigin[k]) / r.spacing - 0.5 - 1e-9));
        i1[k] = static_cast<int>(std::floor((hi[k] - r.latticeOrigin[k]) / r.spacing - 0.5 + 1e-9));
    }
}

/// The lattice points of the region's bounding box (an upper bound of its particles).
template <int D>
static double boxPoints(const RegionSpec& r) {
    Eigen::Vector3i i0, i1;
    latticeRange<D>(r, i0, i1);
    double n = 1;
    for (int k = 0; k < D; ++k) n *= std::max(0, i1[k] - i0[k] + 1);
    return n;
}

/// Calls f(p) for every lattice point p of the region inside its shape.
template <int D, class F>
static void forEachLatticePoint(const RegionSpec& r, F&& f) {
    Eigen::Vector3i i0, i1;
    latticeRange<D>(r, i0, i1);
    for (int kz = i0[2]; kz <= i1[2]; ++kz)
        for (int ky = i0[1]; ky <= i1[1]; ++ky)
            for (int kx = i0[0]; kx <= i1[0]; ++kx) {
                Vec3 p = Vec3::Zero();
                const Eigen::Vector3i idx(kx, ky, kz);
                for (int k = 0; k < D; ++k) p[k] = r.latticeOrigin[k] + (idx[k] + 0.5) * r.spacing;
                if (r.shape.contains(p)) f(p);
            }
}

static double initialEnergy(const RegionSpec& r, const Material& m, double rho) {
    if (r.energy) return *r.energy;
    if (r.pressure) return *r.pressure / ((std::get<IdealGas>(m.eos).gamma - 1.0) * rho);
    return m.e0;
}

/// True where a joint with an aperture leaves an open gap (no rock particle there).
static bool inGap(const JointSpec& jt, const Vec3& p) {
    return jt.aperture > 0 && std::abs((p - jt.point).dot(jt.normal)) < 0.5 * jt.aperture;
}
static bool inJointGap(const std::vector<JointSpec>& joints, const Vec3& p) {
    return std::any_of(joints.begin(), joints.end(), [&](const JointSpec& jt) { return inGap(jt, p); });
}

/// The rock body of a point between open joints: one bit per open joint (set on the side its
/// normal points to) plus the marker bit kMaxOpenJoints, so that it is never 0; 0 when the case
/// has no open joint (every rock particle in one body, like gas).
static int jointBody(const std::vector<JointSpec>& joints, const Vec3& p) {
    int body = 0, bit = 0;
    for (const auto& jt : joints) {
        if (!(jt.aperture > 0)) continue;
        if ((p - jt.point).dot(jt.normal) > 0) body |= 1 << bit;
        ++bit;
        body |= 1 << kMaxOpenJoints;  // marks "cut by open joints" (never 0)
    }
    return body;
}

/// Which of region ri's lattice points (those inside its shape) get a particle: those that no
/// later region paints over (only the later regions whose bounds overlap its own can) and, in a
/// rock, those outside every open joint gap.
class Placement {
public:
    Placement(const CaseSpec& spec, std::size_t ri, int dim) {
        Vec3 lo, hi, l, h;
        spec.regions[ri].shape.bounds(lo, hi);
        for (std::size_t rj = ri + 1; rj < spec.regions.size(); ++rj) {
            spec.regions[rj].shape.bounds(l, h);
            if ((l.head(dim).array() <= hi.head(dim).array()).all() && (lo.head(dim).array() <= h.head(dim).array()).all())
                later_.push_back(&spec.regions[rj].shape);
        }
        if (spec.materials[spec.regions[ri].material].isSolid()) joints_ = &spec.joints;
    }
    bool places(const Vec3& p) const {
        for (const Shape* s : later_)
            if (s->contains(p)) return false;
        return !(joints_ && inJointGap(*joints_, p));
    }
    /// The open joint whose gap alone keeps p out (-1 if none, or if a later region paints it over).
    int gapJoint(const Vec3& p) const {
        if (!joints_) return -1;
        for (const Shape* s : later_)
            if (s->contains(p)) return -1;
        for (std::size_t k = 0; k < joints_->size(); ++k)
            if (inGap((*joints_)[k], p)) return static_cast<int>(k);
        return -1;
    }

private:
    std::vector<const Shape*> later_;
    const std::vector<JointSpec>* joints_ = nullptr;  ///< null: not a rock
};

/// The machine's physical memory, bytes (0 if unknown).
static double physicalMemory() {
    const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && pageSize > 0 ? static_cast<double>(pages) * static_cast<double>(pageSize) : 0.0;
}

/// Refuses, before any particle is made, a case whose particles do not fit the machine's physical
/// memory: n particles need at least n Particles<D>::bytesPerParticle() bytes. The bounding boxes'
/// lattice points bound n from above; only when that bound does not fit are the particles counted
/// exactly (placed as setupParticles places them, without being made). The error names the region
/// with the most particles.
template <int D>
static void checkParticleMemory(const CaseSpec& spec) {
    const double memory = physicalMemory(), perParticle = static_cast<double>(Particles<D>::bytesPerParticle());
    double bound = 0;
    for (const RegionSpec& r : spec.regions) bound += boxPoints<D>(r);
    if (!(memory > 0) || bound * perParticle <= memory) return;
    std::vector<double> count(spec.regions.size(), 0.0);
    for (std::size_t ri = 0; ri < spec.regions.size(); ++ri) {
        const Placement place(spec, ri, D);
        std::size_t n = 0;
        forEachLatticePoint<D>(spec.regions[ri], [&](const Vec3& p) { n += place.places(p); });
        count[ri] = static_cast<double>(n);
    }
    double total = 0;
    for (double n : count) total += n;
    if (total * perParticle <= memory) return;
    const auto k = static_cast<std::size_t>(std::max_element(count.begin(), count.end()) - count.begin());
    throw InputError(spec.file.string(), spec.regions[k].line, fmt::format("region[{}].spacing", k),
                     fmt::format("the case has {:.0f} particles ({:.0f} in this region), which need at least {:.1f} GB "
                                 "({:.0f} bytes each), more than this machine's memory ({:.1f} GB): use a larger spacing",
                                 total, count[k], total * perParticle / 1e9, perParticle, memory / 1e9));
}

/// The decks of the charges made of explosives of several detonation speeds (`speed`: each
/// explosive particle's D_CJ): the connected sets of particles of one speed within such a charge,
/// numbered from 0; -1 for every other particle (a charge of one speed, two [[material]] tables of
/// one explosive among them, is lit in straight lines, physics.md's t_b, bitwise as before decks).
static std::vector<int> decksOfDeckedCharges(const std::vector<int>& chargeOf, const std::vector<double>& speed,
                                             const std::vector<Vec3>& x, const std::vector<double>& spacing) {
    const std::size_t n = chargeOf.size();
    const int charges = n == 0 ? 0 : *std::max_element(chargeOf.begin(), chargeOf.end()) + 1;
    std::vector<double> firstSpeed(static_cast<std::size_t>(std::max(charges, 0)), 0.0);
    std::vector<bool> decked(firstSpeed.size(), false);
    std::vector<double> speeds;  // those of decked charges, each once
    for (std::size_t a = 0; a < n; ++a) {
        if (chargeOf[a] < 0) continue;
        const auto c = static_cast<std::size_t>(chargeOf[a]);
        if (firstSpeed[c] == 0) firstSpeed[c] = speed[a];
        else if (firstSpeed[c] != speed[a]) decked[c] = true;
    }
    for (std::size_t a = 0; a < n; ++a)
        if (chargeOf[a] >= 0 && decked[static_cast<std::size_t>(chargeOf[a])] &&
            std::find(speeds.begin(), speeds.end(), speed[a]) == speeds.end())
            speeds.push_back(speed[a]);
    std::vector<int> deckOf(n, -1);
    int decks = 0;
    for (double v : speeds) {
        std::vector<bool> ofV(n);
        for (std::size_t a = 0; a < n; ++a)
            ofV[a] = chargeOf[a] >= 0 && decked[static_cast<std::size_t>(chargeOf[a])] && speed[a] == v;
        const std::vector<int> part = explosiveCharges(x, spacing, ofV);
        int most = -1;
        for (std::size_t a = 0; a < n; ++a)
            if (part[a] >= 0) {
                deckOf[a] = decks + part[a];
                most = std::max(most, part[a]);
            }
        decks += most + 1;
    }
    return deckOf;
}

template <int D>
Particles<D> setupParticles(const CaseSpec& spec) {
    checkParticleMemory<D>(spec);
    Particles<D> P;
    const std::string file = spec.file.string();
    std::vector<Vec3> pts;
    std::vector<int> regionOf;  // region of each particle
    std::vector<bool> jointTouchesRock(spec.joints.size(), false);
    bool rock = false;
    for (std::size_t ri = 0; ri < spec.regions.size(); ++ri) {
        const RegionSpec& r = spec.regions[ri];
        const Material& mat = spec.materials[r.material];
        pts.clear();
        const Placement place(spec, ri, D);
        int gapOnly = -1;  // an open joint whose gap took some of the region's points
        forEachLatticePoint<D>(r, [&](const Vec3& p) {
            if (place.places(p)) pts.push_back(p);
            else if (gapOnly < 0) gapOnly = place.gapJoint(p);
        });
        if (pts.empty() && gapOnly >= 0)
            throw InputError(file, spec.joints[gapOnly].line, fmt::format("joint[{}].aperture", gapOnly),
                             fmt::format("the joint's gap ({:g} m wide) takes every particle of region[{}]: check its "
                                         "aperture, point and normal", spec.joints[gapOnly].aperture, ri));
        const double rho = r.density.value_or(mat.rho0);
        const double e = initialEnergy(r, mat, rho);
        const double vol = std::pow(r.spacing, D);
        for (const Vec3& p : pts) {
            const std::size_t a = P.size();
            P.resize(a + 1);
            P.id[a] = static_cast<std::int64_t>(a);
            P.material[a] = r.material;
            P.x[a] = p.template head<D>();
            P.v[a] = r.velocity.template head<D>();
            P.rho[a] = rho;
            P.rho0[a] = rho;  // reference for h = h0 (rho0/rho)^(1/d): the initial density
            P.mass[a] = rho * vol;
            P.e[a] = e;
            P.h0[a] = r.hFactor * r.spacing;
            P.h[a] = P.h0[a];
            P.spacing[a] = r.spacing;
            P.alpha[a] = spec.numerics.alphaInitial;
            P.flawStrength[a] = 1.0;
            if (mat.isSolid()) P.body[a] = jointBody(spec.joints, p);
            if (mat.isSolid())
                for (std::size_t k = 0; k < spec.joints.size(); ++k) {
                    const JointSpec& jt = spec.joints[k];
                    const double w = jt.width > 0 ? jt.width : r.spacing;
                    const double d = std::abs((p - jt.point).dot(jt.normal));
                    // an open joint's faces: the particles next to its gap
                    if (jt.aperture > 0 && d <= 0.5 * jt.aperture + r.spacing * (1.0 + 1e-9)) jointTouchesRock[k] = true;
                    if (d <= 0.5 * w * (1.0 + 1e-9)) {
                        jointTouchesRock[k] = true;
                        P.flawStrength[a] = std::min(P.flawStrength[a], jt.strengthFactor);
                        P.damage[a] = std::max(P.damage[a], jt.initialDamage);  // never decreases later
                        P.damageRoot[a] = std::cbrt(P.damage[a]);
                    }
                }
            P.burnTime[a] = std::numeric_limits<double>::infinity();
            if (const Jwl* j = std::get_if<Jwl>(&mat.eos))
                P.burnInterval[a] = spec.burn.interval(r.spacing, D, j->Dcj);
            regionOf.push_back(static_cast<int>(ri));
        }
        if (pts.empty())
            throw InputError(file, r.line, fmt::format("region[{}].shape", ri),
                             "the region holds no particles (shape smaller than the spacing, or fully painted over by later regions)");
        rock |= mat.isSolid();
    }
    // A joint whose plane misses every rock particle has no effect: its point or normal is wrong.
    // (A case without rock only warns of its joints: io/CaseWarnings.)
    for (std::size_t k = 0; k < spec.joints.size() && rock; ++k)
        if (!jointTouchesRock[k])
            throw InputError(file, spec.joints[k].line, fmt::format("joint[{}]", k),
                             "the joint's plane, within half its width (or next to its gap), crosses no rock particle: "
                             "it would have no effect; check its point and normal");
    if (P.size() == 0) throw InputError(file, 0, "region", "the case has zero particles");
    // Flaws of a damaging rock: at least min_flaws per particle, within what a table may hold.
    for (std::size_t k = 0; k < spec.materials.size(); ++k) {
        const auto& s = spec.materials[k].solid;
        if (!s || !s->damage) continue;
        const auto n = std::count(P.material.begin(), P.material.end(), static_cast<int>(k));
        if (static_cast<double>(n) * s->minFlaws > kMaxFlaws)
            throw InputError(file, k < spec.minFlawsLines.size() ? spec.minFlawsLines[k] : 0,
                             fmt::format("material[{}].min_flaws", k),
                             fmt::format("min_flaws = {} for its {} particles would assign more than {:g} flaws: lower it",
                                         s->minFlaws, n, kMaxFlaws));
    }
    // A gauge must sit among the particles (within a kernel support, 2 h0, of one): far outside,
    // a material gauge would follow a particle somewhere else and a fixed one read nothing.
    for (std::size_t k = 0; k < spec.gauges.size(); ++k) {
        const Vec3& g = spec.gauges[k].position;
        bool near = false;
        for (std::size_t a = 0; a < P.size() && !near; ++a)
            near = (embed<D>(P.x[a]) - g).norm() <= 2.0 * P.h0[a] * (1.0 + 1e-9);
        if (!near)
            throw InputError(file, spec.gauges[k].line, fmt::format("gauge[{}].position", k),
                             "the gauge lies outside the particles (farther than 2 h0 from every one)");
    }
    // Every detonator must sit in (within one spacing of) an explosive particle; it lights the
    // charge (the connected explosive particles, sim/Charges.hpp) of the nearest one:
    // t_b = min_k (t_k + d_k(x) / D_CJ) over the detonators of that charge, so separate holes fire
    // at their own times. d_k = |x - x_k| for a point detonator, |(x - x_k) . n_k| for a plane
    // one. In a charge of explosives of several D_CJ (a decked charge) the straight line lights only the
    // detonator's own deck; the others are lit by the front's first arrival (sim/DeckedLighting.hpp).
    std::vector<Vec3> x;
    std::vector<bool> explosive;
    const std::vector<int> chargeOf = particleCharges<D>(spec, P, x, explosive);
    std::vector<double> speed(P.size(), 0.0);  // D_CJ of each explosive particle
    for (std::size_t a = 0; a < P.size(); ++a)
        if (explosive[a]) speed[a] = std::get<Jwl>(spec.materials[P.material[a]].eos).Dcj;
    const std::vector<int> deckOf = decksOfDeckedCharges(chargeOf, speed, x, P.spacing);
    std::vector<LightingSource> sources;
    std::vector<int> sourceOf(P.size(), -1);
    for (std::size_t k = 0; k < spec.detonators.size(); ++k) {
        const auto& d = spec.detonators[k];
        std::size_t nearest = P.size();
        double best = 1e300;
        for (std::size_t a = 0; a < P.size(); ++a) {
            if (!explosive[a]) continue;
            const double dist = (x[a] - d.position).norm();
            if (dist < best) { best = dist; nearest = a; }
        }
        if (nearest == P.size())
            throw InputError(file, d.line, fmt::format("detonator[{}].position", k),
                             "the case has no explosive particles for the detonator to light");
        if (best > P.spacing[nearest] * (1.0 + 1e-9))
            throw InputError(file, d.line, fmt::format("detonator[{}].position", k),
                             fmt::format("the detonator is {:.6g} m from the nearest explosive particle, at "
                                         "({:.6g}): it must lie within one particle spacing ({:g} m) of one",
                                         best, fmt::join(x[nearest].data(), x[nearest].data() + D, ", "),
                                         P.spacing[nearest]));
        const int charge = chargeOf[nearest];
        const bool plane = d.normal.squaredNorm() > 0;
        // the decks it lights in straight lines: a point detonator its own, a plane one every deck it
        // meets (a particle within half a spacing of the plane); -1, the whole charge, for one explosive
        std::vector<int> litDecks{deckOf[nearest]};
        for (std::size_t a = 0; plane && deckOf[nearest] >= 0 && a < P.size(); ++a)
            if (chargeOf[a] == charge && std::abs((x[a] - d.position).dot(d.normal)) <= 0.5 * P.spacing[a] * (1 + 1e-9) &&
                std::find(litDecks.begin(), litDecks.end(), deckOf[a]) == litDecks.end())
                litDecks.push_back(deckOf[a]);
        for (const int deck : litDecks) {
            sources.push_back(LightingSource{d.position, plane ? Vec3(d.normal) : Vec3::Zero(), d.time, deck});
            for (std::size_t a = 0; a < P.size(); ++a)
                if (chargeOf[a] == charge && deckOf[a] == deck) {
                    const double t = d.time + sources.back().distance(x[a]) / speed[a];
                    if (t < P.burnTime[a]) {
                        P.burnTime[a] = t;
                        sourceOf[a] = static_cast<int>(sources.size() - 1);
                    }
                }
        }
    }
    if (std::any_of(deckOf.begin(), deckOf.end(), [](int k) { return k >= 0; }))
        firstArrivalTimes(x, P.spacing, deckOf, speed, sources, sourceOf, P.burnTime);
    // A charge without a detonator would never burn: unreacted explosive without pressure.
    for (std::size_t a = 0; a < P.size(); ++a)
        if (explosive[a] && !std::isfinite(P.burnTime[a])) {
            const RegionSpec& r = spec.regions[regionOf[a]];
            std::size_t count = 0;
            for (int c : chargeOf) count += c == chargeOf[a];
            throw InputError(file, r.line, fmt::format("region[{}]", regionOf[a]),
                             fmt::format("an explosive charge of {} particles (one at ({:.6g}, {:.6g}, {:.6g}) m) has no "
                                         "detonator: it would never burn; add a [[detonator]] within one spacing of it",
                                         count, x[a][0], x[a][1], x[a][2]));
        }
    return P;
}

template Particles<1> setupParticles<1>(const CaseSpec&);
template Particles<2> setupParticles<2>(const CaseSpec&);
template Particles<3> setupParticles<3>(const CaseSpec&);

}  // namespace blastsph
