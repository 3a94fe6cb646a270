// Particle storage: struct of arrays, one contiguous std::vector per field (architecture.md).
// Evolved fields (x, v, rho, e, S, alpha, damage) have a "half-step" copy used by the leapfrog
// integrator (sim/Leapfrog). All fields are permuted together by reorder() so that storage can be
// sorted by (material, cell) for memory locality; `id` keeps each particle's original index.
#pragma once
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/Dim.hpp"

namespace blastsph {

template <int D>
struct Particles {
    using Vec = typename Dim<D>::Vec;
    using Tensor = typename Dim<D>::Tensor;

    // identity and constants
    std::vector<std::int64_t> id;     ///< original index (stable across reordering)
    std::vector<int> material;        ///< index into the case's material list
    std::vector<double> mass;         ///< kg (per unit length/area in 1D/2D)
    std::vector<double> rho0;         ///< initial density of the particle (reference for h)
    std::vector<double> h0;           ///< initial smoothing length
    std::vector<double> spacing;      ///< initial particle spacing (Delta d of Eq. 29)
    std::vector<double> burnTime;     ///< program-burn lighting time t_b (explosives), else +inf
    std::vector<double> burnInterval; ///< Delta t_b of Eq. 2
    std::vector<int> flawSlot;        ///< row in the material's flaw table (solids with damage), else -1
    std::vector<double> flawStrength; ///< scales the flaw activation strains (joints < 1), default 1
    std::vector<int> body;            ///< rock body between open joints (side bits), 0 = not cut

    // evolved state
    std::vector<Vec> x, v;
    std::vector<double> rho, e, alpha;
    std::vector<Mat3> S;              ///< deviatoric stress (solids), 3x3
    std::vector<double> damage;       ///< tensile damage D in [0,1] (= damageRoot^3)
    std::vector<double> damageRoot;   ///< evolved variable D^(1/3) of the Grady-Kipp growth law
    std::vector<double> plasticStrain;///< accumulated plastic strain
    std::vector<double> peakSpeed;    ///< the largest |v| the particle has had at the end of a step (PPV)

    // leapfrog half-step copies
    std::vector<Vec> vHalf;
    std::vector<double> rhoHalf, eHalf, alphaHalf, damageRootHalf;
    std::vector<Mat3> SHalf;

    // derived state (recomputed from the evolved state every evaluation)
    std::vector<double> h, p, c, burnFraction;
    std::vector<Tensor> sigmaOverRho2;     ///< sigma/rho^2 as used in Eq. 20 (DxD block)
    std::vector<Tensor> artificialStress;  ///< R of Gray et al. (solids), DxD block
    std::vector<Mat3> stress;              ///< full damaged stress (solids), for output
    std::vector<Tensor> interfaceSigmaOverRho2; ///< sigma~/rho^2 (Eqs. 25-27) for gas next to rock
    std::vector<std::uint8_t> touchesRock;      ///< gas particle with rock neighbours

    // time derivatives
    std::vector<Vec> dvdt, xsph;
    std::vector<double> drhodt, dedt, dalphadt, ddamageRootdt, divv;
    std::vector<Tensor> gradv;
    std::vector<Mat3> dSdt;

    std::size_t size() const { return x.size(); }

    /// True when open joints cut the rock into bodies (some body id is not 0).
    bool cutByOpenJoints() const {
        for (int b : body)
            if (b != 0) return true;
        return false;
    }

    /// Apply f to every per-particle array (used to resize and permute them together).
    template <class F>
    void forEachArray(F&& f) {
        f(id); f(material); f(mass); f(rho0); f(h0); f(spacing); f(burnTime); f(burnInterval); f(flawSlot); f(flawStrength); f(body);
        f(x); f(v); f(rho); f(e); f(alpha); f(S); f(damage); f(damageRoot); f(plasticStrain); f(peakSpeed);
        f(vHalf); f(rhoHalf); f(eHalf); f(alphaHalf); f(damageRootHalf); f(SHalf);
        f(h); f(p); f(c); f(burnFraction); f(sigmaOverRho2); f(artificialStress); f(stress);
        f(interfaceSigmaOverRho2); f(touchesRock);
        f(dvdt); f(xsph); f(drhodt); f(dedt); f(dalphadt); f(ddamageRootdt); f(divv); f(gradv); f(dSdt);
    }

    /// Bytes one particle takes in the arrays above: the sum of their element sizes (resize(n)
    /// allocates at least n times this).
    static std::size_t bytesPerParticle() {
        Particles empty;
        std::size_t bytes = 0;
        empty.forEachArray([&bytes](auto& a) { bytes += sizeof(typename std::decay_t<decltype(a)>::value_type); });
        return bytes;
    }

    /// Resize every array to n (new entries value-initialised / zero).
    void resize(std::size_t n) {
        forEachArray([n](auto& a) {
            using T = typename std::decay_t<decltype(a)>::value_type;
            if constexpr (std::is_arithmetic_v<T>) a.resize(n, T(0));
            else a.resize(n, T::Zero());
        });
    }

    /// Free the arrays only solids use (a gas-only run does not need them).
    void dropSolidArrays() {
        auto drop = [](auto& a) { std::decay_t<decltype(a)>().swap(a); };
        drop(S); drop(SHalf); drop(dSdt); drop(stress); drop(artificialStress);
        drop(interfaceSigmaOverRho2); drop(touchesRock); drop(damageRoot); drop(damageRootHalf);
        drop(ddamageRootdt);
    }

    /// Permute all arrays: new[i] = old[order[i]] (arrays dropped by dropSolidArrays stay empty).
    void reorder(const std::vector<std::size_t>& order) {
        forEachArray([&order](auto& a) {
            if (a.empty()) return;
            // One scratch buffer per element type, swapped with the array: after the first
            // reordering no memory is allocated (fresh pages cost more than the copy itself).
            static std::decay_t<decltype(a)> scratch;  // reorder() runs on one thread; the copy inside is parallel
            scratch.resize(a.size());
            const std::size_t n = order.size();
#pragma omp parallel for schedule(static)
            for (std::size_t i = 0; i < n; ++i) scratch[i] = a[order[i]];
            a.swap(scratch);
        });
    }
};

}  // namespace blastsph
