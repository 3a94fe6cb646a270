// Fragment size distribution: passing curve, percentiles, Rosin-Rammler and Swebrec fits. See
// SizeDistribution.hpp for the definitions.
#include "analysis/SizeDistribution.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "analysis/Fragments.hpp"

namespace blastsph {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct LmResult {
    Eigen::VectorXd p;
    double sse = kInf;
    int iterations = 0;
    bool ok = false;
};

/// Levenberg-Marquardt (Marquardt's diagonal scaling, central-difference Jacobian) minimising
/// |r(p)|^2. residual(p, r) fills r (m entries) and returns false where p is outside the domain.
template <class F>
LmResult levenbergMarquardt(F&& residual, Eigen::VectorXd p, Eigen::Index m, int maxIter = 200) {
    const Eigen::Index k = p.size();
    Eigen::VectorXd r(m), trial(m), plus(m), minus(m);
    LmResult res;
    if (!residual(p, r) || !r.allFinite()) return res;
    double sse = r.squaredNorm(), lambda = 1e-3;
    Eigen::MatrixXd J(m, k);
    int it = 0;
    for (; it < maxIter; ++it) {
        for (Eigen::Index c = 0; c < k; ++c) {
            const double step = 1e-6 * std::max(1.0, std::abs(p[c]));
            Eigen::VectorXd q = p;
            q[c] = p[c] + step;
            const bool okPlus = residual(q, plus) && plus.allFinite();
            q[c] = p[c] - step;
            const bool okMinus = residual(q, minus) && minus.allFinite();
            if (okPlus && okMinus) J.col(c) = (plus - minus) / (2.0 * step);
            else if (okPlus) J.col(c) = (plus - r) / step;
            else if (okMinus) J.col(c) = (r - minus) / step;
            else J.col(c).setZero();
        }
        const Eigen::MatrixXd A = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r;
        const double floor = 1e-12 * (1.0 + A.diagonal().maxCoeff());
        bool accepted = false, converged = false;
        while (lambda < 1e12) {
            Eigen::MatrixXd Ad = A;
            for (Eigen::Index c = 0; c < k; ++c) Ad(c, c) += lambda * std::max(A(c, c), floor);
            const Eigen::VectorXd delta = Ad.ldlt().solve(-g);
            const Eigen::VectorXd q = p + delta;
            if (delta.allFinite() && residual(q, trial) && trial.allFinite()) {
                const double s = trial.squaredNorm();
                if (s <= sse) {
                    converged = sse - s <= 1e-12 * sse || delta.norm() <= 1e-12 * (1.0 + p.norm());
                    p = q;
                    r = trial;
                    sse = s;
                    lambda = std::max(0.3 * lambda, 1e-12);
                    accepted = true;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if (!accepted || converged) break;
    }
    res.p = p;
    res.sse = sse;
    res.iterations = std::min(it + 1, maxIter);
    res.ok = it < maxIter;  // a minimum reached, not the iteration cap
    return res;
}

struct Points {
    std::vector<double> x, P;
};

Points validPoints(const std::vector<double>& x, const std::vector<double>& P) {
    if (x.size() != P.size()) throw std::invalid_argument("size distribution fit: x and P differ in length");
    Points pts;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] > 0.0 && std::isfinite(x[i]) && std::isfinite(P[i])) {
            pts.x.push_back(x[i]);
            pts.P.push_back(P[i]);
        }
    return pts;
}

/// R^2 and rms of the passing fraction for residual sum of squares sse.
void goodness(const Points& pts, double sse, double& r2, double& rms) {
    const double n = static_cast<double>(pts.P.size());
    const double mean = std::accumulate(pts.P.begin(), pts.P.end(), 0.0) / n;
    double sst = 0.0;
    for (double p : pts.P) sst += (p - mean) * (p - mean);
    r2 = sst > 0.0 ? 1.0 - sse / sst : (sse == 0.0 ? 1.0 : kNaN);
    rms = std::sqrt(sse / n);
}

/// Least-squares slope and intercept of y on x; false if x has no spread.
bool lineFit(const std::vector<double>& x, const std::vector<double>& y, double& slope, double& intercept) {
    const double n = static_cast<double>(x.size());
    if (x.size() < 2) return false;
    const double mx = std::accumulate(x.begin(), x.end(), 0.0) / n, my = std::accumulate(y.begin(), y.end(), 0.0) / n;
    double sxx = 0.0, sxy = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxx += (x[i] - mx) * (x[i] - mx);
        sxy += (x[i] - mx) * (y[i] - my);
    }
    if (!(sxx > 0.0)) return false;
    slope = sxy / sxx;
    intercept = my - slope * mx;
    return true;
}

/// Size where P first reaches 0.5 (points sorted by x), linear interpolation; median x if never.
double medianSize(const Points& pts) {
    std::vector<std::size_t> o(pts.x.size());
    std::iota(o.begin(), o.end(), std::size_t(0));
    std::stable_sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return pts.x[a] < pts.x[b]; });
    for (std::size_t i = 0; i < o.size(); ++i) {
        if (pts.P[o[i]] < 0.5) continue;
        if (i == 0) return pts.x[o[0]];
        const double x0 = pts.x[o[i - 1]], x1 = pts.x[o[i]], p0 = pts.P[o[i - 1]], p1 = pts.P[o[i]];
        return p1 > p0 ? x0 + (x1 - x0) * (0.5 - p0) / (p1 - p0) : x1;
    }
    return pts.x[o[o.size() / 2]];
}

}  // namespace

