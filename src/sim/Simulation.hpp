// One SPH simulation in D dimensions: the step sequence of architecture.md.
//   neighbour grid -> particle state (EOS, burn fraction, damaged stress, artificial stress)
//   -> pair pass 1 (drho/dt Eq. 19, grad v, XSPH, interface stress Eqs. 25-27)
//   -> pair pass 2 (dv/dt Eqs. 20/28, de/dt Eq. 21, viscosity Eqs. 22-23)
//   -> rates of alpha (Eq. 24), S (Jaumann), damage -> leapfrog (kick-drift-kick)
//   -> time step (Eqs. 30-32, |div v| as corrected in physics.md).
#pragma once
#include <string>
#include <vector>

#include "core/Ranks.hpp"
#include "io/CaseSpec.hpp"
#include "material/GradyKipp.hpp"
#include "physics/SolidStress.hpp"
#include "sim/LoadBalance.hpp"
#include "sph/NeighborGrid.hpp"
#include "io/Checkpoint.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

struct Conserved {
    double mass = 0;
    Vec3 momentum = Vec3::Zero();
    double kinetic = 0, internal = 0;
    /// The work of gas-rock pair stresses that is neither particle's internal energy (PairForces.cpp,
    /// numerics.interface_energy = "own_pressure"); part of the total, so that energy is conserved.
    double interfaceWork = 0;
    double momentumScale = 0;  ///< sum of m|v|, the scale for momentum round-off
    double total() const { return kinetic + internal + interfaceWork; }
};

struct MaterialRange {
    int material;
    std::size_t begin, end;
};

template <int D>
class Simulation {
public:
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;

    /// With several `ranks` (a distributed run, core/Ranks.hpp) every process constructs the
    /// same simulation and makes the same calls; each lists the neighbours of its share of the
    /// particles and computes their pair sums, and the shares' results are exchanged.
    Simulation(const CaseSpec& spec, Particles<D> particles, const Ranks& ranks = Ranks::serial());

    /// Evaluate all rates at the current state and time (called once before the first step).
    /// Throws InputError naming the [[material]] when the initial state is not finite or has no
    /// finite time step.
    void initialise();
    /// The checks of initialise, with the particles left in their order (it reorders them by cell):
    /// a run makes them before it touches its output folder, and initialises after.
    void checkInitialState();
    /// Advance by one step of at most maxDt. Throws BlowUpError on an unphysical state.
    void step(double maxDt);

    double time() const { return time_; }
    double dt() const { return dt_; }
    long steps() const { return steps_; }
    /// Neighbour pairs of the last rate evaluation, all ranks' together.
    std::size_t pairCount() const { return pairs_; }
    /// Wall seconds this process has spent exchanging the ranks' shares (waiting for the others
    /// included); 0 for one process.
    double exchangeSeconds() const { return totalExchangeSeconds_; }
    const Particles<D>& particles() const { return P_; }
    Particles<D>& particles() { return P_; }
    const CaseSpec& spec() const { return spec_; }
    Conserved conserved() const;
    const std::vector<FlawTable>& flaws() const { return flaws_; }
    /// Continue from a checkpoint: particles (with their rates), flaws, time, step and dt as they
    /// were after a completed step; the next step() proceeds exactly as the original run did.
    void restore(Particles<D> particles, std::vector<FlawTable> flaws, double time, double dt, long steps);
    /// The scalar state a checkpoint needs besides time, dt and step: the interface-work account and
    /// its rate, and the initial time step (the reference of the collapse check).
    void exportState(CheckpointState& s) const;
    /// Reads what exportState wrote (after restore; a checkpoint without it, before 2026-12-17,
    /// leaves the account at zero and the collapse reference at the checkpoint's dt).
    void importState(const CheckpointState& s);
    /// Index of the particle with the given original id (after reorderings).
    std::size_t indexOf(std::int64_t id) const { return indexOfId_[id]; }
    /// "limited by <which bound>: <the particle with the smallest time-step limit>", for messages.
    std::string timeStepLimiter() const;
    double dtInitial() const { return dtInitial_; }
    /// Check the state; returns an empty string if fine, else a description of the first bad particle.
    std::string findBlowUp() const;
    /// An explosive of zero unreacted pressure (physics.md Eq. 4, unreacted_bulk_modulus = 0) that
    /// is compressed by more than `ratio` before its detonation gets near (Y = 0, lit more than
    /// 4 h / D_CJ from now): a charge squeezed like a void by another charge's wave (delays).
    /// Empty if none; else the most compressed such particle, for a warning.
    std::string squeezedUnburntExplosive(double ratio) const;
    /// Whether particle a has a NaN or infinite position, velocity, density, energy, pressure or
    /// sound speed.
    bool nonFinite(std::size_t a) const;
    /// The first particle with a NaN, a non-positive density, a runaway velocity or compression
    /// (size() if none): the one findBlowUp describes.
    std::size_t firstInvalidParticle() const;

