#include "core/Ranks.hpp"

namespace blastsph {

namespace {
const Ranks* worldRanks = nullptr;
}

const Ranks& Ranks::serial() {
    static const Ranks one;
    return one;
}

const Ranks& Ranks::world() { return worldRanks ? *worldRanks : serial(); }

void Ranks::setWorld(const Ranks* world) { worldRanks = world; }

}  // namespace blastsph
