// CJ state and Taylor wave of a JWL explosive (physics.md section 3; Fickett & Davis 1979).
// See ExactDetonation.hpp. Units: SI, V = rho0/rho.
#include "analysis/ExactDetonation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace blastsph {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Denominator of p_H, 1 - w (1 - V)/(2V); p_H is defined (finite, positive) where it is > 0.
double hugoniotDenominator(const Jwl& j, double V) { return 1.0 - j.omega * (1.0 - V) / (2.0 * V); }

// d p_H / dV, from p_H = N/Dn with N = f + w E0/V, Dn = 1 - w(1 - V)/(2V).
double productHugoniotSlope(const Jwl& j, double V) {
    const double w = j.omega, e1 = std::exp(-j.R1 * V), e2 = std::exp(-j.R2 * V);
    const double f = j.A * (1.0 - w / (j.R1 * V)) * e1 + j.B * (1.0 - w / (j.R2 * V)) * e2;
    const double df = j.A * e1 * (w / (j.R1 * V * V) - j.R1 + w / V) +
                      j.B * e2 * (w / (j.R2 * V * V) - j.R2 + w / V);
    const double N = f + w * j.E0 / V, dN = df - w * j.E0 / (V * V);
    const double Dn = hugoniotDenominator(j, V), dDn = w / (2.0 * V * V);
    return (dN * Dn - N * dDn) / (Dn * Dn);
}

// D^2 on the Hugoniot, +inf where p_H is not a valid positive pressure.
double detonationSpeed2(const Jwl& j, double V) {
    if (!(V < 1.0) || hugoniotDenominator(j, V) <= 0.0) return kInf;
    const double p = productHugoniotPressure(j, V);
    return p > 0.0 ? p / (j.rho0 * (1.0 - V)) : kInf;
}

// Isentrope constant C from p_s(V_CJ) = P_CJ (physics.md section 3 step 2).
double isentropeConstant(const Jwl& j, double V, double p) {
    return (p - j.A * std::exp(-j.R1 * V) - j.B * std::exp(-j.R2 * V)) * std::pow(V, 1.0 + j.omega);
}

double isentropeSound(const Jwl& j, double C, double V) {
    const double w = j.omega;
    const double b = j.A * j.R1 * std::exp(-j.R1 * V) + j.B * j.R2 * std::exp(-j.R2 * V) +
                     C * (1.0 + w) * std::pow(V, -(2.0 + w));
    return std::sqrt(std::max(0.0, V * V / j.rho0 * b));
}

}  // namespace

double productHugoniotPressure(const Jwl& j, double V) {
    const double w = j.omega;
    const double f = j.A * (1.0 - w / (j.R1 * V)) * std::exp(-j.R1 * V) +
                     j.B * (1.0 - w / (j.R2 * V)) * std::exp(-j.R2 * V);
    return (f + w * j.E0 / V) / hugoniotDenominator(j, V);
}

double rayleighPressure(const Jwl& j, double D, double V) { return j.rho0 * D * D * (1.0 - V); }

CjState chapmanJouguet(const Jwl& j) {
    if (!(j.rho0 > 0.0) || !(j.omega > 0.0) || !(j.E0 > 0.0) || !(j.R1 > 0.0) || !(j.R2 > 0.0))
        throw std::invalid_argument("chapmanJouguet: JWL set needs rho0, omega, E0, R1, R2 > 0");
    // Coarse scan of (w/(2+w), 1) for the bracket of the minimum of D^2, then golden section.
    const double Vlo = j.omega / (2.0 + j.omega);
    const int n = 2000;
    int best = -1;
    double bestD2 = kInf;
    for (int i = 1; i < n; ++i) {
        const double d2 = detonationSpeed2(j, Vlo + (1.0 - Vlo) * i / n);
        if (d2 < bestD2) { bestD2 = d2; best = i; }
    }
    if (best < 0) throw std::runtime_error("chapmanJouguet: no positive product Hugoniot");
    double a = Vlo + (1.0 - Vlo) * (best - 1) / n, b = Vlo + (1.0 - Vlo) * (best + 1) / n;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - g * (b - a), x2 = a + g * (b - a);
    double f1 = detonationSpeed2(j, x1), f2 = detonationSpeed2(j, x2);
    while (b - a > 1e-12 * b) {
        if (f1 < f2) { b = x2; x2 = x1; f2 = f1; x1 = b - g * (b - a); f1 = detonationSpeed2(j, x1); }
        else { a = x1; x1 = x2; f1 = f2; x2 = a + g * (b - a); f2 = detonationSpeed2(j, x2); }
    }
    double V = 0.5 * (a + b);
    // D^2 is flat at its minimum, so comparisons fix V only to ~sqrt(eps). Polish on the zero of
    // d(D^2)/dV ~ p_H'(V)(1 - V) + p_H(V) (the tangency condition) by bisection.
    auto slopeSign = [&](double v) {
        return productHugoniotSlope(j, v) * (1.0 - v) + productHugoniotPressure(j, v);
    };
    double lo = V * (1.0 - 1e-5), hi = V * (1.0 + 1e-5);
    if (slopeSign(lo) < 0.0 && slopeSign(hi) > 0.0) {
        for (int it = 0; it < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi; ++it) {
            const double mid = 0.5 * (lo + hi);
            (slopeSign(mid) < 0.0 ? lo : hi) = mid;
        }
        V = 0.5 * (lo + hi);
    }
    if (best == 1 || best == n - 1) throw std::runtime_error("chapmanJouguet: D^2 has no interior minimum");
    CjState cj{};
    cj.V = V;
    cj.rho = j.rho0 / V;
    cj.p = productHugoniotPressure(j, V);
    cj.D = std::sqrt(cj.p / (j.rho0 * (1.0 - V)));
    cj.u = cj.D * (1.0 - V);
    cj.c = isentropeSound(j, isentropeConstant(j, V, cj.p), V);
    return cj;
}

