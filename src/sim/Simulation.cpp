// Simulation driver: leapfrog (kick-drift-kick) integration, time step (Eqs. 30-32), storage
// reordering, blow-up detection and conserved quantities. The physics of a rate evaluation lives in
// ParticleState.cpp (per-particle) and PairForces.cpp and GasPairForces.cpp (pair loops).
#include "sim/Simulation.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <stdexcept>

namespace blastsph {

template <int D>
Simulation<D>::Simulation(const CaseSpec& spec, Particles<D> particles, const Ranks& ranks)
    : spec_(spec), ranks_(ranks), P_(std::move(particles)) {
    flaws_.resize(spec_.materials.size());
    for (std::size_t a = 0; a < P_.size(); ++a) {
        P_.flawSlot[a] = -1;
        P_.peakSpeed[a] = P_.v[a].norm();  // the initial state counts (a projectile, a moving block)
    }
    for (std::size_t k = 0; k < spec_.materials.size(); ++k) {
        const Material& m = spec_.materials[k];
        hasSolid_ |= m.isSolid();
        isSolidMaterial_.push_back(m.isSolid());
        if (m.isSolid() && m.solid->damage) flaws_[k] = assignFlaws<D>(P_, static_cast<int>(k), *m.solid);
    }
    if (!hasSolid_) P_.dropSolidArrays();
    hasOpenJoints_ = P_.cutByOpenJoints();
    rebuildRanges();
}

template <int D>
void Simulation<D>::restore(Particles<D> particles, std::vector<FlawTable> flaws, double time, double dt, long steps) {
    P_ = std::move(particles);
    flaws_ = std::move(flaws);
    time_ = time;
    dt_ = dt;
    dtInitial_ = dt;
    steps_ = steps;
    hasOpenJoints_ = P_.cutByOpenJoints();
    rebuildRanges();
    yieldValid_ = false;  // of the particles replaced
    markEscaped();  // so that outputs written before the first step know the escaped particles
}

template <int D>
void Simulation<D>::rebuildRanges() {
    ranges_.clear();
    const std::size_t n = P_.size();
    for (std::size_t a = 0; a < n;) {
        std::size_t b = a;
        while (b < n && P_.material[b] == P_.material[a]) ++b;
        ranges_.push_back({P_.material[a], a, b});
        a = b;
    }
    indexOfId_.assign(n, 0);
    for (std::size_t a = 0; a < n; ++a) indexOfId_[P_.id[a]] = a;
}

template <int D>
void Simulation<D>::reorderByCell() {
    // Sort storage by (material, cell): contiguous material ranges and spatial locality.
    const auto& cell = grid_.cellOf();
    std::vector<std::size_t> order(P_.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (P_.material[a] != P_.material[b]) return P_.material[a] < P_.material[b];
        return cell[a] < cell[b];
    });
    P_.reorder(order);
    rebuildRanges();
    yieldValid_ = false;  // in the old order
}

template <int D>
void Simulation<D>::computeRates() {
    updateState();
    const double start = omp_get_wtime();
    exchangeSeconds_ = 0;
    auto buildGrid = [&] {
        markEscaped();
        const typename NeighborGrid<D>::Bodies bodies{P_.body, P_.spacing};
        const auto [first, last] = ownShare();  // the reordering keeps the count, so the shares hold
        grid_.build(P_.x, P_.h, hasOpenJoints_ ? &bodies : nullptr, escaped_ > 0 ? &active_ : nullptr, first, last);
    };
    buildGrid();
    const long every = spec_.numerics.reorderEvery;
    if (reorderAllowed_ && every > 0 && steps_ % every == 0) {
        reorderByCell();
        buildGrid();
    }
    pairForces();
    if (ranks_.distributed()) {  // the next shares, from this rank's time for its own (waits excluded)
        const double seconds = omp_get_wtime() - start - exchangeSeconds_;
        if (rankFractions_.size() != static_cast<std::size_t>(ranks_.size()))
            rankFractions_.assign(ranks_.size(), 1.0 / ranks_.size());
        rebalance(rankFractions_, ranks_.gather(seconds));
    }
    pairs_ = ranks_.sum(grid_.totalPairs());
    localRates();
}

