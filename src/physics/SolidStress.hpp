// Solid (rock) stress per particle, physics.md section 4:
//  state:  p = K (rho/rho0 - 1); sigma = -p I + S (3x3, plane strain in 2D, uniaxial strain in 1D);
//          acting stress sigma- + (1 - D) sigma+ (Eqs. 9-13); artificial stress R (Gray et al. 2001);
//          sound speed c = sqrt((K + 4G/3)/rho).
//  rates:  Jaumann rate dS/dt = 2G(eps_dot - tr(eps_dot) I/3) + S Omega^T + Omega S;
//          Grady-Kipp damage growth d(D^(1/3))/dt = n_act c_g / R_s.
//  after each kick: Drucker-Prager return mapping, damage monotone and capped at n_act/n_tot.
#pragma once
#include <cstddef>

#include "io/CaseSpec.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

template <int D>
void solidStateUpdate(Particles<D>& P, const Material& m, const NumericsSpec& nu, std::size_t begin, std::size_t end);

template <int D>
void solidRates(Particles<D>& P, const Material& m, std::size_t begin, std::size_t end);

template <int D>
void solidCorrections(Particles<D>& P, const Material& m, double dt, std::size_t begin, std::size_t end);

}  // namespace blastsph
