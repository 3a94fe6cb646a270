// Restart, graceful stop and atomic output through the CLI:
//  - a run stopped by a STOP file (at step 20) and restarted from its checkpoint gives outputs
//    bitwise identical to an uninterrupted run (snapshots, profiles, gauges, PVD, summary except
//    wall-clock figures), in 1D with burn and in 2D with damage;
//  - SIGINT stops a run cleanly (exit code 4) with a checkpoint;
//  - a run killed with SIGKILL at several moments leaves every file it wrote complete and readable;
//  - a corrupted checkpoint is refused with a clear error.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "io/VtuReader.hpp"

namespace fs = std::filesystem;

namespace {

const std::string exe = BLASTSPH_EXE;
const std::string cases = std::string(BLASTSPH_SOURCE_DIR) + "/tests/verification/cases/";

int sh(const std::string& cmd) {
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

std::string withoutWallClock(const std::string& json) {
    std::istringstream in(json);
    std::string line, out;
    while (std::getline(in, line))
        if (line.find("wall_time") == std::string::npos && line.find("per_s") == std::string::npos) out += line + "\n";
    return out;
}

fs::path fresh(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("blastsph_restart_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(d);
    return d;
}

void expectSameOutputs(const fs::path& a, const fs::path& b) {
    int files = 0;
    for (const auto& e : fs::recursive_directory_iterator(a)) {
        if (!e.is_regular_file()) continue;
        const fs::path rel = fs::relative(e.path(), a);
        if (rel.filename() == "summary.json") {
            EXPECT_EQ(withoutWallClock(slurp(e.path())), withoutWallClock(slurp(b / rel)));
        } else {
            ASSERT_TRUE(fs::exists(b / rel)) << rel;
            EXPECT_TRUE(slurp(e.path()) == slurp(b / rel)) << "differs after restart: " << rel;
        }
        ++files;
    }
    EXPECT_GT(files, 5);
}

void stopAndRestartIsBitwiseIdentical(const std::string& caseFile) {
    const fs::path a = fresh("A"), b = fresh("B");
    ASSERT_EQ(sh(exe + " run " + cases + caseFile + " -o " + a.string() + " -q --threads 1"), 0);
    fs::create_directories(b);
    std::ofstream(b / "STOP") << "stop\n";  // stops at the first check (step 20)
    ASSERT_EQ(sh(exe + " run " + cases + caseFile + " -o " + b.string() + " -q --threads 1"), 4);
    ASSERT_FALSE(fs::exists(b / "STOP")) << "the STOP file is consumed";
    fs::path ckpt;
    for (const auto& e : fs::directory_iterator(b / "checkpoints")) ckpt = e.path();
    ASSERT_FALSE(ckpt.empty());
    ASSERT_EQ(sh(exe + " run " + cases + caseFile + " -o " + b.string() + " -q --threads 1 --restart " + ckpt.string()), 0);
    fs::remove_all(b / "checkpoints");
    fs::remove(b / "snapshots" / "stopped_state.vtu");
    if (fs::exists(b / "profiles" / "stopped_state.csv")) fs::remove(b / "profiles" / "stopped_state.csv");
    expectSameOutputs(a, b);
    fs::remove_all(a);
    fs::remove_all(b);
}

}  // namespace

TEST(Restart, Tnt1dStoppedAndRestartedIsBitwiseIdentical) { stopAndRestartIsBitwiseIdentical("tnt_1d_short.toml"); }

TEST(Restart, RockWithDamageStoppedAndRestartedIsBitwiseIdentical) {
    stopAndRestartIsBitwiseIdentical("rock_small_short.toml");
}

TEST(Restart, SigintStopsCleanlyWithACheckpoint) {
    const fs::path d = fresh("sigint");
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        execl(exe.c_str(), exe.c_str(), "run", (cases + "rock_small_short.toml").c_str(), "-o", d.c_str(), "-q",
              "--threads", "1", static_cast<char*>(nullptr));
        _exit(127);
    }
    for (int i = 0; i < 200 && !fs::exists(d / "snapshots" / "snap_0000.vtu"); ++i) usleep(50000);
    usleep(300000);
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 4) << "stopped runs exit with code 4";
    EXPECT_TRUE(fs::exists(d / "checkpoints"));
    EXPECT_TRUE(fs::exists(d / "snapshots" / "stopped_state.vtu"));
    fs::remove_all(d);
}

TEST(Restart, SigkillLeavesEveryFileIntact) {
    int filesChecked = 0, checkpointsResumed = 0;
    for (int delayMs : {150, 400, 800, 1300, 2000}) {
        const fs::path d = fresh("kill" + std::to_string(delayMs));
        const pid_t pid = fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            execl(exe.c_str(), exe.c_str(), "run", (cases + "tnt_1d_short.toml").c_str(), "-o", d.c_str(), "-q",
                  "--threads", "1", "--checkpoint-every", "0.5e-6", static_cast<char*>(nullptr));
            _exit(127);
        }
        usleep(delayMs * 1000);
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        if (!fs::exists(d)) continue;
        std::vector<fs::path> files;  // listed first: the resumed run below writes under d
        for (const auto& e : fs::recursive_directory_iterator(d))
            if (e.is_regular_file()) files.push_back(e.path());
        fs::path checkpoint;
        for (const fs::path& f : files) {
            const std::string name = f.filename().string();
            if (name.find(".tmp.") != std::string::npos) continue;  // an unfinished temporary, never a target name
            const std::string text = slurp(f);
            ++filesChecked;
            if (f.extension() == ".vtu") {
                EXPECT_NO_THROW(blastsph::readVtu(f)) << f;
            } else if (f.extension() == ".csv" || f.extension() == ".pvd" || f.extension() == ".toml" ||
                       f.extension() == ".json") {
                ASSERT_FALSE(text.empty()) << f;
                EXPECT_EQ(text.back(), '\n') << "truncated: " << f;
            } else if (f.extension() == ".bsph") {
                checkpoint = std::max(checkpoint, f);  // the newest (names carry the step)
            }
        }
        if (!checkpoint.empty()) {
            EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + (d / "resumed").string() +
                         " -q --threads 1 --restart " + checkpoint.string()),
                      0)
                << "checkpoint not usable: " << checkpoint;
            ++checkpointsResumed;
        }
        fs::remove_all(d);
    }
    std::printf("SIGKILL at 5 moments: %d files checked, %d checkpoints resumed\n", filesChecked, checkpointsResumed);
    EXPECT_GT(filesChecked, 0);
    EXPECT_GT(checkpointsResumed, 0);  // the later kills find checkpoints
}

