// Solid (rock) stress per particle, physics.md section 4:
//  state:  p from the EOS (linear K (rho/rho0 - 1) or Mie-Grueneisen, SolidEos.hpp); sigma = -p I + S (3x3: plane strain in 2D, uniaxial strain in 1D);
//          acting stress sigma- + (1 - D) sigma+ (Eqs. 9-13); artificial stress R (Gray et al. 2001);
//          sound speed c = sqrt((K_b + 4G/3)/rho), K_b the EOS's bulk modulus (K when linear).
//  rates:  Jaumann rate dS/dt = 2G(eps_dot - tr(eps_dot) I/3) + S Omega^T + Omega S;
//          Grady-Kipp growth d(D^(1/3))/dt = n_act c_g / R_s, c_g = 0.4 c_l, R_s = h, n_act the
//          particle's flaws with activation strain <= sigma1/E (undamaged sigma1); in a joint band
//          (case [[joint]]) the strain is divided by the joint's strength factor (weaker flaws).
//  after each kick: Drucker-Prager return mapping (rate-dependent sigma_c of Zhao 2000): of the
//          predicted stress the rates are evaluated at, and of the step's end state, which also
//          counts the plastic strain and updates the damage: monotone and capped at n_act/n_tot;
//          rock whose density has fallen 1% below rho0 has separated and gets D = 1
//          (docs/design.md "Leapfrog", "Plasticity").
#pragma once
#include <cstddef>

#include "io/CaseSpec.hpp"
#include "material/DruckerPrager.hpp"
#include "material/GradyKipp.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

struct SolidContext {
    const Material& material;
    const FlawTable* flaws;  ///< null when damage is off
    const NumericsSpec& numerics;
    /// Per particle (indexed as P), its Drucker-Prager surface from its current grad v as
    /// solidYieldSurfaces computes it; null: each function computes it from P.gradv itself.
    const DruckerPrager* yield = nullptr;
};

/// The Drucker-Prager surface of each particle in [begin, end) from its velocity gradient (static,
/// or with Zhao's rate-dependent strength), into out[a]: what solidStateUpdate, solidRates and
/// solidCorrections would compute for it. grad v changes only in pass 1, so one evaluation serves
/// the five uses between two pass 1s (two state updates, the rates, two return mappings).
template <int D>
void solidYieldSurfaces(const Particles<D>& P, const SolidModel& s, DruckerPrager* out, std::size_t begin, std::size_t end);

template <int D>
void solidStateUpdate(Particles<D>& P, const SolidContext& ctx, std::size_t begin, std::size_t end);

/// sigma/rho^2 of Eq. 20 (the D x D block) from a solid's acting stress, as solidStateUpdate sets
/// it (a distributed run recomputes it from the exchanged stress, to the bit).
template <int D>
typename Dim<D>::Tensor solidStressOverRho2(const Mat3& sigma, double rho) {
    return sigma.template topLeftCorner<D, D>() / (rho * rho);
}

template <int D>
void solidRates(Particles<D>& P, const SolidContext& ctx, std::size_t begin, std::size_t end);

/// Which state solidCorrections corrects: the prediction of kickDrift (return mapping only) or
/// the end of the step (return mapping with its plastic strain, then damage).
enum class SolidStage { Prediction, EndOfStep };

template <int D>
void solidCorrections(Particles<D>& P, const SolidContext& ctx, SolidStage stage, std::size_t begin, std::size_t end);

/// Flaws for the particles of solid material `mat` (Benz & Asphaug assignment, seeded); sets
/// P.flawSlot of those particles (in order of their ids, so the result does not depend on storage
/// order). The Weibull volume of a particle is spacing^3 (see docs/design.md).
template <int D>
FlawTable assignFlaws(Particles<D>& P, int mat, const SolidModel& s);

}  // namespace blastsph
