// Exact ideal-gas Riemann solver (Toro 2009, ch. 4). See ExactRiemann.hpp.
#include "analysis/ExactRiemann.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace blastsph {

ExactRiemann::ExactRiemann(GasState left, GasState right, double gamma)
    : L_(left), R_(right), gamma_(gamma) {
    if (!(gamma > 1.0)) throw std::invalid_argument("ExactRiemann: gamma must exceed 1");
    for (const GasState* s : {&L_, &R_})
        if (!(s->rho > 0.0) || !(s->p > 0.0) || !std::isfinite(s->u))
            throw std::invalid_argument("ExactRiemann: states need rho > 0, p > 0 and finite u");
    cL_ = std::sqrt(gamma * L_.p / L_.rho);
    cR_ = std::sqrt(gamma * R_.p / R_.rho);
    // Pressure positivity condition, Toro Eq. 4.40.
    if (2.0 * (cL_ + cR_) / (gamma - 1.0) <= R_.u - L_.u)
        throw std::runtime_error("ExactRiemann: initial data generate vacuum (Toro Eq. 4.40)");

    // Newton-Raphson on f(p) = f_L(p) + f_R(p) + (uR - uL) = 0, Toro section 4.3.1.
    double p = initialGuess();
    const double du = R_.u - L_.u;
    bool converged = false;
    for (int it = 0; it < 100; ++it) {
        double fL, dfL, fR, dfR;
        pressureFunction(p, L_, cL_, fL, dfL);
        pressureFunction(p, R_, cR_, fR, dfR);
        double pNew = p - (fL + fR + du) / (dfL + dfR);
        if (pNew <= 0.0) pNew = 1e-3 * p;  // f is monotone and concave: stay positive
        const double change = 2.0 * std::abs(pNew - p) / (pNew + p);
        p = pNew;
        if (change < 1e-14) { converged = true; break; }
    }
    if (!converged) throw std::runtime_error("ExactRiemann: Newton iteration for p* did not converge");
    pStar_ = p;
    double fL, dfL, fR, dfR;
    pressureFunction(p, L_, cL_, fL, dfL);
    pressureFunction(p, R_, cR_, fR, dfR);
    uStar_ = 0.5 * (L_.u + R_.u) + 0.5 * (fR - fL);  // Toro Eq. 4.9
}

void ExactRiemann::pressureFunction(double p, const GasState& s, double c, double& f,
                                    double& df) const {
    const double g = gamma_;
    if (p <= s.p) {  // rarefaction, Toro Eq. 4.7
        const double pr = p / s.p;
        f = 2.0 * c / (g - 1.0) * (std::pow(pr, (g - 1.0) / (2.0 * g)) - 1.0);
        df = 1.0 / (s.rho * c) * std::pow(pr, -(g + 1.0) / (2.0 * g));
    } else {  // shock, Toro Eq. 4.6
        const double A = 2.0 / ((g + 1.0) * s.rho);
        const double B = (g - 1.0) / (g + 1.0) * s.p;
        const double q = std::sqrt(A / (p + B));
        f = (p - s.p) * q;
        df = q * (1.0 - 0.5 * (p - s.p) / (p + B));
    }
}

