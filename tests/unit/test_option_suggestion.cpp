// The "did you mean" of the command line (app/OptionSuggestion.hpp): the edit distance and the
// nearest option name within a third of the word's length, at most 2.
#include "OptionSuggestion.hpp"

#include <gtest/gtest.h>

using blastsph::editDistance;
using blastsph::nearestName;

TEST(OptionSuggestion, EditDistanceCountsEachEditOnce) {
    EXPECT_EQ(editDistance("", ""), 0u);
    EXPECT_EQ(editDistance("", "abc"), 3u);
    EXPECT_EQ(editDistance("abc", ""), 3u);
    EXPECT_EQ(editDistance("threads", "threads"), 0u);
    EXPECT_EQ(editDistance("thread", "threads"), 1u);      // insertion
    EXPECT_EQ(editDistance("threadss", "threads"), 1u);    // deletion
    EXPECT_EQ(editDistance("threads", "threeds"), 1u);     // substitution
    EXPECT_EQ(editDistance("quite", "quiet"), 1u);         // a swap of neighbours counts once
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);      // the textbook case
    EXPECT_EQ(editDistance("ca", "abc"), 3u);              // optimal string alignment, not Damerau's 2
    EXPECT_EQ(editDistance("time", "tiem"), editDistance("tiem", "time"));
}

TEST(OptionSuggestion, NearestNameWithinAThirdOfTheWordAndAtMostTwo) {
    const std::vector<std::string> run = {"help", "output", "threads", "quiet", "checkpoint-every", "restart"};
    EXPECT_EQ(nearestName("thread", run), "threads");
    EXPECT_EQ(nearestName("thredas", run), "threads");
    EXPECT_EQ(nearestName("quite", run), "quiet");
    EXPECT_EQ(nearestName("hlep", run), "help");
    EXPECT_EQ(nearestName("checkpoint-evry", run), "checkpoint-every");
    EXPECT_EQ(nearestName("restrat", run), "restart");
    EXPECT_EQ(nearestName("frobnicate", run), "");
    EXPECT_EQ(nearestName("thr", run), "");        // 3 letters: one edit allowed, "threads" is 4 away
    EXPECT_EQ(nearestName("ab", {"a", "ab"}), "ab");
    EXPECT_EQ(nearestName("ax", {"a"}), "");       // under 3 letters: only the name itself
    EXPECT_EQ(nearestName("outptu", {"output", "outpt"}), "output");  // the first of equals (1 and 1)
    EXPECT_EQ(nearestName("time", {}), "");
}