template <int D>
void Simulation<D>::markEscaped() {
    // Density cut-off (docs/design.md): a particle whose density has reached min_density_ratio
    // rho0 has left the continuum. It takes no part in any pair sum from then on, so its rates
    // are zero: it flies on ballistically with its mass, velocity, density and energy, and stays
    // in the totals (which change only by the leapfrog's error of switching its pairs off within
    // a step, docs/design.md). The state alone marks it: its half-step density
    // is pinned at the cut-off too, so that the closing kick leaves rho there with a zero rate,
    // and checkpoints need nothing new.
    const double ratio = spec_.numerics.minDensityRatio;
    const std::size_t n = P_.size();
    active_.resize(n);
    std::size_t escaped = 0;
#pragma omp parallel for schedule(static) reduction(+ : escaped)
    for (std::size_t a = 0; a < n; ++a) {
        active_[a] = P_.rho[a] > ratio * P_.rho0[a];
        if (!active_[a]) {
            P_.rhoHalf[a] = P_.rho[a];
            ++escaped;
        }
    }
    escaped_ = escaped;
}

template <int D>
void Simulation<D>::initialise() {
    computeRates();
    dt_ = stableTimeStep();
    dtInitial_ = dt_;
    checkState();
}

template <int D>
void Simulation<D>::checkInitialState() {
    // The velocity gradient is the one rate that the state update reads (the rate-dependent
    // Drucker-Prager apex): it goes back to its value before, so that initialise() sees the state
    // it would have seen without this check, and the run is unchanged to the bit.
    // (Only solids read it: a gas-only run keeps no copy, and no more memory.)
    std::vector<Tensor> gradv;
    if (hasSolid_) gradv = P_.gradv;
    reorderAllowed_ = false;
    computeRates();
    reorderAllowed_ = true;
    dt_ = stableTimeStep();
    if (hasSolid_) P_.gradv = std::move(gradv);
    yieldValid_ = false;  // of the grad v just replaced
    checkState();
}

template <int D>
void Simulation<D>::checkState() const {
    // The initial state comes from the case alone: what is wrong with it is the input's, named by
    // the [[material]] of the particle concerned, and the message names the [[region]] that set it
    // up (whose density, pressure or energy may be the cause instead).
    const auto materialError = [&](std::size_t a, const std::string& what) {
        const auto k = static_cast<std::size_t>(P_.material[a]);
        std::string region;
        if (const int r = regionAt(spec_, embed<D>(P_.x[a])); r >= 0)
            region = fmt::format(" (the particle was set up by region[{}], line {})", r, spec_.regions[r].line);
        return InputError(spec_.file.string(), k < spec_.materialLines.size() ? spec_.materialLines[k] : 0,
                          fmt::format("material[{}]", k), what + region);
    };
    if (auto bad = findBlowUp(); !bad.empty())
        throw materialError(firstInvalidParticle(), "the initial state is not valid: " + bad);
    const std::size_t n = P_.size();
    const auto badRate = [&](std::size_t a) {
        return !std::isfinite(P_.drhodt[a]) || !std::isfinite(P_.divv[a]) || !P_.dvdt[a].allFinite() ||
               !std::isfinite(P_.dedt[a]);
    };
    std::size_t firstBadRate = n;
#pragma omp parallel for schedule(static) reduction(min : firstBadRate)
    for (std::size_t a = 0; a < n; ++a)
        if (badRate(a)) firstBadRate = std::min(firstBadRate, a);
    if (firstBadRate < n) {
        // The rates of a particle's neighbours are as bad as its own: name the one whose own term of
        // the momentum equation, |p| / rho^2, is the largest among them, whatever the storage order (a
        // review's check named the rock beside a gas at 1e308 Pa, and its run the gas; by |p| alone
        // a gas at 1e-290 kg/m^3 beside an ordinary one left the ordinary one blamed).
        const auto term = [&](std::size_t a) { return std::abs(P_.p[a]) / (P_.rho[a] * P_.rho[a]); };
        std::size_t worst = firstBadRate;
        for (std::size_t a = firstBadRate + 1; a < n; ++a)
            if (badRate(a) && term(a) > term(worst)) worst = a;
        throw materialError(worst, "the initial rates are not finite: " + describe(worst, "a NaN or infinite rate") +
                                       ": the material's or region's density, energy or moduli are out of range");
    }
    if (!(dt_ > 0) || !std::isfinite(dt_))
        throw materialError(limitingParticle(),
                            fmt::format("the initial time step is {:.3e} s, {}: the material's parameters (rho0, its "
                                        "moduli or equation of state) give no finite sound speed", dt_, timeStepLimiter()));
}

