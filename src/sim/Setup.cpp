#include "sim/Setup.hpp"

#include "material/GradyKipp.hpp"
#include "sim/Charges.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace blastsph {

double burnInterval(const BurnSpec& burn, double spacing, int dim, double Dcj) {
    if (burn.reactionZone) return *burn.reactionZone / Dcj;
    return burn.nb * spacing / (Dcj * std::sqrt(static_cast<double>(dim)));
}

template <int D>
static void latticePoints(const RegionSpec& r, std::vector<Vec3>& out) {
    Vec3 lo, hi;
    r.shape.bounds(lo, hi);
    Eigen::Vector3i i0 = Eigen::Vector3i::Zero(), i1 = Eigen::Vector3i::Zero();
    for (int k = 0; k < D; ++k) {
        i0[k] = static_cast<int>(std::ceil((lo[k] - r.latticeOrigin[k]) / r.spacing - 0.5 - 1e-9));
        i1[k] = static_cast<int>(std::floor((hi[k] - r.latticeOrigin[k]) / r.spacing - 0.5 + 1e-9));
    }
    for (int kz = i0[2]; kz <= i1[2]; ++kz)
        for (int ky = i0[1]; ky <= i1[1]; ++ky)
            for (int kx = i0[0]; kx <= i1[0]; ++kx) {
                Vec3 p = Vec3::Zero();
                const Eigen::Vector3i idx(kx, ky, kz);
                for (int k = 0; k < D; ++k) p[k] = r.latticeOrigin[k] + (idx[k] + 0.5) * r.spacing;
                if (r.shape.contains(p)) out.push_back(p);
            }
}

static double initialEnergy(const RegionSpec& r, const Material& m, double rho) {
    if (r.energy) return *r.energy;
    if (r.pressure) return *r.pressure / ((std::get<IdealGas>(m.eos).gamma - 1.0) * rho);
    return m.e0;
}

/// True where a joint with an aperture leaves an open gap (no rock particle there).
static bool inJointGap(const std::vector<JointSpec>& joints, const Vec3& p) {
    for (const auto& jt : joints)
        if (jt.aperture > 0 && std::abs((p - jt.point).dot(jt.normal)) < 0.5 * jt.aperture) return true;
    return false;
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

template <int D>
Particles<D> setupParticles(const CaseSpec& spec) {
    Particles<D> P;
    const std::string file = spec.file.string();
    std::vector<Vec3> pts;
    std::vector<int> regionOf;  // region of each particle
    for (std::size_t ri = 0; ri < spec.regions.size(); ++ri) {
        const RegionSpec& r = spec.regions[ri];
        const Material& mat = spec.materials[r.material];
        pts.clear();
        latticePoints<D>(r, pts);
        const double rho = r.density.value_or(mat.rho0);
        const double e = initialEnergy(r, mat, rho);
        const double vol = std::pow(r.spacing, D);
        std::size_t added = 0;
        for (const Vec3& p : pts) {
            bool painted = false;  // a later region claims this point
            for (std::size_t rj = ri + 1; rj < spec.regions.size() && !painted; ++rj)
                painted = spec.regions[rj].shape.contains(p);
            if (painted || (mat.isSolid() && inJointGap(spec.joints, p))) continue;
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
                for (const auto& jt : spec.joints) {
                    const double w = jt.width > 0 ? jt.width : r.spacing;
                    if (std::abs((p - jt.point).dot(jt.normal)) <= 0.5 * w * (1.0 + 1e-9)) {
                        P.flawStrength[a] = std::min(P.flawStrength[a], jt.strengthFactor);
                        P.damage[a] = std::max(P.damage[a], jt.initialDamage);  // never decreases later
                        P.damageRoot[a] = std::cbrt(P.damage[a]);
                    }
                }
            P.burnTime[a] = std::numeric_limits<double>::infinity();
            if (const Jwl* j = std::get_if<Jwl>(&mat.eos))
                P.burnInterval[a] = burnInterval(spec.burn, r.spacing, D, j->Dcj);
            regionOf.push_back(static_cast<int>(ri));
            ++added;
        }
        if (added == 0)
            throw InputError(file, r.line, fmt::format("region[{}].shape", ri),
                             "the region holds no particles (shape smaller than the spacing, or fully painted over by later regions)");
    }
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
    // one; D_CJ is the particle's own explosive's (a decked charge of two explosives).
    std::vector<Vec3> x(P.size());
    std::vector<bool> explosive(P.size());
    for (std::size_t a = 0; a < P.size(); ++a) {
        x[a] = embed<D>(P.x[a]);
        explosive[a] = spec.materials[P.material[a]].kind() == MaterialKind::Explosive;
    }
    const std::vector<int> chargeOf = explosiveCharges(x, P.spacing, explosive);
    for (std::size_t k = 0; k < spec.detonators.size(); ++k) {
        const auto& d = spec.detonators[k];
        std::size_t nearest = P.size();
        double best = 1e300;
        for (std::size_t a = 0; a < P.size(); ++a) {
            if (!explosive[a]) continue;
            const double dist = (x[a] - d.position).norm();
            if (dist < best) { best = dist; nearest = a; }
        }
        if (nearest == P.size() || best > P.spacing[nearest] * (1.0 + 1e-9))
            throw InputError(file, d.line, fmt::format("detonator[{}].position", k),
                             "the detonator lies outside every explosive region");
        const int charge = chargeOf[nearest];
        const bool plane = d.normal.squaredNorm() > 0;
        for (std::size_t a = 0; a < P.size(); ++a)
            if (chargeOf[a] == charge) {
                const Vec3 r = x[a] - d.position;
                const double dist = plane ? std::abs(r.dot(d.normal)) : r.norm();
                const double Dcj = std::get<Jwl>(spec.materials[P.material[a]].eos).Dcj;
                P.burnTime[a] = std::min(P.burnTime[a], d.time + dist / Dcj);
            }
    }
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
