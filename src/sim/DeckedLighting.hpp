// Lighting times in a charge of several explosives (a decked charge: a booster below an emulsion
// column, say). physics.md's program burn lights a particle at t_k + |x - x_k| / D_CJ (Eq. 1's
// t_b), a straight line at one detonation speed. Across decks of different D_CJ the front's first
// arrival is Huygens' construction instead, t(x) = min over paths of the integral of ds / D_CJ(s):
// a straight line within the detonator's own deck, refracted where the front enters the next.
// The straight line at each particle's own D_CJ lit the second deck of a 15 mm emulsion deck
// below TNT 0.57 us before the front reached it, and the reverse stack 0.56 us late, squeezing the
// unlit explosive until the run blew up (a review, 2026-12-25).
#pragma once
#include <cmath>
#include <cstddef>
#include <vector>

#include "core/Dim.hpp"

namespace blastsph {

/// Where a particle's lighting time comes from: a detonator (a point, or a plane with a unit
/// normal) or a particle of another deck where the front entered this one (a point).
struct LightingSource {
    Vec3 point = Vec3::Zero();
    Vec3 normal = Vec3::Zero();  ///< zero for a point source
    double time = 0;
    int deck = -1;               ///< the deck it lights in straight lines
    double distance(const Vec3& x) const {
        return normal.squaredNorm() > 0 ? std::abs((x - point).dot(normal)) : (x - point).norm();
    }
};

/// First-arrival lighting times over the links of `deckOf`'s particles (-1: not in a decked
/// charge). On entry `burnTime[a]` is the straight-line time from `sources[sourceOf[a]]` for the
/// particles of a detonator's deck, infinity elsewhere; on return every linked particle holds the
/// earliest time of a path of links: straight lines from a source within its deck (exact there),
/// and where a link crosses into another deck the front goes on from the particle it reaches, at
/// the mean of the two decks' 1/D_CJ along the link (Dijkstra's algorithm with the sources carried
/// along, so that within a deck the times are straight lines, not the lattice's zigzags).
/// `speed[a]` is the particle's D_CJ; links as explosiveCharges makes them (linkFactor spacings).
void firstArrivalTimes(const std::vector<Vec3>& x, const std::vector<double>& spacing, const std::vector<int>& deckOf,
                       const std::vector<double>& speed, std::vector<LightingSource>& sources,
                       std::vector<int>& sourceOf, std::vector<double>& burnTime, double linkFactor = 1.8);

}  // namespace blastsph