double rosinRammlerPassing(double x, double x50, double n) {
    if (!(x > 0.0)) return 0.0;
    return -std::expm1(-std::numbers::ln2 * std::pow(x / x50, n));
}

double swebrecPassing(double x, double x50, double xmax, double b) {
    if (x >= xmax) return 1.0;
    if (!(x > 0.0)) return 0.0;
    return 1.0 / (1.0 + std::pow(std::log(xmax / x) / std::log(xmax / x50), b));
}

RosinRammlerFit fitRosinRammler(const std::vector<double>& xIn, const std::vector<double>& PIn) {
    const Points pts = validPoints(xIn, PIn);
    RosinRammlerFit fit;
    if (pts.x.size() < 3) return fit;
    // Start: ln(-ln(1 - P)) = n ln x + ln ln2 - n ln x50.
    std::vector<double> lx, ly;
    for (std::size_t i = 0; i < pts.x.size(); ++i)
        if (pts.P[i] > 0.0 && pts.P[i] < 1.0) {
            lx.push_back(std::log(pts.x[i]));
            ly.push_back(std::log(-std::log1p(-pts.P[i])));
        }
    const auto m = static_cast<Eigen::Index>(pts.x.size());
    auto residual = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        if (!(p[1] > 0.0) || !(std::abs(p[0]) < 700.0)) return false;
        const double x50 = std::exp(p[0]);
        for (Eigen::Index i = 0; i < m; ++i) r[i] = rosinRammlerPassing(pts.x[i], x50, p[1]) - pts.P[i];
        return true;
    };
    // Starts: the regression's, and the best three of the curve's median with uniformity indices
    // from 0.5 to 4096 (sizes bunched round one value want a steep curve the regression's start
    // does not lead to)
    struct Start { Eigen::Vector2d p; double sse; };
    std::vector<Start> grid;
    Eigen::VectorXd r(m);
    const double lnMedian = std::log(medianSize(pts));
    for (double n = 0.5; n <= 4096.0; n *= 2.0)
        if (const Eigen::Vector2d p(lnMedian, n); residual(p, r)) grid.push_back({p, r.squaredNorm()});
    std::stable_sort(grid.begin(), grid.end(), [](const Start& a, const Start& b) { return a.sse < b.sse; });
    std::vector<Eigen::Vector2d> starts;
    double slope, intercept;
    if (lineFit(lx, ly, slope, intercept) && slope > 0.0)
        starts.emplace_back((std::log(std::numbers::ln2) - intercept) / slope, slope);
    for (std::size_t k = 0; k < std::min<std::size_t>(3, grid.size()); ++k) starts.push_back(grid[k].p);
    LmResult lm;
    for (const Eigen::Vector2d& start : starts)
        if (const LmResult trial = levenbergMarquardt(residual, start, m); trial.ok && trial.sse < lm.sse) lm = trial;
    if (!lm.ok) return fit;
    fit.x50 = std::exp(lm.p[0]);
    fit.n = lm.p[1];
    fit.iterations = lm.iterations;
    fit.ok = true;
    goodness(pts, lm.sse, fit.r2, fit.rms);
    return fit;
}