template <int D>
typename Simulation<D>::ParticleTimeStep Simulation<D>::particleTimeStep(std::size_t a) const {
    const auto& nu = spec_.numerics;
    ParticleTimeStep out;
    if (escaped(a)) return out;  // ballistic: no rates, no limit
    const double h = P_.h[a], c = P_.c[a];
    double dta;
    if (spec_.materials[P_.material[a]].isSolid()) {
        dta = h / c;  // Eq. 32
        out.limit = "sound speed (Eq. 32)";
    } else {
        const double beta = nu.betaOverAlpha * P_.alpha[a];
        dta = h / (c + 1.2 * (P_.alpha[a] * c + beta * h * std::abs(P_.divv[a])));  // Eq. 31
        out.limit = "sound speed and viscosity (Eq. 31)";
    }
    // Density-change bound: |div v| dt <= 1 (times xi below), so an expanding particle
    // cannot overshoot to a negative density in one step (docs/design.md).
    if (P_.divv[a] != 0 && 1.0 / std::abs(P_.divv[a]) < dta) {
        dta = 1.0 / std::abs(P_.divv[a]);
        out.limit = "density change, |div v| dt <= cfl";
    }
    out.dt = nu.cfl * dta;
    const double acc = P_.dvdt[a].norm();
    if (acc > 0 && nu.accelerationFactor * std::sqrt(h / acc) < out.dt) {
        out.dt = nu.accelerationFactor * std::sqrt(h / acc);
        out.limit = "acceleration, acceleration_factor sqrt(h / |dv/dt|)";
    }
    return out;
}

template <int D>
double Simulation<D>::stableTimeStep() const {
    // Eq. 30: the smallest particle limit (cfl times the Courant bound, or the acceleration bound).
    const std::size_t n = P_.size();
    double dt = 1e300;
#pragma omp parallel for schedule(static) reduction(min : dt)
    for (std::size_t a = 0; a < n; ++a) dt = std::min(dt, particleTimeStep(a).dt);
    return dt;
}

template <int D>
void Simulation<D>::halfKickFluid(std::size_t a, double dt) {
    // The switch's alpha is clamped to [alpha*, alpha_max] at every stage (Eq. 24; physics.md).
    const auto& nu = spec_.numerics;
    P_.v[a] = P_.vHalf[a] + 0.5 * dt * P_.dvdt[a];
    P_.rho[a] = std::max(P_.rhoHalf[a] + 0.5 * dt * P_.drhodt[a], nu.minDensityRatio * P_.rho0[a]);
    P_.e[a] = P_.eHalf[a] + 0.5 * dt * P_.dedt[a];
    P_.alpha[a] = std::clamp(P_.alphaHalf[a] + 0.5 * dt * P_.dalphadt[a], nu.alphaMin, nu.alphaMax);
}

template <int D>
void Simulation<D>::halfKickSolid(std::size_t a, double dt) {
    P_.S[a] = P_.SHalf[a] + 0.5 * dt * P_.dSdt[a];
    P_.damageRoot[a] = P_.damageRootHalf[a] + 0.5 * dt * P_.ddamageRootdt[a];
}

template <int D>
void Simulation<D>::kickDrift(double dt) {
    // Half kick of every evolved field, drift of x with the XSPH velocity, then predict the
    // full-step values at which the next rates are evaluated.
    const auto& nu = spec_.numerics;
    const double eps = nu.xsphEpsilon;
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        P_.vHalf[a] = P_.v[a] + 0.5 * dt * P_.dvdt[a];
        P_.rhoHalf[a] = std::max(P_.rho[a] + 0.5 * dt * P_.drhodt[a], nu.minDensityRatio * P_.rho0[a]);
        P_.eHalf[a] = P_.e[a] + 0.5 * dt * P_.dedt[a];
        P_.alphaHalf[a] = std::clamp(P_.alpha[a] + 0.5 * dt * P_.dalphadt[a], nu.alphaMin, nu.alphaMax);
        P_.x[a] += dt * (P_.vHalf[a] + eps * P_.xsph[a]);
        halfKickFluid(a, dt);
    }
    if (hasSolid_) {
#pragma omp parallel for schedule(static)
        for (std::size_t a = 0; a < n; ++a) {
            P_.SHalf[a] = P_.S[a] + 0.5 * dt * P_.dSdt[a];
            P_.damageRootHalf[a] = P_.damageRoot[a] + 0.5 * dt * P_.ddamageRootdt[a];
            halfKickSolid(a, dt);
        }
        // The rates are evaluated at this prediction: its stress is returned to the yield surface
        // too (else they see the elastic trial stress, up to 2G eps_dot' dt beyond it).
        applySolidCorrections(SolidStage::Prediction);
    }
    interfaceWork_ += 0.5 * dt * interfaceWorkTotalRate_;  // kicked like e, so that the total is conserved as e's
}