// Adaptive guess of Toro section 9.5.1: PVRS, two-rarefaction or two-shock approximation.
double ExactRiemann::initialGuess() const {
    const double g = gamma_;
    const double pMin = std::min(L_.p, R_.p), pMax = std::max(L_.p, R_.p);
    const double pPv = std::max(0.0, 0.5 * (L_.p + R_.p) -
                                         0.125 * (R_.u - L_.u) * (L_.rho + R_.rho) * (cL_ + cR_));
    if (pMax / pMin <= 2.0 && pMin <= pPv && pPv <= pMax) return std::max(pPv, 1e-12 * pMax);
    if (pPv < pMin) {  // two-rarefaction approximation, Toro Eq. 4.46
        const double z = (g - 1.0) / (2.0 * g);
        const double num = cL_ + cR_ - 0.5 * (g - 1.0) * (R_.u - L_.u);
        const double den = cL_ / std::pow(L_.p, z) + cR_ / std::pow(R_.p, z);
        return std::max(std::pow(num / den, 1.0 / z), 1e-12 * pMax);
    }
    // two-shock approximation, Toro Eq. 4.47
    auto gK = [g](double p, const GasState& s) {
        return std::sqrt((2.0 / ((g + 1.0) * s.rho)) / (p + (g - 1.0) / (g + 1.0) * s.p));
    };
    const double p0 = std::max(0.0, pPv);
    const double gL = gK(p0, L_), gR = gK(p0, R_);
    const double pTs = (gL * L_.p + gR * R_.p - (R_.u - L_.u)) / (gL + gR);
    return std::max(pTs, 1e-12 * pMax);
}

GasState ExactRiemann::sample(double xi) const {
    return xi <= uStar_ ? sampleLeft(xi) : sampleRight(xi);
}

// Left of the contact (Toro section 4.5, Fig. 4.14).
GasState ExactRiemann::sampleLeft(double xi) const {
    const double g = gamma_, pr = pStar_ / L_.p;
    if (pStar_ > L_.p) {  // left shock, speed Toro Eq. 4.52
        const double sL = L_.u - cL_ * std::sqrt((g + 1.0) / (2.0 * g) * pr + (g - 1.0) / (2.0 * g));
        if (xi <= sL) return L_;
        const double gm = (g - 1.0) / (g + 1.0);
        return {L_.rho * (pr + gm) / (gm * pr + 1.0), uStar_, pStar_};  // Eq. 4.50
    }
    // left rarefaction, Toro Eqs. 4.53-4.56
    const double cStar = cL_ * std::pow(pr, (g - 1.0) / (2.0 * g));
    const double sHead = L_.u - cL_, sTail = uStar_ - cStar;
    if (xi <= sHead) return L_;
    if (xi >= sTail) return {L_.rho * std::pow(pr, 1.0 / g), uStar_, pStar_};
    const double a = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * cL_) * (L_.u - xi);
    const double rho = L_.rho * std::pow(a, 2.0 / (g - 1.0));
    const double u = 2.0 / (g + 1.0) * (cL_ + 0.5 * (g - 1.0) * L_.u + xi);
    return {rho, u, L_.p * std::pow(a, 2.0 * g / (g - 1.0))};
}

// Right of the contact (mirror image of sampleLeft, Toro Eqs. 4.57-4.63).
GasState ExactRiemann::sampleRight(double xi) const {
    const double g = gamma_, pr = pStar_ / R_.p;
    if (pStar_ > R_.p) {  // right shock, Eq. 4.59
        const double sR = R_.u + cR_ * std::sqrt((g + 1.0) / (2.0 * g) * pr + (g - 1.0) / (2.0 * g));
        if (xi >= sR) return R_;
        const double gm = (g - 1.0) / (g + 1.0);
        return {R_.rho * (pr + gm) / (gm * pr + 1.0), uStar_, pStar_};  // Eq. 4.57
    }
    const double cStar = cR_ * std::pow(pr, (g - 1.0) / (2.0 * g));
    const double sHead = R_.u + cR_, sTail = uStar_ + cStar;
    if (xi >= sHead) return R_;
    if (xi <= sTail) return {R_.rho * std::pow(pr, 1.0 / g), uStar_, pStar_};
    const double a = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * cR_) * (R_.u - xi);
    const double rho = R_.rho * std::pow(a, 2.0 / (g - 1.0));
    const double u = 2.0 / (g + 1.0) * (-cR_ + 0.5 * (g - 1.0) * R_.u + xi);
    return {rho, u, R_.p * std::pow(a, 2.0 * g / (g - 1.0))};
}

}  // namespace blastsph
