// The interfacial stress of a dummy gas particle next to rock (the paper's section 3.3,
// Eqs. 26-27 as corrected in physics.md section 6). sigma^ is the rock stress interpolated to the
// gas particle (Eq. 25), sigma_g = -p I the gas stress; tension positive, Pa.
//   "paper" (Eqs. 26-27):  sigma~_ii = 2 sigma_g,ii - sigma^_ii,  sigma~_ij = sigma^_ij (i != j)
//   "mirrored":            sigma~ = 2 sigma_g - sigma^ in every component
// The mean of sigma^ and sigma~, the stress the rock feels across the interface, is -p on the
// diagonal either way; its off-diagonal part is sigma^_ij with the paper's rule and zero mirrored.
// So the paper's traction on a wall of normal n is -p n only where sigma^ has no shear in the x-y
// frame; for the wall of a pressurised hole (radial -p, hoop +p) at angle theta to the x axis it is
// -p (1 + sin^2 2 theta) along n (-2p at 45 degrees) plus -p sin 2theta cos 2theta along the wall.
// The mirrored traction is -p n for every wall, and the rule does not depend on the axes
// (docs/design.md, "The interface stress depends on the axes").
#pragma once
#include "core/Dim.hpp"

namespace blastsph {

/// sigma~ of a gas particle of pressure p whose rock neighbours interpolate to sigma^.
inline Mat3 interfaceStress(const Mat3& sigmaHat, double p, bool mirrored) {
    Mat3 sigmaTilde = mirrored ? Mat3(-sigmaHat) : sigmaHat;
    for (int k = 0; k < 3; ++k) sigmaTilde(k, k) = -2.0 * p - sigmaHat(k, k);
    return sigmaTilde;
}

}  // namespace blastsph
