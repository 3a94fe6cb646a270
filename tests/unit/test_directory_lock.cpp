// Tests of the output folder's lock (io/DirectoryLock): one holder at a time, the holder's line
// in the lock file while it holds it, and nothing left in the file once it is released.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/DirectoryLock.hpp"

namespace fs = std::filesystem;
using blastsph::DirectoryLock;

static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

static fs::path freshDir() {
    const fs::path d = fs::temp_directory_path() / ("blastsph_lock_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

TEST(DirectoryLock, TheHolderNamesItselfAndTheLineGoesWithTheLock) {
    const fs::path d = freshDir();
    const fs::path file = d / DirectoryLock::kFileName;
    {
        const DirectoryLock lock(d);
        EXPECT_EQ(lock.warning(), "");
        const std::string line = slurp(file);
        EXPECT_EQ(line.rfind("pid " + std::to_string(::getpid()) + " on host ", 0), 0u) << line;
        EXPECT_NE(line.find(" since 20"), std::string::npos) << line;
        EXPECT_EQ(line.back(), '\n');
    }
    EXPECT_TRUE(fs::exists(file));
    EXPECT_EQ(slurp(file), "");
    fs::remove_all(d);
}

TEST(DirectoryLock, ASecondHolderIsRefusedWithTheFirstOnesLine) {
    // flock(2) locks belong to the open file description: a second open in the same process
    // conflicts with the first, as another process's would.
    const fs::path d = freshDir();
    const DirectoryLock first(d);
    try {
        const DirectoryLock second(d);
        FAIL() << "the second lock was granted";
    } catch (const std::runtime_error& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find("another blastsph run (pid " + std::to_string(::getpid()) + " on host "), std::string::npos)
            << msg;
        EXPECT_NE(msg.find(d.string()), std::string::npos) << msg;
    }
    // the refused attempt left the holder's line alone
    EXPECT_EQ(slurp(d / DirectoryLock::kFileName).rfind("pid ", 0), 0u);
    fs::remove_all(d);
}

TEST(DirectoryLock, ASymbolicLinkInItsPlaceIsNotFollowed) {
    // The holder's line would empty the link's target (a review found it); the run goes on
    // unlocked with a warning instead, and the target is untouched.
    const fs::path d = freshDir();
    const fs::path target = d / "precious.txt";
    std::ofstream(target) << "keep me\n";
    fs::create_symlink(target, d / DirectoryLock::kFileName);
    {
        const DirectoryLock lock(d);
        EXPECT_NE(lock.warning().find("the run goes on without a lock"), std::string::npos) << lock.warning();
    }
    EXPECT_EQ(slurp(target), "keep me\n");
    fs::remove_all(d);
}
