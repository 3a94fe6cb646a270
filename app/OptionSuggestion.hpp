// "Did you mean": the known option nearest a misspelt one on the command line (CLI11 only lists
// the arguments it did not expect). Nearest by the edit distance (core/EditDistance.hpp),
// within a third of the word's length and at most 2, so that a typo ("--thread", "--treshold", "--quite") gets a suggestion
// and an unrelated word gets none.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/EditDistance.hpp"

namespace blastsph {

/// The name in `names` nearest `word` (the first of equals), or "" when none is near enough.
inline std::string nearestName(const std::string& word, const std::vector<std::string>& names) {
    const std::size_t limit = std::min<std::size_t>(2, word.size() / 3);
    std::string best;
    std::size_t bestDistance = limit + 1;
    for (const std::string& name : names)
        if (const std::size_t d = editDistance(word, name); d < bestDistance) {
            bestDistance = d;
            best = name;
        }
    return best;
}

}  // namespace blastsph