// ---------------------------------------------------------------------------------------------

OverdrivenStates overdrivenStates(const Jwl& j, double D) {
    const CjState cj = chapmanJouguet(j);
    if (D < cj.D) throw std::invalid_argument("overdrivenStates: D is below the CJ speed of the set");
    // g(V) = p_H(V) - rho0 D^2 (1 - V) is <= 0 at V_CJ and positive on either side far enough
    // out: bracket each root by stepping away from V_CJ, then bisect.
    const auto g = [&](double V) { return productHugoniotPressure(j, V) - rayleighPressure(j, D, V); };
    const auto root = [&](double direction) {
        double inner = cj.V, outer = cj.V;
        for (double step = 1e-6; g(outer) <= 0.0; step *= 2.0) {
            inner = outer;
            outer = cj.V + direction * step;
            if (outer <= j.omega / (2.0 + j.omega) || outer >= 1.0)
                throw std::runtime_error("overdrivenStates: no intersection with the Hugoniot");
        }
        for (int it = 0; it < 200 && std::abs(outer - inner) > 1e-15; ++it) {
            const double mid = 0.5 * (inner + outer);
            (g(mid) <= 0.0 ? inner : outer) = mid;
        }
        return 0.5 * (inner + outer);
    };
    OverdrivenStates s{};
    s.Vweak = root(+1.0);
    s.Vstrong = root(-1.0);
    s.pWeak = rayleighPressure(j, D, s.Vweak);
    s.pStrong = rayleighPressure(j, D, s.Vstrong);
    return s;
}

TaylorWave::TaylorWave(const Jwl& jwl, DetonationEnd end) : jwl_(jwl), end_(end) {
    cj_ = chapmanJouguet(jwl_);
    C_ = isentropeConstant(jwl_, cj_.V, cj_.p);
    if (!(C_ > 0.0))
        throw std::runtime_error("TaylorWave: isentrope constant C <= 0, products do not expand to vacuum");
    // Tabulate u at s_k = 1 - k/n; each interval is integrated exactly (to round-off) by
    // Gauss-Legendre, so velocityAtS needs no interpolation.
    const int n = 4000;
    uTab_.assign(n + 1, cj_.u);
    for (int k = 0; k < n; ++k)
        uTab_[k + 1] = uTab_[k] - integralS(1.0 - double(k + 1) / n, 1.0 - double(k) / n);
    if (end_ == DetonationEnd::RigidWall) {
        Vwall_ = volumeAtS(solveS(0.0, false));
        xiWall_ = isentropeSoundSpeed(Vwall_);  // u = 0 there, so x/t = c
    }
}

double TaylorWave::isentropePressure(double V) const {
    return jwl_.A * std::exp(-jwl_.R1 * V) + jwl_.B * std::exp(-jwl_.R2 * V) +
           C_ * std::pow(V, -(1.0 + jwl_.omega));
}

double TaylorWave::isentropeSoundSpeed(double V) const { return isentropeSound(jwl_, C_, V); }