    /// Particles that reached the density cut-off and left the calculation (docs/design.md).
    std::size_t escapedCount() const { return escaped_; }
    bool escaped(std::size_t a) const { return escaped_ > 0 && !active_[a]; }
private:
    void markEscaped();
    void computeRates();
    void reorderByCell();
    void checkState() const;  ///< initialise's checks of the state and time step
    void updateState();
    void pairForces();   ///< all pair sums of a rate evaluation (PairForces.cpp)
    void pairPass1();    ///< with solids: continuity, grad v, XSPH, interface stresses
    void pairPass2();    ///< with solids: momentum and energy
    void pairPassGas();  ///< without solids: both passes in one neighbour loop
    void gradientCorrection();  ///< the matrices L_a of numerics.gradient_correction (GradientCorrection.cpp)
    void localRates();
    /// Particle a's time-step limit (Eqs. 30-32 and the density and acceleration bounds) and which
    /// of them sets it; infinite for an escaped particle.
    struct ParticleTimeStep {
        double dt = 1e300;
        const char* limit = "none (escaped)";
    };
    ParticleTimeStep particleTimeStep(std::size_t a) const;
    double stableTimeStep() const;
    std::size_t limitingParticle() const;  ///< the particle with the smallest limit (the first of equals)
    /// Id, material, position (then " has `what`" when given) and state of particle a, for messages.
    std::string describe(std::size_t a, const std::string& what = "") const;
    void kickDrift(double dt);
    void kick(double dt);
    /// Second half kick of particle a's fluid fields (v, rho, e, alpha) from their half-step values:
    /// the prediction in kickDrift and the closing kick in kick.
    void halfKickFluid(std::size_t a, double dt);
    void halfKickSolid(std::size_t a, double dt);  ///< the same for S and D^(1/3)
    void rebuildRanges();
    /// Drucker-Prager return mapping (and, at the end of the step, plastic strain and damage) of the solids.
    void applySolidCorrections(SolidStage stage);

    /// Every rank's share of these fields, computed by its own pair loops, to every rank.
    template <class... Arrays>
    void exchangeShares(Arrays&... arrays) {
        if (!ranks_.distributed()) return;
        const double start = omp_get_wtime();
        (ranks_.allgather(arrays, shares_), ...);
        const double seconds = omp_get_wtime() - start;
        exchangeSeconds_ += seconds;
        totalExchangeSeconds_ += seconds;
    }
    /// This rank's share of the particles [first, last) in shares_.
    std::pair<std::size_t, std::size_t> ownShare() const {
        const auto r = static_cast<std::size_t>(ranks_.rank());
        return {shares_[r], shares_[r + 1]};
    }

    const CaseSpec& spec_;
    const Ranks& ranks_;
    /// The ranks' shares of the particles (Ranks::shares), set by updateState, which every rate
    /// evaluation begins with; the grid lists this rank's share.
    std::vector<std::size_t> shares_;
    /// The ranks' fractions of the particles, moved after each rate evaluation towards the ones
    /// that would have made the ranks' neighbour search and pair loops take the same time
    /// (rebalance, LoadBalance.hpp); the results do not depend on them.
    std::vector<double> rankFractions_;
    double exchangeSeconds_ = 0;  ///< of the current rate evaluation, in exchangeShares
    double totalExchangeSeconds_ = 0;
    std::size_t pairs_ = 0;
    Particles<D> P_;
    NeighborGrid<D> grid_;
    /// The threads' shares of each pair loop (LoadBalance.hpp): the gas loop, the two passes with
    /// solids and the gradient correction.
    LoadBalance gasBalance_, pass1Balance_, pass2Balance_, correctionBalance_;
    bool hasOpenJoints_ = false;  ///< rock cut into bodies by joints with an aperture
    SolidContext solidContext(int material) const;
    /// Per particle, its Drucker-Prager surface from its grad v (solidYieldSurfaces), valid while
    /// yieldValid_: grad v changes only in pass 1, so one evaluation serves the state updates, the
    /// solid rates and the return mappings until the next (and the storage reordering).
    std::vector<DruckerPrager> yield_;
    bool yieldValid_ = false;
    void refreshYieldSurfaces();  ///< when not yieldValid_

    std::vector<MaterialRange> ranges_;
    std::vector<std::uint8_t> isSolidMaterial_;  ///< per material: rock (for the pair loops)
    std::vector<FlawTable> flaws_;  ///< per material (empty unless a solid with damage)
    std::vector<std::size_t> indexOfId_;
    std::vector<Tensor> correction_;  ///< L_a of the gradient correction (empty when it is off)
    std::vector<std::uint8_t> active_;  ///< 0: escaped (at the density cut-off); see markEscaped
    std::size_t escaped_ = 0;
    bool hasSolid_ = false;
    bool reorderAllowed_ = true;  ///< false in checkInitialState
    double time_ = 0, dt_ = 0, dtInitial_ = 0;
    /// Per particle, the specific rate of gas-rock pair work that goes to the interface account
    /// (nonzero only for rock next to gas; pass 2), its mass-weighted sum and the account itself.
    std::vector<double> interfaceWorkRate_;
    /// Per particle: 1 where pass 1 has done its pass-2 sums (a rock particle among rock only)
    std::vector<std::uint8_t> passTwoDone_;
    double interfaceWorkTotalRate_ = 0, interfaceWork_ = 0;
    long steps_ = 0;
};

}  // namespace blastsph