SwebrecFit fitSwebrec(const std::vector<double>& xIn, const std::vector<double>& PIn) {
    const Points pts = validPoints(xIn, PIn);
    SwebrecFit fit;
    if (pts.x.size() < 4) return fit;
    const auto m = static_cast<Eigen::Index>(pts.x.size());
    // Parameters (ln x50, ln ln(xmax/x50), b); xmax is the largest size there is, so not below the
    // largest fragment (the curve would pass all of it, and the sizes up to it, short of it)
    const double x50 = medianSize(pts), xl = *std::max_element(pts.x.begin(), pts.x.end());
    auto residual = [&](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
        if (!(p[2] > 0.0) || !(std::abs(p[0]) < 700.0) || !(p[1] > -50.0 && p[1] < 5.0)) return false;
        const double x50 = std::exp(p[0]), xmax = x50 * std::exp(std::exp(p[1]));
        if (!(xmax >= xl)) return false;
        for (Eigen::Index i = 0; i < m; ++i) r[i] = swebrecPassing(pts.x[i], x50, xmax, p[2]) - pts.P[i];
        return true;
    };
    // Starts: x50 from the curve, xmax a little to far above the largest size, b by regression.
    struct Start { Eigen::Vector3d p; double sse; };
    std::vector<Start> starts;
    Eigen::VectorXd r(m);
    for (double f : {1.0001, 1.001, 1.01, 1.03, 1.1, 1.3, 1.6, 2.0, 3.0, 5.0, 10.0}) {
        const double xmax = xl * f;
        if (!(xmax > x50 * (1.0 + 1e-9))) continue;
        const double L50 = std::log(xmax / x50);
        double szz = 0.0, szy = 0.0;
        for (std::size_t i = 0; i < pts.x.size(); ++i)
            if (pts.P[i] > 0.0 && pts.P[i] < 1.0 && pts.x[i] < xmax) {
                const double z = std::log(std::log(xmax / pts.x[i]) / L50), y = std::log(1.0 / pts.P[i] - 1.0);
                szz += z * z;
                szy += z * y;
            }
        if (!(szz > 0.0) || !(szy > 0.0)) continue;
        const Eigen::Vector3d p(std::log(x50), std::log(L50), szy / szz);
        if (!residual(p, r)) continue;
        starts.push_back({p, r.squaredNorm()});
    }
    std::stable_sort(starts.begin(), starts.end(), [](const Start& a, const Start& b) { return a.sse < b.sse; });
    LmResult best;
    for (std::size_t s = 0; s < std::min<std::size_t>(3, starts.size()); ++s) {
        const LmResult lm = levenbergMarquardt(residual, starts[s].p, m);
        if (lm.ok && lm.sse < best.sse) best = lm;
    }
    if (!best.ok) return fit;
    fit.x50 = std::exp(best.p[0]);
    fit.xmax = fit.x50 * std::exp(std::exp(best.p[1]));
    fit.b = best.p[2];
    fit.iterations = best.iterations;
    fit.ok = true;
    fit.bounded = fit.xmax <= 10.0 * xl;
    goodness(pts, best.sse, fit.r2, fit.rms);
    return fit;
}

double passingSize(const SizeDistribution& d, double fraction) {
    const auto& s = d.size;
    const auto& P = d.passingMid;
    if (s.empty()) return kNaN;
    if (fraction <= P.front()) return s.front();
    if (fraction >= P.back()) return s.back();
    const std::size_t i = static_cast<std::size_t>(std::lower_bound(P.begin(), P.end(), fraction) - P.begin());
    return s[i - 1] + (s[i] - s[i - 1]) * (fraction - P[i - 1]) / (P[i] - P[i - 1]);
}

