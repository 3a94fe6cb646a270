// Cubic B-spline kernel, Eq. 18 of the paper, support 2h.
//   W(s,h) = G_d * { 2/3 - s^2 + s^3/2  (0<=s<1);  (2-s)^3/6  (1<=s<2);  0 }
// with s = r/h and G_d = 1/h (1D), 15/(7 pi h^2) (2D), 3/(2 pi h^3) (3D; physics.md section 1
// corrects the paper's 1/(2 pi h^3)).
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>

namespace blastsph {

template <int D>
struct CubicSpline {
    static constexpr double support = 2.0;  ///< in units of h

    static constexpr double norm() {
        if constexpr (D == 1) return 1.0;
        else if constexpr (D == 2) return 15.0 / (7.0 * std::numbers::pi);
        else return 3.0 / (2.0 * std::numbers::pi);
    }
    static double hPow(double h) {
        if constexpr (D == 1) return h;
        else if constexpr (D == 2) return h * h;
        else return h * h * h;
    }
    /// W(r, h). Both pieces are computed and one selected, without branches, so that the staged
    /// pair loops vectorise it (sim/RockPairTerms.hpp); each piece is the same expression as in
    /// Eq. 18 above, so the value is the one branches would give.
    static double value(double r, double h) {
        const double s = r / h;
        const double t = 2.0 - s;
        const double w = s < 1.0 ? 2.0 / 3.0 - s * s + 0.5 * s * s * s : t * t * t / 6.0;
        return s < 2.0 ? norm() / hPow(h) * w : 0.0;
    }
    /// W and dW/dr together for the pair loops, hinv = 1/h given (a caller can share one
    /// division with 1/r). Branch-free form of Eq. 18: with t = max(2 - s, 0), q = max(1 - s, 0),
    /// W = G_d (t^3 - 4 q^3)/6 and dW/ds = G_d (2 q^2 - t^2/2).
    static void valueAndDerivativeInv(double r, double hinv, double& W, double& dW) {
        const double s = r * hinv;
        const double g = norm() * hPow(hinv);
        const double t = std::max(2.0 - s, 0.0), q = std::max(1.0 - s, 0.0);
        W = g * (t * t * t - 4.0 * q * q * q) * (1.0 / 6.0);
        dW = g * hinv * (2.0 * q * q - 0.5 * t * t);
    }
    /// dW/dr (r, h); the gradient is (x_ab / r) dW/dr.
    static double derivative(double r, double h) {
        const double s = r / h;
        double dw;
        if (s < 1.0) dw = -2.0 * s + 1.5 * s * s;
        else if (s < 2.0) { const double t = 2.0 - s; dw = -0.5 * t * t; }
        else return 0.0;
        return norm() / (hPow(h) * h) * dw;
    }
};

}  // namespace blastsph
