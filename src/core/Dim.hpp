// Dimension traits: one code for 1D, 2D and 3D (architecture.md, "Dimension as a template
// parameter"). Dim<D>::Vec and Dim<D>::Tensor are Eigen fixed-size types.
//
// Solid stress is always held as a 3x3 tensor (Mat3), whatever D: in 1D the state is uniaxial
// strain, in 2D plane strain (eps_zz = 0 but S_zz and sigma_zz evolve), in 3D the full tensor.
// Spatial D-vectors and DxD velocity gradients are embedded into 3x3 with zeros by embed().
#pragma once
#include <Eigen/Dense>

namespace blastsph {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

template <int D>
struct Dim {
    static_assert(D >= 1 && D <= 3, "dimension must be 1, 2 or 3");
    static constexpr int dim = D;
    using Vec = Eigen::Matrix<double, D, 1>;
    using Tensor = Eigen::Matrix<double, D, D>;
};

/// Embed a DxD tensor into 3x3 (zeros elsewhere).
template <int D>
inline Mat3 embedTensor(const Eigen::Matrix<double, D, D>& t) {
    Mat3 m = Mat3::Zero();
    m.template topLeftCorner<D, D>() = t;
    return m;
}

/// Embed a D-vector into 3D (zeros elsewhere).
template <int D>
inline Vec3 embed(const Eigen::Matrix<double, D, 1>& v) {
    Vec3 r = Vec3::Zero();
    r.template head<D>() = v;
    return r;
}

}  // namespace blastsph