TEST(Restart, CorruptCheckpointIsRefused) {
    const fs::path d = fresh("corrupt");
    ASSERT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + d.string() + " -q --threads 1 --checkpoint-every 2e-6"), 0);
    fs::path ckpt;
    for (const auto& e : fs::directory_iterator(d / "checkpoints")) ckpt = e.path();
    ASSERT_FALSE(ckpt.empty());
    std::string bytes = slurp(ckpt);
    bytes[bytes.size() / 2] ^= 0x5A;
    std::ofstream(ckpt, std::ios::binary) << bytes;
    const fs::path err = d / "err.txt";
    EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + d.string() + " -q --restart " + ckpt.string() + " 2> " +
                 err.string()),
              1);
    EXPECT_NE(slurp(err).find("checksum"), std::string::npos) << slurp(err);
    // into a new output directory: refused before anything is written there
    const fs::path elsewhere = fresh("corrupt_elsewhere");
    EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + elsewhere.string() + " -q --restart " + ckpt.string() +
                 " 2> " + err.string()),
              1);
    EXPECT_NE(slurp(err).find(ckpt.string()), std::string::npos) << slurp(err);
    EXPECT_FALSE(fs::exists(elsewhere)) << "a refused restart wrote " << elsewhere;
    fs::remove_all(d);
}

// A checkpoint continues only the case it was written by: a changed smoothing length, burn,
// spacing or material parameter is refused (exit 1, naming the checkpoint, nothing written), as is a checkpoint past
// the case's end_time. A longer end_time is accepted: a run may be continued further.
TEST(Restart, CheckpointOfAnotherCaseIsRefused) {
    const fs::path d = fresh("other_case");
    ASSERT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + d.string() + " -q --threads 1 --checkpoint-every 2e-6"), 0);
    fs::path ckpt;
    for (const auto& e : fs::directory_iterator(d / "checkpoints"))
        if (ckpt.empty() || e.path() < ckpt) ckpt = e.path();  // the first, at 2 us
    ASSERT_FALSE(ckpt.empty());
    // The case with some lines changed (and its data file named by its full path), in d.
    using Edits = std::vector<std::pair<std::string, std::string>>;
    auto variant = [&](Edits edits) {
        std::string t = slurp(cases + "tnt_1d_short.toml");
        edits.emplace_back("\"../../../data/explosives/tnt.toml\"",
                           "\"" + std::string(BLASTSPH_SOURCE_DIR) + "/data/explosives/tnt.toml\"");
        for (const auto& [from, to] : edits) {
            const auto at = t.find(from);
            EXPECT_NE(at, std::string::npos) << from;
            if (at != std::string::npos) t.replace(at, from.size(), to);
        }
        const fs::path f = d / "variant.toml";
        std::ofstream(f, std::ios::binary) << t;
        return f;
    };
    struct Probe { Edits edits; std::string message; };
    const Probe probes[] = {{{{"h_factor = 2.0", "h_factor = 1.5"}}, "differs from the case's"},
                            {{{"n_b = 4", "n_b = 3"}}, "differs from the case's"},
                            {{{"spacing = 2.5e-5", "spacing = 2.4e-5"}}, "particles, the case"},
                            {{{"name = \"tnt\"\n", "name = \"tnt\"\nunreacted_bulk_modulus = 5e9\n"}},
                             "other parameters in the case than in the checkpoint"},
                            {{{"end_time = 4e-6", "end_time = 1.5e-6"}, {"times = [1e-6, 3e-6]", "times = [1e-6]"}},
                             "past the case's end_time"}};
    for (const Probe& p : probes) {
        const fs::path f = variant(p.edits);
        const fs::path out = fresh("other_case_out"), err = d / "err.txt";
        EXPECT_EQ(sh(exe + " run " + f.string() + " -o " + out.string() + " -q --restart " + ckpt.string() + " 2> " + err.string()), 1)
            << p.edits[0].second;
        EXPECT_NE(slurp(err).find(p.message), std::string::npos) << p.edits[0].second << ": " << slurp(err);
        EXPECT_NE(slurp(err).find(ckpt.string()), std::string::npos) << p.edits[0].second << ": " << slurp(err);
        EXPECT_FALSE(fs::exists(out)) << p.edits[0].second;
    }
    const fs::path longer = variant({{"end_time = 4e-6", "end_time = 5e-6"}});
    const fs::path out = fresh("other_case_longer");
    EXPECT_EQ(sh(exe + " run " + longer.string() + " -o " + out.string() + " -q --threads 1 --restart " + ckpt.string()), 0);
    fs::remove_all(out);
    fs::remove_all(d);
}
