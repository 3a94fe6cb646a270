// Artificial stress of Gray, Monaghan & Swift (2001), physics.md section 5. See the header.
// Units: Pa, kg/m^3.
#include "physics/ArtificialStress.hpp"

#include "physics/StressSplit.hpp"

namespace blastsph {

Mat3 artificialStress(const Mat3& sigma, double rho, double eps) {
    // Principal frame, R_ii = -eps sigma_ii/rho^2 for sigma_ii > 0, rotated back = -eps sigma+/rho^2.
    return (-eps / (rho * rho)) * tensilePart(sigma);
}

template <int D>
typename Dim<D>::Tensor artificialStressBlock(const Mat3& sigma, double rho, double eps) {
    if constexpr (D == 3) return artificialStress(sigma, rho, eps);
    else return ((-eps / (rho * rho)) * tensilePartInPlane(sigma)).template topLeftCorner<D, D>();
}

template typename Dim<1>::Tensor artificialStressBlock<1>(const Mat3&, double, double);
template typename Dim<2>::Tensor artificialStressBlock<2>(const Mat3&, double, double);
template typename Dim<3>::Tensor artificialStressBlock<3>(const Mat3&, double, double);

}  // namespace blastsph
