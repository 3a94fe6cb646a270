// Advice on valid cases that are known to behave badly (see CaseWarnings.hpp).
#include "io/CaseWarnings.hpp"

#include <algorithm>
#include <fmt/format.h>

namespace blastsph {

std::vector<std::string> caseWarnings(const CaseSpec& spec) {
    std::vector<std::string> out;
    double smallestExplosiveHFactor = 1e300;
    for (const auto& r : spec.regions)
        if (spec.materials[r.material].kind() == MaterialKind::Explosive)
            smallestExplosiveHFactor = std::min(smallestExplosiveHFactor, r.hFactor);
    for (std::size_t k = 0; k < spec.detonators.size(); ++k) {
        const Vec3& n = spec.detonators[k].normal;
        const bool alongAxis = n.cwiseAbs().maxCoeff() > 1.0 - 1e-9;  // unit normal on a lattice axis
        if (alongAxis && smallestExplosiveHFactor < 2.0 && !spec.numerics.gradientCorrection)
            out.push_back(fmt::format(
                "{}:{}: key 'detonator[{}].normal': a plane front along a lattice axis is unstable with "
                "h_factor {:g} (the smallest of the explosive regions; its peak pressure overshoots and grows "
                "with distance, from the kernel's lattice error); set gradient_correction = true in [numerics], "
                "or h_factor = 2.0 for the charge it lights (docs/validation.md, 2D TNT slab)",
                spec.file.string(), spec.detonators[k].line, k, smallestExplosiveHFactor));
    }
    return out;
}

}  // namespace blastsph