template <int D>
void Simulation<D>::kick(double dt) {
    const std::size_t n = P_.size();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) {
        halfKickFluid(a, dt);
        P_.peakSpeed[a] = std::max(P_.peakSpeed[a], P_.v[a].norm());  // the step's end state
    }
    if (hasSolid_) {
#pragma omp parallel for schedule(static)
        for (std::size_t a = 0; a < n; ++a) halfKickSolid(a, dt);
        applySolidCorrections(SolidStage::EndOfStep);
    }
    interfaceWork_ += 0.5 * dt * interfaceWorkTotalRate_;
}

template <int D>
void Simulation<D>::step(double maxDt) {
    const double dt = std::min(dt_, maxDt);
    kickDrift(dt);
    time_ += dt;
    ++steps_;
    computeRates();
    kick(dt);
    updateState();
    dt_ = stableTimeStep();
    // The processes of a distributed run hold the same state to the bit; if they ever did not, they
    // would take different steps and wait for each other for ever. Their time steps tell.
    if (ranks_.distributed() && !ranks_.same(dt_))
        throw std::runtime_error(fmt::format("the processes' states differ at t = {:.6e} s (step {}): their time steps "
                                             "are not the same (this rank's: {:.17g} s); a defect of blastsph, please "
                                             "report it", time_, steps_, dt_));
    if (auto bad = findBlowUp(); !bad.empty()) throw BlowUpError(bad);
    if (dt_ < 1e-6 * dtInitial_) {
        throw BlowUpError(fmt::format("blow-up at t = {:.6e} s (step {}): the time step collapsed to {:.3e} s "
                                      "(initial {:.3e} s), {}", time_, steps_, dt_, dtInitial_, timeStepLimiter()));
    }
}

template <int D>
std::string Simulation<D>::timeStepLimiter() const {
    const std::size_t a = limitingParticle();
    return fmt::format("limited by {}: {}", particleTimeStep(a).limit, describe(a));
}

template <int D>
std::size_t Simulation<D>::limitingParticle() const {
    std::size_t best = 0;
    double bestDt = 1e300;
    for (std::size_t a = 0; a < P_.size(); ++a)
        if (const double dt = particleTimeStep(a).dt; dt < bestDt) best = a, bestDt = dt;
    return best;
}

template <int D>
std::string Simulation<D>::describe(std::size_t a, const std::string& what) const {
    const Vec3 x = embed<D>(P_.x[a]);
    return fmt::format("particle {} (material '{}') at x = ({:.6g}, {:.6g}, {:.6g}) m{}"
                       " [rho {:.4g}, p {:.4g}, c {:.4g}, h {:.4g}, alpha {:.4g}, div v {:.4g}, |dv/dt| {:.4g}, de/dt {:.4g}, "
                       "{}, dt {:.4g}]",
                       P_.id[a], spec_.materials[P_.material[a]].name, x[0], x[1], x[2], what.empty() ? "" : " has " + what,
                       P_.rho[a], P_.p[a], P_.c[a],
                       P_.h[a], P_.alpha[a], P_.divv[a], P_.dvdt[a].norm(), P_.dedt[a],
                       !ranks_.distributed() || grid_.listed(a) ? fmt::format("{} neighbours", grid_.count(a))
                                                                : std::string("neighbours listed by another rank"),
                       dt_);
}

template <int D>
bool Simulation<D>::nonFinite(std::size_t a) const {
    // p and c too: a NaN sound speed would otherwise drop out of the time step's minimum
    return !P_.x[a].allFinite() || !P_.v[a].allFinite() || !std::isfinite(P_.rho[a]) || !std::isfinite(P_.e[a]) ||
           !std::isfinite(P_.p[a]) || !std::isfinite(P_.c[a]);
}

template <int D>
std::size_t Simulation<D>::firstInvalidParticle() const {
    const std::size_t n = P_.size();
    const double vmax = spec_.numerics.maxVelocity, rhoMax = spec_.numerics.maxDensityRatio;
    std::size_t first = n;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (std::size_t a = 0; a < n; ++a) {
        const bool bad = nonFinite(a) || !(P_.rho[a] > 0) || P_.v[a].norm() > vmax ||
                         P_.rho[a] > rhoMax * P_.rho0[a];
        if (bad) first = std::min(first, a);
    }
    return first;
}

