// Artificial stress of Gray, Monaghan & Swift (2001), physics.md section 5. See the header.
// Units: Pa, kg/m^3.
#include "physics/ArtificialStress.hpp"

#include "physics/StressSplit.hpp"

namespace blastsph {

Mat3 artificialStress(const Mat3& sigma, double rho, double eps) {
    // Principal frame, R_ii = -eps sigma_ii/rho^2 for sigma_ii > 0, rotated back = -eps sigma+/rho^2.
    return (-eps / (rho * rho)) * tensilePart(sigma);
}

}  // namespace blastsph