double TaylorWave::volumeAtS(double s) const {
    return s > 0.0 ? cj_.V * std::pow(s, -2.0 / jwl_.omega) : kInf;
}

// c/s with c^2 = (V^2/rho0)[A R1 e^{-R1 V} + B R2 e^{-R2 V}] + C (1+w) V^{-w}/rho0 and
// V^{-w} = V_CJ^{-w} s^2: the last term over s^2 is a constant, the limit as s -> 0.
double TaylorWave::cOverS(double s) const {
    const double V = volumeAtS(s);
    double c2s2 = C_ * (1.0 + jwl_.omega) * std::pow(cj_.V, -jwl_.omega) / jwl_.rho0;
    if (jwl_.R1 * V < 700.0) c2s2 += V * V / (s * s) * jwl_.A * jwl_.R1 * std::exp(-jwl_.R1 * V) / jwl_.rho0;
    if (jwl_.R2 * V < 700.0) c2s2 += V * V / (s * s) * jwl_.B * jwl_.R2 * std::exp(-jwl_.R2 * V) / jwl_.rho0;
    return std::sqrt(std::max(0.0, c2s2));
}

// (2/w) int_{s1}^{s2} c/s ds, 8-point Gauss-Legendre on panels no wider than 1/4000.
double TaylorWave::integralS(double s1, double s2) const {
    static constexpr double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                    0.9602898564975363};
    static constexpr double w[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                    0.1012285362903763};
    const int panels = std::max(1, int(std::ceil(std::abs(s2 - s1) * 4000.0 - 1e-9)));
    const double h = (s2 - s1) / panels;
    double sum = 0.0;
    for (int p = 0; p < panels; ++p) {
        const double mid = s1 + (p + 0.5) * h, half = 0.5 * h;
        for (int i = 0; i < 4; ++i)
            sum += w[i] * half * (cOverS(mid - half * x[i]) + cOverS(mid + half * x[i]));
    }
    return 2.0 / jwl_.omega * sum;
}

// u(s) = u_CJ - (2/w) int_s^1 c/s' ds' (s > 1, i.e. V < V_CJ, integrates directly).
double TaylorWave::velocityAtS(double s) const {
    if (s >= 1.0) return cj_.u - integralS(s, 1.0);
    const int n = int(uTab_.size()) - 1;
    const int k = std::clamp(int((1.0 - s) * n), 0, n - 1);
    return uTab_[k] - integralS(s, 1.0 - double(k) / n);
}

double TaylorWave::velocity(double V) const {
    if (!(V > 0.0)) throw std::invalid_argument("TaylorWave::velocity: V must be positive");
    return velocityAtS(std::isinf(V) ? 0.0 : std::pow(V / cj_.V, -0.5 * jwl_.omega));
}

double TaylorWave::characteristicAtS(double s) const { return velocityAtS(s) + s * cOverS(s); }

// Both u(s) and u(s) + c(s) increase with s on (0, 1]; bisection to round-off.
double TaylorWave::solveS(double target, bool characteristic) const {
    double lo = 0.0, hi = 1.0;
    for (int it = 0; it < 200 && hi - lo > 1e-16; ++it) {
        const double mid = 0.5 * (lo + hi);
        const double v = characteristic ? characteristicAtS(mid) : velocityAtS(mid);
        (v < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

DetonationPoint TaylorWave::fanPoint(double s) const {
    const double V = volumeAtS(s);
    return {jwl_.rho0 / V, isentropePressure(V), velocityAtS(s), V, 1.0};
}

DetonationPoint TaylorWave::sample(double x, double t) const {
    const DetonationPoint unreacted{jwl_.rho0, 0.0, 0.0, 1.0, 0.0};
    const DetonationPoint outside{0.0, 0.0, 0.0, kInf, 0.0};  // vacuum before t = 0, or the wall
    if (t <= 0.0) return x >= 0.0 ? unreacted : outside;
    const double xi = x / t;
    if (xi > cj_.D) return unreacted;
    if (xi == cj_.D) return {cj_.rho, cj_.p, cj_.u, cj_.V, 1.0};
    if (end_ == DetonationEnd::RigidWall) {
        if (x < 0.0) return outside;
        if (xi <= xiWall_) return {jwl_.rho0 / Vwall_, isentropePressure(Vwall_), 0.0, Vwall_, 1.0};
    } else if (xi <= escapeVelocity()) {
        return {0.0, 0.0, escapeVelocity(), kInf, 1.0};
    }
    return fanPoint(solveS(xi, true));
}

}  // namespace blastsph
