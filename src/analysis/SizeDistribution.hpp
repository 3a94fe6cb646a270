// Fragment size distribution: mass-passing curve, percentiles and fits of the Rosin-Rammler and
// Swebrec functions, as used for blast fragmentation (Rosin & Rammler 1933; Ouchterlony 2005,
// "The Swebrec function", Min. Technol. 114).
//
// Passing curve. Fragments are sorted by size x (equivalent diameter); equal sizes are merged into
//   one point. passing[i] = mass fraction of fragments with size <= size[i] (the sieve curve, last
//   point 1). Percentiles and fits use the mid-step plotting position
//   passingMid[i] = (passing[i-1] + passing[i])/2 (passing[-1] = 0), the unbiased estimate of the
//   continuous curve at size[i]: with n equal-mass fragments at the quantiles F^-1((i+1/2)/n) of a
//   distribution F it reproduces F exactly.
// Percentiles. x_p = size at which passingMid reaches p, linear interpolation in x between
//   points; size[0] below the first point, the largest size above the last.
// Fits (least squares of the passing fraction over the curve points, each point weight 1):
//   Rosin-Rammler  P(x) = 1 - exp(-ln2 (x/x50)^n), parameters x50 > 0, n > 0 (x50 = x_c (ln2)^(1/n)
//     of the form 1 - exp(-(x/x_c)^n)); starts from linear regression of ln(-ln(1 - P)) on ln x
//     and from the three best of the curve's x50 with n = 0.5, 1, 2, ... 4096, the best refined
//     fit kept (sizes bunched round one value want a steep curve the regression's start does not
//     lead to).
//   Swebrec        P(x) = 1/(1 + (ln(xmax/x)/ln(xmax/x50))^b) for x < xmax, 1 for x >= xmax,
//     parameters 0 < x50 < xmax, xmax >= the largest size (it is the largest size there is), b > 0;
//     starts: x50 from the curve, xmax = largest size x {1.0001 ... 10}, b by regression of
//     ln(1/P - 1) on ln(ln(xmax/x)/ln(xmax/x50)), the best three refined.
//   Both refined by Levenberg-Marquardt (numerical Jacobian) in the parameters (ln x50, n) and
//   (ln x50, ln ln(xmax/x50), b); a refinement that reaches its 200 iterations without a minimum
//   does not count. Goodness of fit: R^2 = 1 - SS_res/SS_tot of the passing
//   fraction, rms = sqrt(SS_res/points). A fit needs more points than parameters (ok = false and
//   NaN parameters otherwise).
// Units: sizes in m (any length unit), masses in kg (any), passing fractions in [0, 1].
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "io/Json.hpp"

namespace blastsph {

struct FragmentReport;

struct RosinRammlerFit {
    double x50 = std::numeric_limits<double>::quiet_NaN();
    double n = std::numeric_limits<double>::quiet_NaN();
    double r2 = std::numeric_limits<double>::quiet_NaN();
    double rms = std::numeric_limits<double>::quiet_NaN();
    int iterations = 0;
    bool ok = false;
};

struct SwebrecFit {
    double x50 = std::numeric_limits<double>::quiet_NaN();
    double xmax = std::numeric_limits<double>::quiet_NaN();
    double b = std::numeric_limits<double>::quiet_NaN();
    double r2 = std::numeric_limits<double>::quiet_NaN();
    double rms = std::numeric_limits<double>::quiet_NaN();
    int iterations = 0;
    bool ok = false;
    /// xmax within 10 times the largest size: a maximum size that means something. A fit whose xmax
    /// runs away (1e60 m and b ~ 300 on samples with no upper bound below the largest fragment)
    /// tends to a curve without a maximum: reported, but flagged unbounded.
    bool bounded = false;
};

struct SizeDistribution {
    std::vector<double> size;        ///< distinct sizes, ascending
    std::vector<double> mass;        ///< total mass of the fragments of each size
    std::vector<double> passing;     ///< mass fraction with size <= size[i]
    std::vector<double> passingMid;  ///< mid-step plotting position (used by percentiles and fits)
    long fragments = 0;
    double totalMass = 0;
    double x20 = std::numeric_limits<double>::quiet_NaN();
    double x50 = std::numeric_limits<double>::quiet_NaN();
    double x80 = std::numeric_limits<double>::quiet_NaN();
    RosinRammlerFit rosinRammler;
    SwebrecFit swebrec;
};

/// Passing curve, x20/x50/x80 and both fits from fragment sizes and masses (equal lengths, each
/// size and mass finite and > 0; std::invalid_argument otherwise). No fragments: empty curve,
/// NaN percentiles, fits not ok.
SizeDistribution sizeDistribution(const std::vector<double>& sizes, const std::vector<double>& masses);

/// The same from a fragment report: equivalent diameters and masses of its fragments.
SizeDistribution sizeDistribution(const FragmentReport& report);

/// Size at which the (mid-step) passing fraction reaches `fraction` (see header); NaN if empty.
double passingSize(const SizeDistribution& d, double fraction);

double rosinRammlerPassing(double x, double x50, double n);
double swebrecPassing(double x, double x50, double xmax, double b);

/// Least-squares fits of passing fractions P at sizes x (x > 0 ascending not required).
RosinRammlerFit fitRosinRammler(const std::vector<double>& x, const std::vector<double>& P);
SwebrecFit fitSwebrec(const std::vector<double>& x, const std::vector<double>& P);

/// Summary: fragments, total mass, x20/x50/x80, both fits with R^2 and rms.
JsonObject sizeDistributionJson(const SizeDistribution& d);

/// The curve: size,mass,passing,passing_mid,rosin_rammler,swebrec (the last two: fitted values).
std::string passingCurveCsv(const SizeDistribution& d);

}  // namespace blastsph