SizeDistribution sizeDistribution(const std::vector<double>& sizes, const std::vector<double>& masses) {
    if (sizes.size() != masses.size()) throw std::invalid_argument("sizeDistribution: sizes and masses differ in length");
    for (std::size_t i = 0; i < sizes.size(); ++i)
        if (!(sizes[i] > 0.0) || !std::isfinite(sizes[i]) || !(masses[i] > 0.0) || !std::isfinite(masses[i]))
            throw std::invalid_argument(fmt::format(
                "sizeDistribution: fragment {} has size {} and mass {} (both must be finite and > 0)", i, sizes[i],
                masses[i]));
    SizeDistribution d;
    d.fragments = static_cast<long>(sizes.size());
    std::vector<std::size_t> o(sizes.size());
    std::iota(o.begin(), o.end(), std::size_t(0));
    std::stable_sort(o.begin(), o.end(), [&](std::size_t a, std::size_t b) { return sizes[a] < sizes[b]; });
    for (std::size_t i : o) {
        if (!d.size.empty() && d.size.back() == sizes[i]) d.mass.back() += masses[i];
        else {
            d.size.push_back(sizes[i]);
            d.mass.push_back(masses[i]);
        }
    }
    // Cumulative sums in ascending size order (the same whatever the input order).
    for (double m : d.mass) d.totalMass += m;
    double below = 0.0;
    for (double m : d.mass) {
        d.passingMid.push_back((below + 0.5 * m) / d.totalMass);
        below += m;
        d.passing.push_back(below / d.totalMass);
    }
    if (!d.passing.empty()) d.passing.back() = 1.0;
    d.x20 = passingSize(d, 0.2);
    d.x50 = passingSize(d, 0.5);
    d.x80 = passingSize(d, 0.8);
    d.rosinRammler = fitRosinRammler(d.size, d.passingMid);
    d.swebrec = fitSwebrec(d.size, d.passingMid);
    return d;
}

SizeDistribution sizeDistribution(const FragmentReport& report) {
    std::vector<double> sizes, masses;
    for (const Fragment& f : report.fragments) {
        sizes.push_back(f.diameter);
        masses.push_back(f.mass);
    }
    return sizeDistribution(sizes, masses);
}

JsonObject sizeDistributionJson(const SizeDistribution& d) {
    JsonObject rr, sw, j;
    rr.add("ok", d.rosinRammler.ok).add("x50", d.rosinRammler.x50).add("n", d.rosinRammler.n)
        .add("r2", d.rosinRammler.r2).add("rms", d.rosinRammler.rms);
    sw.add("ok", d.swebrec.ok).add("bounded", d.swebrec.bounded).add("x50", d.swebrec.x50).add("xmax", d.swebrec.xmax).add("b", d.swebrec.b)
        .add("r2", d.swebrec.r2).add("rms", d.swebrec.rms);
    j.add("fragments", d.fragments)
        .add("distinct_sizes", static_cast<long>(d.size.size()))
        .add("total_mass", d.totalMass)
        .add("smallest", d.size.empty() ? kNaN : d.size.front())
        .add("largest", d.size.empty() ? kNaN : d.size.back())
        .add("x20", d.x20)
        .add("x50", d.x50)
        .add("x80", d.x80)
        .add("rosin_rammler", rr)
        .add("swebrec", sw);
    return j;
}

std::string passingCurveCsv(const SizeDistribution& d) {
    std::string csv = "size,mass,passing,passing_mid,rosin_rammler,swebrec\n";
    for (std::size_t i = 0; i < d.size.size(); ++i) {
        const double rr = d.rosinRammler.ok ? rosinRammlerPassing(d.size[i], d.rosinRammler.x50, d.rosinRammler.n) : kNaN;
        const double sw = d.swebrec.ok ? swebrecPassing(d.size[i], d.swebrec.x50, d.swebrec.xmax, d.swebrec.b) : kNaN;
        csv += fmt::format("{},{},{},{},{},{}\n", d.size[i], d.mass[i], d.passing[i], d.passingMid[i], rr, sw);
    }
    return csv;
}

}  // namespace blastsph