template <int D>
std::string Simulation<D>::squeezedUnburntExplosive(double ratio) const {
    std::size_t worst = P_.size();
    double most = ratio;
    for (std::size_t a = 0; a < P_.size(); ++a) {
        const Jwl* jwl = std::get_if<Jwl>(&spec_.materials[P_.material[a]].eos);
        if (!jwl || jwl->Ku > 0 || P_.burnFraction[a] > 0 || escaped(a)) continue;
        if (P_.burnTime[a] - time_ < 4.0 * P_.h[a] / jwl->Dcj) continue;  // its own front's kernel reaches it
        if (const double r = P_.rho[a] / P_.rho0[a]; r > most) most = r, worst = a;
    }
    if (worst == P_.size()) return {};
    return fmt::format("at t = {:.6e} s the unburnt explosive is compressed to {:.3g} times its initial density {:.2f} us "
                       "before its detonation reaches it: {}; with unreacted_bulk_modulus = 0 (physics.md Eq. 4) a charge "
                       "that has not fired has no pressure and is squeezed like a void by the waves of those that have, "
                       "and its products start from that compression; give the material unreacted_bulk_modulus (e.g. 5e9 "
                       "Pa, as cases/two_holes_delay.toml; docs/design.md \"Unreacted explosive\")",
                       time_, most, (P_.burnTime[worst] - time_) * 1e6, describe(worst));
}

template <int D>
std::string Simulation<D>::findBlowUp() const {
    const std::size_t n = P_.size();
    const double vmax = spec_.numerics.maxVelocity, rhoMax = spec_.numerics.maxDensityRatio;
    const std::size_t first = firstInvalidParticle();
    if (first == n) return {};
    const std::size_t a = first;
    std::string what;
    if (nonFinite(a))
        what = "a NaN or infinite value";
    else if (!(P_.rho[a] > 0))
        what = fmt::format("non-positive density {:.6g} kg/m^3", P_.rho[a]);
    else if (P_.v[a].norm() > vmax)
        what = fmt::format("runaway velocity {:.6g} m/s (limit numerics.max_velocity = {:.6g})", P_.v[a].norm(), vmax);
    else
        what = fmt::format("runaway compression: density {:.6g} kg/m^3, {:.6g} times its initial {:.6g} (limit "
                           "numerics.max_density_ratio = {:.6g})", P_.rho[a], P_.rho[a] / P_.rho0[a], P_.rho0[a], rhoMax);
    return fmt::format("blow-up at t = {:.6e} s (step {}): {}", time_, steps_, describe(a, what));
}

template <int D>
Conserved Simulation<D>::conserved() const {
    // Serial, fixed-order sums: identical for any thread count.
    Conserved c;
    for (std::size_t a = 0; a < P_.size(); ++a) {
        const double m = P_.mass[a];
        c.mass += m;
        c.momentum += m * embed<D>(P_.v[a]);
        c.momentumScale += m * P_.v[a].norm();
        c.kinetic += 0.5 * m * P_.v[a].squaredNorm();
        c.internal += m * P_.e[a];
    }
    c.interfaceWork = interfaceWork_;
    return c;
}

namespace {
constexpr const char* kInterfaceWorkKey = "sim.interface_work";
constexpr const char* kInterfaceWorkRateKey = "sim.interface_work_rate";
constexpr const char* kDtInitialKey = "sim.dt_initial";
}  // namespace

template <int D>
void Simulation<D>::exportState(CheckpointState& s) const {
    s.numbers.emplace_back(kInterfaceWorkKey, interfaceWork_);
    s.numbers.emplace_back(kInterfaceWorkRateKey, interfaceWorkTotalRate_);
    s.numbers.emplace_back(kDtInitialKey, dtInitial_);
}

template <int D>
void Simulation<D>::importState(const CheckpointState& s) {
    for (const auto& [key, value] : s.numbers) {
        if (key == kInterfaceWorkKey) interfaceWork_ = value;
        if (key == kInterfaceWorkRateKey) interfaceWorkTotalRate_ = value;
        if (key == kDtInitialKey) dtInitial_ = value;
    }
}

template class Simulation<1>;
template class Simulation<2>;
template class Simulation<3>;

}  // namespace blastsph
