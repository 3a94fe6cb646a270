// First-arrival lighting times of a decked charge (see DeckedLighting.hpp): Dijkstra's algorithm
// over the charge's lattice links, each particle carrying the source of its time.
#include "sim/DeckedLighting.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <queue>
#include <utility>

#include "sim/Charges.hpp"

namespace blastsph {

void firstArrivalTimes(const std::vector<Vec3>& x, const std::vector<double>& spacing, const std::vector<int>& deckOf,
                       const std::vector<double>& speed, std::vector<LightingSource>& sources,
                       std::vector<int>& sourceOf, std::vector<double>& burnTime, double linkFactor) {
    const std::size_t n = x.size();
    std::vector<bool> member(n);
    for (std::size_t a = 0; a < n; ++a) member[a] = deckOf[a] >= 0;
    // the links of the decked particles in one array (compressed rows: those of a lie in
    // links[first[a]] .. links[first[a + 1]]), counted in a first pass and filled in a second: a
    // list per particle held about 290 bytes a decked particle at the set-up's peak, these about 120
    // in 3D (26 links of 4 bytes; the case has at most 1e8 particles; docs/design.md "Detonators")
    std::vector<std::size_t> first(n + 1, 0);
    forEachLink(x, spacing, member, linkFactor, [&](std::size_t a, std::size_t b) { ++first[a + 1], ++first[b + 1]; });
    for (std::size_t a = 0; a < n; ++a) first[a + 1] += first[a];
    std::vector<std::uint32_t> links(first[n]);
    std::vector<std::size_t> filled(first.begin(), first.end() - 1);
    forEachLink(x, spacing, member, linkFactor, [&](std::size_t a, std::size_t b) {
        links[filled[a]++] = static_cast<std::uint32_t>(b);
        links[filled[b]++] = static_cast<std::uint32_t>(a);
    });
    filled.clear();
    filled.shrink_to_fit();
    using Entry = std::pair<double, std::size_t>;  // (time, particle): the earliest first
    std::priority_queue<Entry, std::vector<Entry>, std::greater<>> front;
    for (std::size_t a = 0; a < n; ++a)
        if (member[a] && std::isfinite(burnTime[a])) front.emplace(burnTime[a], a);
    while (!front.empty()) {
        const auto [t, a] = front.top();
        front.pop();
        if (t > burnTime[a]) continue;  // reached earlier since it was queued
        const int s = sourceOf[a];
        for (std::size_t i = first[a]; i < first[a + 1]; ++i) {
            const std::size_t b = links[i];
            double tb;
            int sb = s;
            if (deckOf[b] == sources[static_cast<std::size_t>(s)].deck) {
                tb = sources[static_cast<std::size_t>(s)].time + sources[static_cast<std::size_t>(s)].distance(x[b]) / speed[b];
            } else {  // into another deck: the front goes on from the particle it reaches
                tb = t + (x[b] - x[a]).norm() * 0.5 * (1.0 / speed[a] + 1.0 / speed[b]);
                sb = -1;
            }
            if (!(tb < burnTime[b])) continue;
            if (sb < 0) {
                sources.push_back(LightingSource{x[b], Vec3::Zero(), tb, deckOf[b]});
                sb = static_cast<int>(sources.size() - 1);
            }
            burnTime[b] = tb;
            sourceOf[b] = sb;
            front.emplace(tb, b);
        }
    }
}

}  // namespace blastsph
