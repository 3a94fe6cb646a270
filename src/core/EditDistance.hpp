// Edit distance for "did you mean" hints (a misspelt case-file key, io/TomlTable.cpp; a misspelt
// command-line option, app/OptionSuggestion.hpp): the optimal string alignment distance,
// Levenshtein's insertions, deletions and substitutions plus swaps of two neighbouring
// characters, each 1 ("centre" and "center" are 1 apart).
#pragma once
#include <algorithm>
#include <cstddef>
#include <string_view>
#include <vector>

namespace blastsph {

inline std::size_t editDistance(std::string_view a, std::string_view b) {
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

}  // namespace blastsph
