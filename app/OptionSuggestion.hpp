// "Did you mean": the known option nearest a misspelt one on the command line (CLI11 only lists
// the arguments it did not expect). Nearest by the edit distance (insertions, deletions,
// substitutions and swaps of neighbouring characters, each 1), within a third of the word's
// length and at most 2, so that a typo ("--thread", "--treshold", "--quite") gets a suggestion
// and an unrelated word gets none.
#pragma once
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace blastsph {

/// Edit distance between a and b: insertions, deletions, substitutions and swaps of two
/// neighbouring characters, each 1 (the optimal string alignment distance).
inline std::size_t editDistance(const std::string& a, const std::string& b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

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
