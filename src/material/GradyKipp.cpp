// Grady-Kipp / Benz-Asphaug tensile damage: Weibull calibration and flaw assignment (Grady &
// Kipp 1980; Melosh et al. 1992; Benz & Asphaug 1995; physics.md section 4). See GradyKipp.hpp.
// Units: m^-3, m^3, Pa.
#include "material/GradyKipp.hpp"

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "physics/StressSplit.hpp"

namespace blastsph {

namespace {

// High 64 bits of the 128-bit product a*b, portable (no __int128).
std::uint64_t mulHigh(std::uint64_t a, std::uint64_t b, std::uint64_t& low) {
    const std::uint64_t aLo = a & 0xffffffffu, aHi = a >> 32;
    const std::uint64_t bLo = b & 0xffffffffu, bHi = b >> 32;
    const std::uint64_t ll = aLo * bLo, lh = aLo * bHi, hl = aHi * bLo, hh = aHi * bHi;
    const std::uint64_t mid = (ll >> 32) + (lh & 0xffffffffu) + (hl & 0xffffffffu);
    low = (mid << 32) | (ll & 0xffffffffu);
    return hh + (lh >> 32) + (hl >> 32) + (mid >> 32);
}

// Uniform integer in [0, n), n >= 1: Lemire (2019) multiply-and-reject, unbiased and fully
// determined by the generator's output sequence (unlike std::uniform_int_distribution).
std::uint64_t uniformBelow(std::mt19937_64& rng, std::uint64_t n) {
    std::uint64_t low;
    std::uint64_t high = mulHigh(rng(), n, low);
    if (low < n) {
        const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
        while (low < threshold) high = mulHigh(rng(), n, low);
    }
    return high;
}

}  // namespace

Weibull Weibull::fromStrength(double m, double sigmaT, double E, double Vref) {
    if (!(m > 0.0) || !(sigmaT > 0.0) || !(E > 0.0) || !(Vref > 0.0))
        throw std::invalid_argument("Weibull::fromStrength: m, sigmaT, E and Vref must be > 0");
    // k = (E/sigmaT)^m / Vref, in logs to stay in range for large m.
    return {std::exp(m * std::log(E / sigmaT)) / Vref, m};
}

FlawTable::FlawTable(std::vector<std::size_t> offsets, std::vector<double> strains)
    : offsets_(std::move(offsets)), strains_(std::move(strains)) {
    if (offsets_.empty() || offsets_.front() != 0 || offsets_.back() != strains_.size())
        throw std::invalid_argument("FlawTable: offsets must start at 0 and end at strains.size()");
    for (std::size_t i = 0; i + 1 < offsets_.size(); ++i) {
        if (offsets_[i + 1] < offsets_[i] || offsets_[i + 1] > strains_.size())
            throw std::invalid_argument("FlawTable: offsets must be non-decreasing and within the strains");
        if (!std::is_sorted(strains_.begin() + offsets_[i], strains_.begin() + offsets_[i + 1]))
            throw std::invalid_argument("FlawTable: a particle's activation strains must be sorted");
    }
}

FlawTable FlawTable::assign(std::size_t nParticles, double Vtotal, const Weibull& w,
                            std::uint64_t seed, int minFlaws) {
    if (!(Vtotal > 0.0) || !(w.k > 0.0) || !(w.m > 0.0))
        throw std::invalid_argument("FlawTable::assign: Vtotal, k and m must be > 0");
    if (minFlaws < 1) throw std::invalid_argument("FlawTable::assign: minFlaws must be >= 1");
    if (static_cast<double>(nParticles) * minFlaws > kMaxFlaws)
        throw std::invalid_argument("min_flaws = " + std::to_string(minFlaws) + " for " + std::to_string(nParticles) +
                                    " rock particles would assign more than 5e8 flaws (4 GB): lower min_flaws");
    if (nParticles > std::numeric_limits<std::uint32_t>::max())
        throw std::invalid_argument("FlawTable::assign: too many particles");
    FlawTable t;
    t.offsets_.assign(nParticles + 1, 0);
    if (nParticles == 0) return t;

    // Pass 1: owner of every flaw j = 1, 2, ... until each particle has minFlaws (coupon collector).
    std::mt19937_64 rng(seed);
    std::vector<std::uint32_t> owner;
    const double n = static_cast<double>(nParticles);
    owner.reserve(static_cast<std::size_t>(n * (std::log(n) + minFlaws)) + 16);  // E = N H_N for one
    std::vector<std::size_t>& count = t.offsets_;  // count[i + 1] = flaws of particle i
    std::size_t uncovered = nParticles;
    while (uncovered > 0) {
        const auto i = static_cast<std::uint32_t>(uniformBelow(rng, nParticles));
        owner.push_back(i);
        if (++count[i + 1] == static_cast<std::size_t>(minFlaws)) --uncovered;
    }
    // Pass 2: CSR offsets, then strains in increasing j (so sorted within each particle).
    for (std::size_t i = 0; i < nParticles; ++i) t.offsets_[i + 1] += t.offsets_[i];
    t.strains_.resize(owner.size());
    std::vector<std::size_t> fill(t.offsets_.begin(), t.offsets_.end() - 1);
    for (std::size_t j = 0; j < owner.size(); ++j)
        t.strains_[fill[owner[j]]++] = w.activationStrain(j + 1, Vtotal);
    return t;
}

double localTensileStrain(const Mat3& sigmaUndamaged, double E) {
    return maxPrincipalStress(sigmaUndamaged) / E;
}

}  // namespace blastsph
