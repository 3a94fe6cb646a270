// Restart, graceful stop and atomic output through the CLI:
//  - a run stopped by a STOP file (at step 20) and restarted from its checkpoint gives outputs
//    bitwise identical to an uninterrupted run (snapshots, profiles, gauges, PVD, summary except
//    wall-clock figures), in 1D with burn and in 2D with damage;
//  - SIGINT stops a run cleanly (exit code 4) with a checkpoint;
//  - a run killed with SIGKILL at several moments leaves every file it wrote complete and readable;
//  - a corrupted checkpoint is refused with a clear error;
//  - a run that completes with a large energy error says so (summary.json and stderr).
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include "io/Checkpoint.hpp"
#include "io/Vtu.hpp"
#include "io/VtuReader.hpp"
#include "sim/Outputs.hpp"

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

std::vector<fs::path>& handedOut() {
    static std::vector<fs::path> folders;
    return folders;
}

/// An empty folder name in the temporary folder for this test program.
fs::path fresh(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("blastsph_restart_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(d);
    handedOut().push_back(d);
    return d;
}

/// Every folder fresh() handed out is removed when the test program ends, also after a failed
/// test (an ASSERT returns before the test's own remove_all).
class RemoveFreshFolders : public ::testing::Environment {
  public:
    void TearDown() override {
        std::error_code ec;
        for (const fs::path& d : handedOut()) fs::remove_all(d, ec);
    }
};
[[maybe_unused]] ::testing::Environment* const kRemoveFreshFolders =
    ::testing::AddGlobalTestEnvironment(new RemoveFreshFolders);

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
    const fs::path log = fresh("stop_log");  // a file: removed at the end like the folders
    ASSERT_EQ(sh(exe + " run " + cases + caseFile + " -o " + b.string() + " -q --threads 1 2> " + log.string()), 4);
    ASSERT_FALSE(fs::exists(b / "STOP")) << "the STOP file is consumed";
    const std::string stopped = slurp(b / "summary.json");  // says why and where (it used to be empty)
    EXPECT_NE(stopped.find("\"message\": \"stopped by a STOP file at t = "), std::string::npos) << stopped;
    EXPECT_NE(stopped.find("(step 20); checkpoint "), std::string::npos) << stopped;
    fs::path ckpt;
    for (const auto& e : fs::directory_iterator(b / "checkpoints")) ckpt = e.path();
    ASSERT_FALSE(ckpt.empty());
    // the resume command the run printed, pasted as it is: it names the executable as it was invoked
    // (a bare `blastsph` is not on the PATH of a user who runs build/blastsph)
    const std::string printed = slurp(log);
    fs::remove(log);
    const std::string marker = "blastsph: resume with: ";
    const std::size_t at = printed.find(marker);
    ASSERT_NE(at, std::string::npos) << printed;
    const std::size_t from = at + marker.size();
    const std::string resume = printed.substr(from, printed.find('\n', from) - from);
    EXPECT_EQ(resume.rfind(exe + " run ", 0), 0u) << resume;
    EXPECT_NE(resume.find(" --restart " + ckpt.string()), std::string::npos) << resume;
    ASSERT_EQ(sh(resume + " -q"), 0) << resume;
    fs::remove_all(b / "checkpoints");
    fs::remove(b / "snapshots" / "stopped_state.vtu");
    if (fs::exists(b / "profiles" / "stopped_state.csv")) fs::remove(b / "profiles" / "stopped_state.csv");
    expectSameOutputs(a, b);
    fs::remove_all(a);
    fs::remove_all(b);
}

using Edits = std::vector<std::pair<std::string, std::string>>;

/// tnt_1d_short.toml with some text replaced (and its data file named by its full path), written
/// to dir/name.
fs::path variantCase(const fs::path& dir, Edits edits, const std::string& name = "variant.toml") {
    std::string t = slurp(cases + "tnt_1d_short.toml");
    edits.emplace_back("\"../../../data/explosives/tnt.toml\"",
                       "\"" + std::string(BLASTSPH_SOURCE_DIR) + "/data/explosives/tnt.toml\"");
    for (const auto& [from, to] : edits) {
        const auto at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        if (at != std::string::npos) t.replace(at, from.size(), to);
    }
    fs::create_directories(dir);
    const fs::path f = dir / name;
    std::ofstream(f, std::ios::binary) << t;
    return f;
}

/// Runs `args` (after "blastsph run") with stderr to a file; returns the exit code and the text.
std::pair<int, std::string> runLogged(const std::string& args, const fs::path& log) {
    const int rc = sh(exe + " run " + args + " 2> " + log.string());
    return {rc, slurp(log)};
}

/// Runs tnt_1d_short.toml into `out` with a checkpoint every 2 us; returns the first (at 2 us).
fs::path firstCheckpointOfAShortRun(const fs::path& out) {
    EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + out.string() + " -q --threads 1 --checkpoint-every 2e-6"), 0);
    fs::path ckpt;
    for (const auto& e : fs::directory_iterator(out / "checkpoints"))
        if (ckpt.empty() || e.path() < ckpt) ckpt = e.path();
    EXPECT_FALSE(ckpt.empty());
    return ckpt;
}

/// A checkpoint's file name (sim/Restart.cpp's checkpointPath).
std::string checkpointName(long step) {
    char name[64];
    std::snprintf(name, sizeof name, "checkpoint_%010ld.bsph", step);
    return name;
}

/// The single checkpoint file of a folder.
fs::path onlyCheckpoint(const fs::path& dir) {
    fs::path ckpt;
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) ckpt = e.path(), ++n;
    EXPECT_EQ(n, 1) << dir;
    return ckpt;
}

}  // namespace

TEST(Restart, Tnt1dStoppedAndRestartedIsBitwiseIdentical) { stopAndRestartIsBitwiseIdentical("tnt_1d_short.toml"); }

TEST(Restart, RockWithDamageStoppedAndRestartedIsBitwiseIdentical) {
    stopAndRestartIsBitwiseIdentical("rock_small_short.toml");
}

/// Runs `caseFile` into d with SIGINT's disposition `inherited` (what the shell hands a job),
/// sends it SIGINT `afterMs` after its first snapshot and returns its exit status (-1 if signalled).
static int runAndInterrupt(const std::string& caseFile, const fs::path& d, sighandler_t inherited, int afterMs) {
    const pid_t pid = fork();
    if (pid < 0) return -2;
    if (pid == 0) {
        signal(SIGINT, inherited);
        execl(exe.c_str(), exe.c_str(), "run", (cases + caseFile).c_str(), "-o", d.c_str(), "-q", "--threads", "1",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    for (int i = 0; i < 200 && !fs::exists(d / "snapshots" / "snap_0000.vtu"); ++i) usleep(50000);
    usleep(afterMs * 1000);
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(Restart, SigintStopsCleanlyWithACheckpoint) {
    const fs::path d = fresh("sigint");
    // SIG_DFL as a shell starts a foreground job (a test runner in the background may ignore SIGINT)
    EXPECT_EQ(runAndInterrupt("rock_small_short.toml", d, SIG_DFL, 300), 4) << "stopped runs exit with code 4";
    EXPECT_TRUE(fs::exists(d / "checkpoints"));
    EXPECT_TRUE(fs::exists(d / "snapshots" / "stopped_state.vtu"));
    const std::string summary = slurp(d / "summary.json");
    EXPECT_NE(summary.find("\"message\": \"stopped by a signal at t = "), std::string::npos) << summary;
    fs::remove_all(d);
}

// A run started with SIGINT ignored (a background job of a script, nohup) keeps ignoring it, as
// POSIX shells expect of background jobs: it completes (it used to stop at a Ctrl-C meant for the
// script's foreground job).
TEST(Restart, AnIgnoredSigintStaysIgnored) {
    const fs::path d = fresh("sigign");
    EXPECT_EQ(runAndInterrupt("tnt_1d_short.toml", d, SIG_IGN, 200), 0) << "a background run ignores SIGINT";
    EXPECT_FALSE(fs::exists(d / "snapshots" / "stopped_state.vtu"));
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
            if (name == ".blastsph.lock") continue;                   // the run's lock: empty, not a result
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
    const fs::path ckpt = firstCheckpointOfAShortRun(d);
    auto variant = [&](Edits edits) { return variantCase(d, std::move(edits)); };
    struct Probe { Edits edits; std::string message; };
    const Probe probes[] = {{{{"h_factor = 2.0", "h_factor = 1.5"}}, "differs from the case's, its initial smoothing length"},
                            {{{"n_b = 4", "n_b = 3"}}, "differs from the case's, its burn interval"},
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

// A restart writes into the folder it is given: one holding another case's run (another [case]
// name in its used_parameters.toml) is refused before anything in it changes, where it used to
// mix the two runs' snapshots and overwrite the other's gauges.
TEST(Restart, ARestartIntoAnotherCasesFolderIsRefused) {
    const fs::path d = fresh("other_folder");
    const fs::path ckpt = firstCheckpointOfAShortRun(d / "own");
    const fs::path other = variantCase(d, {{"name = \"tnt_1d_short\"", "name = \"another_case\""}}, "other.toml");
    const fs::path out = d / "theirs";
    ASSERT_EQ(sh(exe + " run " + other.string() + " -o " + out.string() + " -q --threads 1"), 0);
    const std::string gauge = slurp(out / "gauges" / "x50mm.csv"), pvd = slurp(out / "snapshots.pvd");
    const auto [rc, log] = runLogged(cases + "tnt_1d_short.toml -o " + out.string() + " -q --threads 1 --restart " +
                                         ckpt.string(), d / "err.txt");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find("holds the results of case 'another_case'"), std::string::npos) << log;
    EXPECT_EQ(slurp(out / "gauges" / "x50mm.csv"), gauge);
    EXPECT_EQ(slurp(out / "snapshots.pvd"), pvd);
    // into its own run's folder it goes on, also as a renamed copy of the case that runs longer
    // (the checkpoint's own folder: its grandparent)
    const fs::path longer = variantCase(d, {{"name = \"tnt_1d_short\"", "name = \"tnt_1d_longer\""},
                                            {"end_time = 4e-6", "end_time = 5e-6"}}, "longer.toml");
    EXPECT_EQ(sh(exe + " run " + longer.string() + " -o " + (d / "own").string() + " -q --threads 1 --restart " +
                 ckpt.string()), 0);
    // and into a new folder
    EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + (d / "new").string() + " -q --threads 1 --restart " +
                 ckpt.string()), 0);
    // a used_parameters.toml that cannot be read as TOML does not say whose the folder is: no refusal
    std::ofstream(out / "used_parameters.toml", std::ios::app) << "this is = = not toml\n";
    EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + out.string() + " -q --threads 1 --restart " +
                 ckpt.string()), 0);
    fs::remove_all(d);
}

// Two runs never write into one folder at once: while another process holds the folder's lock
// (here the test itself, as a run does), a run into it stops with a clear error and leaves the
// earlier results alone; once the lock is released the run goes ahead.
TEST(Outputs, AFolderBeingWrittenByAnotherRunIsRefused) {
    const fs::path d = fresh("locked");
    const fs::path f = variantCase(d, {});
    const fs::path out = d / "out";
    ASSERT_EQ(sh(exe + " run " + f.string() + " -o " + out.string() + " -q --threads 1"), 0);
    const std::string summary = slurp(out / "summary.json");
    const int fd = ::open((out / ".blastsph.lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    // the finished run released the lock and took its line with it
    EXPECT_EQ(slurp(out / ".blastsph.lock"), "");
    // a holder names itself in the file, and the refused run quotes it
    const std::string holder = "pid 4242 on host testhost since 2026-12-21T07:00:00Z\n";
    ASSERT_EQ(::write(fd, holder.data(), holder.size()), static_cast<ssize_t>(holder.size()));
    const auto [rc, log] = runLogged(f.string() + " -o " + out.string() + " -q --threads 1", d / "err.txt");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find("another blastsph run (pid 4242 on host testhost since 2026-12-21T07:00:00Z) is writing to"),
              std::string::npos) << log;
    EXPECT_EQ(slurp(out / "summary.json"), summary);
    ::close(fd);
    EXPECT_EQ(sh(exe + " run " + f.string() + " -o " + out.string() + " -q --threads 1"), 0);
    fs::remove_all(d);
}

// A checkpoint interval far below the time step (1e-300 s, below the rounding of t) used to stall
// the run in an endless loop that no signal reached: now a checkpoint comes every step, as asked,
// and the run completes with the last two kept.
TEST(Restart, ACheckpointIntervalBelowTheTimeStepWritesOneEveryStep) {
    const fs::path d = fresh("tiny_interval");
    const fs::path f = variantCase(d, {{"end_time = 4e-6", "end_time = 0.05e-6"}, {"times = [1e-6, 3e-6]", "times = [0.02e-6]"}});
    const fs::path out = d / "out";
    ASSERT_EQ(sh("timeout -s KILL 120 " + exe + " run " + f.string() + " -o " + out.string() +
                 " -q --threads 1 --checkpoint-every 1e-300"), 0);
    int kept = 0;
    for (const auto& e : fs::directory_iterator(out / "checkpoints")) kept += e.path().extension() == ".bsph";
    EXPECT_EQ(kept, 2);
    const std::string summary = slurp(out / "summary.json");
    const auto at = summary.find("\"steps\": ");
    ASSERT_NE(at, std::string::npos);
    const long steps = std::stol(summary.substr(at + 9));
    // the last two steps before the end (none is written at end_time: the run is complete)
    EXPECT_TRUE(fs::exists(out / "checkpoints" / checkpointName(steps - 1))) << summary;
    EXPECT_TRUE(fs::exists(out / "checkpoints" / checkpointName(steps - 2))) << summary;
    fs::remove_all(d);
}

// A restart may change [output]: the next snapshot follows from the checkpoint's time, not from
// the index it stored for the old list of times. Stopped at step 20 (t = 35 ns) of a run with
// snapshots every 10 ns, then restarted with only the case's own times: the run must go on to
// end_time (it used to stop at once, "completed", when the old index pointed past the new list),
// and with an earlier time added (20 ns, passed) no snapshot may be written before the
// checkpoint's time.
TEST(Restart, ChangedOutputTimesContinueFromTheCheckpointsTime) {
    const fs::path d = fresh("output_times");
    const fs::path every = variantCase(d, {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\nevery = 0.01e-6"}}, "every.toml");
    const fs::path fewer = variantCase(d, {}, "fewer.toml");
    const fs::path earlier = variantCase(d, {{"times = [1e-6, 3e-6]", "times = [0.02e-6, 1e-6, 3e-6]"}}, "earlier.toml");
    const fs::path a = d / "a";
    fs::create_directories(a);
    std::ofstream(a / "STOP") << "stop\n";
    ASSERT_EQ(sh(exe + " run " + every.string() + " -o " + a.string() + " -q --threads 1"), 4);
    const fs::path ckpt = onlyCheckpoint(a / "checkpoints");
    for (const fs::path& variant : {fewer, earlier}) {
        const fs::path out = d / ("from_" + variant.stem().string());
        ASSERT_EQ(sh(exe + " run " + variant.string() + " -o " + out.string() + " -q --threads 1 --restart " + ckpt.string()), 0);
        const std::string summary = slurp(out / "summary.json");
        EXPECT_NE(summary.find("\"end_time\": 4e-06"), std::string::npos) << variant << ": " << summary;
        std::vector<double> times;
        for (const auto& e : fs::directory_iterator(out / "snapshots")) times.push_back(blastsph::readVtu(e.path()).time);
        std::sort(times.begin(), times.end());
        ASSERT_EQ(times.size(), 3u) << variant << ": 1, 3 and 4 us";
        EXPECT_NEAR(times[0], 1e-6, 1e-18) << variant << ": nothing may be written before the checkpoint's time";
    }
    fs::remove_all(d);
}

// Pruning keeps the checkpoint just written and never removes one of a later step or another
// name: a run stopped at step 20 in a folder that holds the checkpoints of a longer earlier run
// (here copied in, without that run's used_parameters.toml, so that they are not cleared) must be
// resumable from the checkpoint its message names (it used to be deleted at once, as the two
// highest-numbered files were kept).
TEST(Restart, PruningKeepsTheCheckpointJustWritten) {
    const fs::path d = fresh("prune");
    const fs::path first = d / "first", second = d / "second";
    ASSERT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + first.string() + " -q --threads 1 --checkpoint-every 1e-6"), 0);
    std::vector<fs::path> earlier;
    for (const auto& e : fs::directory_iterator(first / "checkpoints")) earlier.push_back(e.path().filename());
    ASSERT_EQ(earlier.size(), 2u) << "the last two are kept";
    fs::create_directories(second / "checkpoints");
    for (const fs::path& f : earlier) fs::copy_file(first / "checkpoints" / f, second / "checkpoints" / f);
    std::ofstream(second / "checkpoints" / "notes.bsph") << "not a checkpoint of this run\n";
    std::ofstream(second / "STOP") << "stop\n";
    const auto [rc, log] = runLogged(cases + "tnt_1d_short.toml -o " + second.string() + " --threads 1", d / "err.txt");
    ASSERT_EQ(rc, 4) << log;
    const fs::path named = second / "checkpoints" / "checkpoint_0000000020.bsph";
    EXPECT_NE(log.find("--restart " + named.string()), std::string::npos) << log;
    EXPECT_TRUE(fs::exists(named)) << "the checkpoint to resume from was pruned";
    for (const fs::path& f : earlier) EXPECT_TRUE(fs::exists(second / "checkpoints" / f)) << "a later step's checkpoint was removed: " << f;
    EXPECT_TRUE(fs::exists(second / "checkpoints" / "notes.bsph"));
    EXPECT_EQ(sh(exe + " run " + cases + "tnt_1d_short.toml -o " + second.string() + " -q --threads 1 --restart " + named.string()), 0);
    fs::remove_all(d);
}

// A restart drops what the continued run wrote after its checkpoint: with fewer output times the
// old later snapshots used to stay beside the new ones, and the analyses of `blastsph fragments`
// described snapshots that had been replaced (a README walkthrough found both). Snapshots and
// analyses before the checkpoint stay.
TEST(Restart, ARestartDropsTheResultsAfterItsCheckpoint) {
    const fs::path d = fresh("after_checkpoint");
    const fs::path dense = variantCase(d, {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\nevery = 0.1e-6"}}, "dense.toml");
    const fs::path sparse = variantCase(d, {}, "sparse.toml");  // the case's own times: 1 and 3 us
    const fs::path out = d / "out";
    ASSERT_EQ(sh(exe + " run " + dense.string() + " -o " + out.string() + " -q --threads 1 --checkpoint-every 2e-6"), 0);
    ASSERT_TRUE(fs::exists(out / "snapshots" / "snap_0030.vtu"));
    std::vector<fs::path> ckpts;
    for (const auto& e : fs::directory_iterator(out / "checkpoints")) ckpts.push_back(e.path());
    std::sort(ckpts.begin(), ckpts.end());
    ASSERT_EQ(ckpts.size(), 1u);  // at 2 us (none at the end)
    for (const char* snap : {"snap_0003", "snap_0030"}) {
        fs::create_directories(out / "snapshots" / (std::string(snap) + "_fragments"));
        std::ofstream(out / "snapshots" / (std::string(snap) + "_fragments") / "fragments.json") << "{}\n";
    }
    fs::create_directories(out / "fragments_history" / "snap_0030");
    std::ofstream(out / "fragments_history" / "snap_0030" / "fragments.csv") << "id\n";
    std::ofstream(out / "fragments_history.csv") << "time\n";
    fs::create_directories(out / "fragments");
    std::ofstream(out / "fragments" / "fragments.json") << "{}\n";
    fs::create_directories(out / "snapshots" / "stopped_state_fragments");  // of a stop's state, which the restart removes
    std::ofstream(out / "snapshots" / "stopped_state_fragments" / "fragments.json") << "{}\n";
    std::ofstream(out / "snapshots" / "stopped_state.vtu") << "a stop's state\n";
    std::ofstream(out / "profiles" / "blowup_last_state.csv") << "x\n";
    std::ofstream(out / "snapshots" / "notes.txt") << "mine\n";
    // The same restart into a folder that no run wrote: nothing of it is removed.
    const fs::path mine = d / "mine";
    fs::create_directories(mine / "fragments");
    std::ofstream(mine / "fragments" / "fragments.json") << "{}\n";
    std::ofstream(mine / "fragments_history.csv") << "time\n";
    ASSERT_EQ(sh(exe + " run " + sparse.string() + " -o " + mine.string() + " -q --threads 1 --restart " + ckpts.front().string()), 0);
    EXPECT_TRUE(fs::exists(mine / "fragments" / "fragments.json"));
    EXPECT_TRUE(fs::exists(mine / "fragments_history.csv"));
    ASSERT_EQ(sh(exe + " run " + sparse.string() + " -o " + out.string() + " -q --threads 1 --restart " + ckpts.front().string()), 0);
    // t = 0, 0.1, ..., 2 us before the checkpoint (snap_0000-snap_0020), then 3 us and the end
    int snapshots = 0;
    for (const auto& e : fs::directory_iterator(out / "snapshots")) snapshots += e.path().extension() == ".vtu";
    EXPECT_EQ(snapshots, 23);
    EXPECT_TRUE(fs::exists(out / "snapshots" / "snap_0020.vtu"));
    EXPECT_TRUE(fs::exists(out / "snapshots" / "snap_0022.vtu"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "snap_0023.vtu")) << "an old snapshot after the checkpoint";
    EXPECT_TRUE(fs::exists(out / "snapshots" / "snap_0003_fragments" / "fragments.json")) << "before the checkpoint";
    EXPECT_FALSE(fs::exists(out / "snapshots" / "snap_0030_fragments"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "stopped_state_fragments"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "stopped_state.vtu"));
    EXPECT_FALSE(fs::exists(out / "profiles" / "blowup_last_state.csv"));
    EXPECT_FALSE(fs::exists(out / "fragments_history"));
    EXPECT_FALSE(fs::exists(out / "fragments_history.csv"));
    EXPECT_FALSE(fs::exists(out / "fragments" / "fragments.json"));
    EXPECT_TRUE(fs::exists(out / "snapshots" / "notes.txt"));
    fs::remove_all(d);
}

// A restart into a run's folder removes, with the results after its checkpoint, the folder's
// summary.json (a review killed such a restart and found the earlier run's summary saying
// "completed" beside results the restart had removed), the CSVs of gauges the case no longer has
// (their rows after the checkpoint would stay), and what a killed run leaves in the folder itself.
TEST(Restart, ARestartRemovesTheSummaryAndTheGaugesTheCaseLost) {
    const fs::path d = fresh("summary");
    fs::create_directories(d / "gauges");
    const std::string gaugeRows = std::string(blastsph::kGaugeHeader) + "\n1e-6,0,0,0,1630,0,0,0,0,0,0,0,0,0,0,0,0\n";
    for (const char* f : {"gauges/kept.csv", "gauges/dropped.csv"}) std::ofstream(d / f) << gaugeRows;
    std::ofstream(d / "gauges" / "notes.csv") << "the user's table\n";
    std::ofstream(d / "summary.json") << "{\"status\": \"completed\"}\n";
    for (const char* f : {"used_parameters.toml.tmp.12", ".blastsph_write_probe.34", "snapshots.pvd.tmp.5"})
        std::ofstream(d / f) << "killed\n";
    std::ofstream(d / "mine.tmp.1") << "the user's\n";
    blastsph::clearResultsAfterCheckpoint(d, 2, {"kept"});
    for (const char* gone : {"summary.json", "gauges/dropped.csv", "used_parameters.toml.tmp.12",
                             ".blastsph_write_probe.34", "snapshots.pvd.tmp.5"})
        EXPECT_FALSE(fs::exists(d / gone)) << gone;
    for (const char* kept : {"gauges/kept.csv", "gauges/notes.csv", "mine.tmp.1"}) EXPECT_TRUE(fs::exists(d / kept)) << kept;
    fs::remove_all(d);
}

// A restart into the folder of another run of the same case (allowed: README) keeps that folder's
// results before the checkpoint, so the two runs must share their physics. A review restarted a
// run into the folder of one with other output times and got a series listing files the restart
// had removed and one file twice: the series is now trimmed by snapshot number as well as by time,
// and lists what the folder holds. A folder whose run had other physics (here the burn's n_b) is
// refused before any output, naming the parameter; output times, end_time, [numerics] and where a
// material's data came from may differ (what a restart may change).
TEST(Restart, ARestartIntoAnotherRunsFolderNeedsTheSamePhysics) {
    const fs::path d = fresh("other_run");
    const fs::path dense = variantCase(d, {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\nevery = 0.1e-6"}}, "dense.toml");
    const fs::path slower = variantCase(d, {{"n_b = 4", "n_b = 3"}}, "slower.toml");
    const fs::path sparse = variantCase(d, {}, "sparse.toml");  // the case's own times: 1 and 3 us
    const fs::path f = d / "f", g = d / "g", other = d / "other";
    ASSERT_EQ(sh(exe + " run " + dense.string() + " -o " + f.string() + " -q --threads 1"), 0);
    ASSERT_EQ(sh(exe + " run " + slower.string() + " -o " + other.string() + " -q --threads 1"), 0);
    ASSERT_EQ(sh(exe + " run " + sparse.string() + " -o " + g.string() + " -q --threads 1 --checkpoint-every 2e-6"), 0);
    const fs::path ckpt = onlyCheckpoint(g / "checkpoints");  // at 2 us: snap_0000 (0) and snap_0001 (1 us) before it
    const std::string pvdBefore = slurp(other / "snapshots.pvd");
    const auto [rc, log] = runLogged(sparse.string() + " -o " + other.string() + " -q --threads 1 --restart " + ckpt.string(),
                                     d / "err.txt");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find("holds a run of case 'tnt_1d_short' with other parameters than this one's (burn.n_b: 3.0 there, "
                       "4.0 here)"), std::string::npos) << log;
    EXPECT_EQ(slurp(other / "snapshots.pvd"), pvdBefore);
    ASSERT_EQ(sh(exe + " run " + sparse.string() + " -o " + f.string() + " -q --threads 1 --restart " + ckpt.string()), 0);
    blastsph::PvdSeries series(f / "snapshots.pvd");
    series.load();
    std::vector<std::string> files;
    for (const auto& [t, file] : series.entries()) {
        EXPECT_TRUE(fs::exists(f / file)) << file << " at t = " << t;
        files.push_back(file);
    }
    // the folder's 0 and 0.1 us, then the restart's 3 and 4 us
    EXPECT_EQ(files, (std::vector<std::string>{"snapshots/snap_0000.vtu", "snapshots/snap_0001.vtu",
                                               "snapshots/snap_0002.vtu", "snapshots/snap_0003.vtu"}));
    EXPECT_FALSE(fs::exists(f / "snapshots" / "snap_0004.vtu"));
    fs::remove_all(d);
}

// A restart from an earlier checkpoint discards the run's future: with the snapshots after the
// checkpoint it removes the checkpoints of later steps, which described them (a review found a
// restart from 2 us, stopped, then a restart from the old 3 us checkpoint, completing with the
// 3 us snapshot missing), and the temporaries that killed writes left. Continued from the newest
// checkpoint left, the run ends with the uninterrupted run's outputs, byte for byte.
TEST(Restart, ARestartFromAnEarlierCheckpointRemovesTheLaterOnes) {
    const fs::path d = fresh("earlier"), a = d / "a", b = d / "b";
    const std::string run = exe + " run " + cases + "tnt_1d_short.toml -q --threads 1 -o ";
    ASSERT_EQ(sh(run + a.string()), 0);
    ASSERT_EQ(sh(run + b.string() + " --checkpoint-every 1e-6"), 0);
    std::vector<fs::path> ckpts;
    for (const auto& e : fs::directory_iterator(b / "checkpoints")) ckpts.push_back(e.path());
    std::sort(ckpts.begin(), ckpts.end());
    ASSERT_EQ(ckpts.size(), 2u) << "at 2 and 3 us";
    std::ofstream(b / "snapshots" / "snap_0000.vtu.tmp.77") << "killed\n";
    std::ofstream(b / "gauges" / "x50mm.csv.tmp.5") << "";
    std::ofstream(b / "checkpoints" / "checkpoint_0000000001.bsph.tmp.9") << "killed\n";
    std::ofstream(b / "summary.json.tmp.3") << "{\n";
    std::ofstream(b / "snapshots" / "mine.tmp.1") << "the user's\n";
    std::ofstream(b / "STOP") << "stop\n";  // the restart from 2 us stops at its first check
    const auto [rc, log] = runLogged(cases + "tnt_1d_short.toml -o " + b.string() + " --threads 1 --restart " +
                                         ckpts[0].string(), d / "err.txt");
    ASSERT_EQ(rc, 4) << log;
    EXPECT_NE(log.find("removed 1 checkpoint of later steps"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(ckpts[1])) << "the 3 us checkpoint describes a snapshot the restart removed";
    for (const char* gone : {"snapshots/snap_0000.vtu.tmp.77", "gauges/x50mm.csv.tmp.5",
                             "checkpoints/checkpoint_0000000001.bsph.tmp.9", "summary.json.tmp.3"})
        EXPECT_FALSE(fs::exists(b / gone)) << gone;
    EXPECT_TRUE(fs::exists(b / "snapshots" / "mine.tmp.1"));
    fs::remove(b / "snapshots" / "mine.tmp.1");
    fs::path newest;
    for (const auto& e : fs::directory_iterator(b / "checkpoints"))
        if (e.path() > newest) newest = e.path();
    ASSERT_EQ(sh(run + b.string() + " --restart " + newest.string()), 0);
    // the summary's rates are those of the restart's own steps, over its own wall time (they
    // used to divide the whole run's particle-steps by the restart's wall time)
    const std::string summary = slurp(b / "summary.json");
    auto number = [&](const std::string& key) {
        const auto at = summary.find("\"" + key + "\": ");
        EXPECT_NE(at, std::string::npos) << key;
        return at == std::string::npos ? 0.0 : std::stod(summary.substr(at + key.size() + 4));
    };
    const long restartStep = std::stol(newest.filename().string().substr(11, 10));
    const double ownParticleSteps = number("particles") * (number("steps") - static_cast<double>(restartStep));
    ASSERT_GT(ownParticleSteps, 0.0);
    EXPECT_NEAR(number("particle_steps_per_s") * number("wall_time_s") / ownParticleSteps, 1.0, 1e-6) << summary;
    fs::remove_all(b / "checkpoints");
    fs::remove(b / "snapshots" / "stopped_state.vtu");
    if (fs::exists(b / "profiles" / "stopped_state.csv")) fs::remove(b / "profiles" / "stopped_state.csv");
    expectSameOutputs(a, b);
    fs::remove_all(d);
}

// A run that reaches numerics.max_steps writes a checkpoint (it used to write none) and says how to
// go on; with the limit raised, the restart ends with the outputs of a run that never stopped.
TEST(Restart, ARunAtMaxStepsGoesOnWithALargerLimit) {
    const fs::path d = fresh("max_steps"), a = d / "a", b = d / "b";
    const fs::path limited = variantCase(d, {{"[output]", "[numerics]\nmax_steps = 30\n\n[output]"}}, "limited.toml");
    const fs::path open = variantCase(d, {{"[output]", "[numerics]\nmax_steps = 100000\n\n[output]"}}, "open.toml");
    ASSERT_EQ(sh(exe + " run " + open.string() + " -o " + a.string() + " -q --threads 1"), 0);
    const auto [rc, log] = runLogged(limited.string() + " -o " + b.string() + " --threads 1", d / "err.txt");
    ASSERT_EQ(rc, 3) << log;
    const fs::path ckpt = b / "checkpoints" / checkpointName(30);
    EXPECT_TRUE(fs::exists(ckpt)) << log;
    EXPECT_NE(log.find("raise numerics.max_steps in " + limited.string()), std::string::npos) << log;
    EXPECT_NE(log.find("--restart " + ckpt.string()), std::string::npos) << log;
    EXPECT_NE(slurp(b / "summary.json").find("; checkpoint " + ckpt.string()), std::string::npos);
    const auto [rc2, log2] = runLogged(open.string() + " -o " + b.string() + " -q --threads 1 --restart " + ckpt.string(), d / "err2.txt");
    ASSERT_EQ(rc2, 0) << log2;
    EXPECT_EQ(log2.find("warning"), std::string::npos) << "max_steps is no numerical parameter of the solution: " << log2;
    EXPECT_FALSE(fs::exists(b / "snapshots" / "max_steps_last_state.vtu")) << "the restart removes the state it continues";
    fs::remove_all(b / "checkpoints");
    expectSameOutputs(a, b);
    fs::remove_all(d);
}

// A STOP file that the run never looked for (it looks every 20 steps) is removed when the run
// completes: it used to stay and stop the folder's next run at its step 20.
TEST(Restart, AStopFileSeenByNoCheckIsRemovedAtCompletion) {
    const fs::path d = fresh("late_stop");
    const fs::path few = variantCase(d, {{"end_time = 4e-6", "end_time = 2e-8"}, {"times = [1e-6, 3e-6]", "times = [1e-8]"}});
    const fs::path out = d / "out";
    fs::create_directories(out);
    std::ofstream(out / "STOP") << "stop\n";
    const auto [rc, log] = runLogged(few.string() + " -o " + out.string() + " --threads 1", d / "err.txt");
    ASSERT_EQ(rc, 0) << log;
    const std::string summary = slurp(out / "summary.json");
    const auto at = summary.find("\"steps\": ");
    ASSERT_NE(at, std::string::npos);
    ASSERT_LT(std::stol(summary.substr(at + 9)), 20) << "the case must end before the first look at step 20";
    EXPECT_NE(log.find("completed before it saw the STOP file; removed it"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out / "STOP"));
    // the file was there before the run began: named at the start, as it would stop the run at its first look
    EXPECT_NE(log.find((out / "STOP").string() + " exists: the run stops at its first look for it"), std::string::npos) << log;
    // a run into a folder without one says nothing of it
    const auto [rc2, log2] = runLogged(few.string() + " -o " + out.string() + " --threads 1", d / "err2.txt");
    ASSERT_EQ(rc2, 0) << log2;
    EXPECT_EQ(log2.find("STOP"), std::string::npos) << log2;
    fs::remove_all(d);
}

// A run without --restart replaces an earlier run's results in its folder: a run with snapshots
// every 0.1 us and a gauge, then one with the case's own times and the gauge renamed, into the
// same folder: none of the first run's snapshots, gauges or checkpoints may be left, nor what
// `blastsph fragments` wrote beside them, while the user's own files there stay (the case being
// run among them). A folder that no run wrote (no used_parameters.toml of blastsph's) is left alone.
TEST(Restart, AFreshRunReplacesAnEarlierRunsResults) {
    const fs::path d = fresh("replace");
    const fs::path a = variantCase(d, {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\nevery = 0.1e-6"}}, "a.toml");
    const fs::path b = variantCase(d, {{"name = \"x50mm\"", "name = \"at50mm\""}}, "b.toml");
    const fs::path out = d / "out";
    ASSERT_EQ(sh(exe + " run " + a.string() + " -o " + out.string() + " -q --threads 1 --checkpoint-every 2e-6"), 0);
    ASSERT_TRUE(fs::exists(out / "snapshots" / "snap_0010.vtu"));
    ASSERT_TRUE(fs::exists(out / "checkpoints"));
    // What `blastsph fragments` writes beside a run, and a user's files among the run's: the
    // case being run lies in the snapshots folder, a logger's CSV among the gauges.
    fs::create_directories(out / "snapshots" / "snap_0003_fragments");
    std::ofstream(out / "snapshots" / "snap_0003_fragments" / "fragments.json") << "{}\n";
    fs::create_directories(out / "fragments_history" / "snap_0003");
    std::ofstream(out / "fragments_history" / "snap_0003" / "fragments.csv") << "id\n";
    std::ofstream(out / "fragments_history.csv") << "time\n";
    fs::create_directories(out / "snapshots" / "stopped_state_fragments");
    std::ofstream(out / "snapshots" / "stopped_state_fragments" / "fragments.csv") << "id\n";
    fs::create_directories(out / "snapshots" / "fragments_history" / "snap_0001");  // `fragments CASE RUN/snapshots`
    std::ofstream(out / "snapshots" / "fragments_history" / "snap_0001" / "fragments.json") << "{}\n";
    std::ofstream(out / "snapshots" / "fragments_history.csv") << "time\n";
    fs::create_directories(out / ".fragments_history.tmp.4242" / "snap_0000");  // a killed analysis's staging
    std::ofstream(out / "gauges" / "old15.csv") << "t,x,y,z,rho,p,vx,vy,vz,Y,sxx,syy,szz,sxy,damage\n0,0,0,0,1,1,0,0,0,0,0,0,0,0,0\n";
    std::ofstream(out / "gauges" / "x50mm.csv.tmp.4242");  // a killed run's empty temporary
    std::ofstream(out / "snapshots" / "notes.txt") << "mine\n";
    std::ofstream(out / "gauges" / "field_logger.csv") << "time,ppv\n";
    fs::copy_file(b, out / "snapshots" / "b.toml");
    const auto [rc, log] = runLogged((out / "snapshots" / "b.toml").string() + " -o " + out.string() + " --threads 1",
                                     d / "err.txt");
    ASSERT_EQ(rc, 0) << log;
    EXPECT_NE(log.find("replacing the results of an earlier run"), std::string::npos) << log;
    int snapshots = 0;
    for (const auto& e : fs::directory_iterator(out / "snapshots")) snapshots += e.path().extension() == ".vtu";
    EXPECT_EQ(snapshots, 4) << "t = 0, 1, 3 and 4 us";
    EXPECT_FALSE(fs::exists(out / "snapshots" / "snap_0010.vtu"));
    EXPECT_FALSE(fs::exists(out / "gauges" / "x50mm.csv")) << "the renamed gauge's old history";
    EXPECT_TRUE(fs::exists(out / "gauges" / "at50mm.csv"));
    EXPECT_FALSE(fs::exists(out / "checkpoints"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "snap_0003_fragments"));
    EXPECT_FALSE(fs::exists(out / "fragments_history"));
    EXPECT_FALSE(fs::exists(out / "fragments_history.csv"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "stopped_state_fragments"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "stopped_state.vtu"));
    EXPECT_FALSE(fs::exists(out / "profiles" / "blowup_last_state.csv"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "fragments_history"));
    EXPECT_FALSE(fs::exists(out / "snapshots" / "fragments_history.csv"));
    EXPECT_FALSE(fs::exists(out / ".fragments_history.tmp.4242"));
    EXPECT_FALSE(fs::exists(out / "gauges" / "old15.csv")) << "a gauge CSV of a run before sxz and syz";
    EXPECT_FALSE(fs::exists(out / "gauges" / "x50mm.csv.tmp.4242"));
    // the user's files are kept: only what a run writes is removed
    EXPECT_TRUE(fs::exists(out / "snapshots" / "notes.txt"));
    EXPECT_TRUE(fs::exists(out / "snapshots" / "b.toml"));
    EXPECT_TRUE(fs::exists(out / "gauges" / "field_logger.csv"));
    // not a run's folder: its files stay
    const fs::path mine = d / "mine";
    fs::create_directories(mine / "snapshots");
    std::ofstream(mine / "snapshots" / "keep.txt") << "mine\n";
    ASSERT_EQ(sh(exe + " run " + b.string() + " -o " + mine.string() + " -q --threads 1"), 0);
    EXPECT_TRUE(fs::exists(mine / "snapshots" / "keep.txt"));
    fs::remove_all(d);
}

// A restart refused for a gauge the checkpoint lacks is refused before anything is written, also
// into the folder of the run it continues (whose used_parameters.toml it used to overwrite), and
// the message names the case file, the gauge's line and key.
TEST(Restart, AGaugeTheCheckpointLacksIsRefusedBeforeAnyOutput) {
    const fs::path d = fresh("gauge");
    const fs::path out = d / "out";
    const fs::path ckpt = firstCheckpointOfAShortRun(out);
    const fs::path renamed = variantCase(d, {{"name = \"x50mm\"", "name = \"at50mm\""}});
    const std::string used = slurp(out / "used_parameters.toml");
    std::vector<fs::path> before;
    for (const auto& e : fs::recursive_directory_iterator(out)) before.push_back(e.path());
    const auto [rc, log] = runLogged(renamed.string() + " -o " + out.string() + " --restart " + ckpt.string(), d / "err.txt");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find(renamed.string() + ":"), std::string::npos) << log;
    EXPECT_NE(log.find("gauge[0]"), std::string::npos) << log;
    EXPECT_NE(log.find("at50mm"), std::string::npos) << log;
    EXPECT_EQ(slurp(out / "used_parameters.toml"), used);
    std::vector<fs::path> after;
    for (const auto& e : fs::recursive_directory_iterator(out)) after.push_back(e.path());
    EXPECT_EQ(after.size(), before.size()) << "a refused restart wrote into " << out;
    fs::remove_all(d);
}

// A gauge whose mode or position changed is refused as well: its record continues the
// checkpoint's rows (a fixed-point gauge turned material used to follow particle -1 and crash, a
// moved one mixed two positions in one file).
TEST(Restart, AChangedGaugeIsRefused) {
    const fs::path d = fresh("gauge_changed");
    const fs::path out = d / "out";
    const fs::path ckpt = firstCheckpointOfAShortRun(out);
    const fs::path fixed = variantCase(d, {{"position = 0.05", "position = 0.05\nmode = \"fixed\""}}, "fixed.toml");
    const fs::path moved = variantCase(d, {{"position = 0.05", "position = 0.051"}}, "moved.toml");
    for (const auto& [variant, words] : {std::pair{fixed, std::string("changed mode")}, std::pair{moved, std::string("moved")}}) {
        const auto [rc, log] = runLogged(variant.string() + " -o " + out.string() + " --restart " + ckpt.string(), d / "err.txt");
        EXPECT_EQ(rc, 1) << variant << ": " << log;
        EXPECT_NE(log.find(variant.string() + ":"), std::string::npos) << log;
        EXPECT_NE(log.find("gauge[0]"), std::string::npos) << log;
        EXPECT_NE(log.find(words), std::string::npos) << log;
    }
    // and the other way round: a checkpoint of a fixed-point gauge, restarted as a material one
    const fs::path fixedOut = d / "fixed_out";
    ASSERT_EQ(sh(exe + " run " + fixed.string() + " -o " + fixedOut.string() + " -q --threads 1 --checkpoint-every 1e-6"), 0);
    std::vector<fs::path> ckpts;
    for (const auto& e : fs::directory_iterator(fixedOut / "checkpoints")) ckpts.push_back(e.path());
    ASSERT_FALSE(ckpts.empty());
    std::sort(ckpts.begin(), ckpts.end());
    const auto [rc, log] = runLogged(variantCase(d, {}).string() + " -o " + fixedOut.string() + " --restart " + ckpts.front().string(),
                                     d / "err.txt");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find("from \"fixed\" to \"material\""), std::string::npos) << log;
    fs::remove_all(d);
}

// A restart with changed [numerics] runs (a smaller time step is a legitimate continuation) but
// warns, naming each changed key with both values: the continued run is not the uninterrupted one.
TEST(Restart, ChangedNumericsAreNamedInAWarning) {
    const fs::path d = fresh("numerics");
    const fs::path out = d / "out";
    const fs::path ckpt = firstCheckpointOfAShortRun(out);
    const fs::path same = variantCase(d, {}, "same.toml");
    const fs::path smaller = variantCase(d, {{"[output]", "[numerics]\ncfl = 0.15\n\n[output]"}}, "smaller.toml");
    auto [rc, log] = runLogged(same.string() + " -o " + (d / "o1").string() + " -q --threads 1 --restart " + ckpt.string(), d / "e1.txt");
    EXPECT_EQ(rc, 0) << log;
    EXPECT_EQ(log.find("warning"), std::string::npos) << log;
    std::tie(rc, log) = runLogged(smaller.string() + " -o " + (d / "o2").string() + " -q --threads 1 --restart " + ckpt.string(), d / "e2.txt");
    EXPECT_EQ(rc, 0) << log;
    EXPECT_NE(log.find("warning: [numerics] differs from the checkpoint's: cfl = 0.15 (checkpoint: 0.3)"), std::string::npos) << log;
    fs::remove_all(d);
}

// Gauges sampled every gauge_every still record the end time: the run's last step has a row
// (here every 1.5 us to 4 us: rows at 0, 1.5, 3 and, within a step, 4 us; the end time used to be
// missing whenever it fell between two samples).
TEST(Gauges, SparseSamplesStillRecordTheEndTime) {
    const fs::path dir = fresh("gauge_end");
    const fs::path f = variantCase(dir, {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\ngauge_every = 1.5e-6"}});
    ASSERT_EQ(sh(exe + " run " + f.string() + " -o " + (dir / "out").string() + " -q --threads 1"), 0);
    std::istringstream csv(slurp(dir / "out" / "gauges" / "x50mm.csv"));
    std::string line;
    std::vector<double> t;
    std::getline(csv, line);
    EXPECT_EQ(line, "t,x,y,z,rho,p,vx,vy,vz,Y,sxx,syy,szz,sxy,damage,sxz,syz");
    while (std::getline(csv, line)) {
        t.push_back(std::stod(line.substr(0, line.find(','))));
        EXPECT_EQ(std::count(line.begin(), line.end(), ','), 16) << line;
    }
    ASSERT_EQ(t.size(), 4u);
    EXPECT_EQ(t[0], 0.0);
    // the first step of [1.5, 3) us and of [3, 4.5) us (this case's steps are below 2 ns)
    EXPECT_GE(t[1], 1.5e-6 * (1 - 1e-9));
    EXPECT_LT(t[1], 1.5e-6 + 2e-9);
    EXPECT_GE(t[2], 3e-6 * (1 - 1e-9));
    EXPECT_LT(t[2], 3e-6 + 2e-9);
    EXPECT_DOUBLE_EQ(t[3], 4e-6);
    fs::remove_all(dir);
}

// With gauge_every just above the time step, the rows are the first step of each interval
// [k gauge_every, (k + 1) gauge_every): the rows of a run sampled every step, thinned by that rule,
// and about end_time / gauge_every of them (the rule before 2026-12-21, a row gauge_every after the
// previous one, gave a row every other step here, about half as many).
TEST(Gauges, SamplesAreTheFirstStepOfEachInterval) {
    const fs::path dir = fresh("gauge_grid");
    const double every = 1.8e-9;  // this case's steps: 0.47-1.80 ns, most of them 1.65 ns
    const fs::path all = variantCase(dir, {}, "all.toml");
    const fs::path sampled = variantCase(dir, {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\ngauge_every = 1.8e-9"}}, "sampled.toml");
    ASSERT_EQ(sh(exe + " run " + all.string() + " -o " + (dir / "all").string() + " -q --threads 1"), 0);
    ASSERT_EQ(sh(exe + " run " + sampled.string() + " -o " + (dir / "sampled").string() + " -q --threads 1"), 0);
    auto rows = [](const fs::path& csv) {
        std::istringstream in(slurp(csv));
        std::vector<std::string> r;
        std::string line;
        std::getline(in, line);  // the header
        while (std::getline(in, line)) r.push_back(line);
        return r;
    };
    const std::vector<std::string> every_step = rows(dir / "all" / "gauges" / "x50mm.csv");
    const std::vector<std::string> got = rows(dir / "sampled" / "gauges" / "x50mm.csv");
    std::vector<std::string> expected;
    double last = -1;
    for (std::size_t i = 0; i < every_step.size(); ++i) {
        const double t = std::stod(every_step[i].substr(0, every_step[i].find(',')));
        const double k = std::floor(t / every + 1e-9);
        if (k > last || i + 1 == every_step.size()) expected.push_back(every_step[i]);
        last = k;
    }
    EXPECT_EQ(got.size(), expected.size());
    for (std::size_t i = 0; i < std::min(got.size(), expected.size()); ++i)
        if (got[i] != expected[i]) {
            ADD_FAILURE() << "row " << i << ": " << got[i] << "\nexpected: " << expected[i];
            break;
        }
    EXPECT_GT(static_cast<double>(got.size()), 0.95 * 4e-6 / every);
    EXPECT_LT(got.size(), every_step.size());
    fs::remove_all(dir);
}

// A restart into a run's folder whose snapshots.pvd cannot be read is refused before it writes
// anything: used_parameters.toml, the gauge records and every other file stay as they were (the
// collection used to be read only after those were rewritten).
TEST(Restart, AnUnreadableSnapshotCollectionIsRefusedBeforeAnyOutput) {
    const fs::path d = fresh("pvd");
    const fs::path out = d / "out";
    const fs::path ckpt = firstCheckpointOfAShortRun(out);
    ASSERT_TRUE(fs::exists(out / "snapshots.pvd"));
    std::ofstream(out / "snapshots.pvd", std::ios::binary) << "<VTKFile type=\"Collection\"><Collection><DataSet timestep=";
    std::vector<std::pair<fs::path, std::string>> before;
    for (const auto& e : fs::recursive_directory_iterator(out))
        if (e.is_regular_file()) before.emplace_back(e.path(), slurp(e.path()));
    // continued further, which a restart accepts: its used_parameters.toml would differ
    const fs::path longer = variantCase(d, {{"end_time = 4e-6", "end_time = 5e-6"}});
    const auto [rc, log] = runLogged(longer.string() + " -o " + out.string() + " --restart " + ckpt.string(), d / "err.txt");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find((out / "snapshots.pvd").string()), std::string::npos) << log;
    std::size_t files = 0;
    for (const auto& e : fs::recursive_directory_iterator(out)) files += e.is_regular_file() ? 1 : 0;
    EXPECT_EQ(files, before.size()) << "a refused restart wrote into " << out;
    for (const auto& [path, bytes] : before) EXPECT_TRUE(slurp(path) == bytes) << "a refused restart changed " << path;
    fs::remove_all(d);
}

// A completed run whose total energy moved by far more than a resolved run's says so: a review's
// 1D gas slab flying at 1e4 m/s across a 1 mm gap at cold gas (c = 370 m/s) completed with its
// energy up 376% and no word; the same case at cfl = 0.05 drifts by 1e-4 and gets no warning.
TEST(Summary, ALargeEnergyDriftIsReported) {
    const fs::path d = fresh("energy_drift");
    fs::create_directories(d);
    const std::string text = R"([case]
name = "flyer_across_a_gap"
dimension = 1
end_time = 4e-6

[[material]]
name = "gas"
type = "ideal_gas"
gamma = 1.4
rho0 = 1.0

[[region]]
material = "gas"
spacing = 1e-3
velocity = 1e4
pressure = 1e5
shape = { type = "segment", min = 0.0, max = 0.01 }

[[region]]
material = "gas"
spacing = 1e-3
pressure = 1e5
shape = { type = "segment", min = 0.011, max = 0.05 }

[output]
vtu = false
)";
    for (const auto& [cfl, warned] : std::vector<std::pair<std::string, bool>>{{"", true}, {"0.05", false}}) {
        const fs::path c = d / ("case" + cfl + ".toml"), out = d / ("out" + cfl), err = d / "err.txt";
        std::ofstream(c) << text << (cfl.empty() ? "" : "\n[numerics]\ncfl = " + cfl + "\n");
        ASSERT_EQ(sh(exe + " run " + c.string() + " -o " + out.string() + " -q --threads 1 2> " + err.string()), 0) << cfl;
        const std::string summary = slurp(out / "summary.json"), log = slurp(err);
        EXPECT_NE(summary.find("\"status\": \"completed\""), std::string::npos) << summary;
        EXPECT_EQ(summary.find("\"warning\": \"the total energy changed by") != std::string::npos, warned) << summary;
        EXPECT_EQ(log.find("blastsph: warning: the total energy changed by") != std::string::npos, warned) << log;
    }
}

// A case cut short to the time of a checkpoint, restarted from it: no step is left, and the end
// snapshot is written all the same ("0 and end_time are always written"). A review's restart wrote
// none into a new folder, and into the run's own folder removed the later snapshot and wrote none.
TEST(Restart, ACheckpointAtTheEndTimeGivesTheEndSnapshot) {
    const fs::path d = fresh("end_at_checkpoint"), a = d / "a", b = d / "b", u = d / "uninterrupted";
    // gauges sampled every 0.4 us: the checkpoint's step is not the first of its interval, so the
    // end time's row is the restart's to write (a review found it missing)
    const Edits sampled = {{"times = [1e-6, 3e-6]", "times = [1e-6, 3e-6]\ngauge_every = 0.4e-6"}};
    const fs::path whole = variantCase(d, sampled, "whole.toml");
    ASSERT_EQ(sh(exe + " run " + whole.string() + " -o " + a.string() + " -q --threads 1 --checkpoint-every 2.5e-6"), 0);
    std::vector<fs::path> checkpoints;
    for (const auto& e : fs::directory_iterator(a / "checkpoints")) checkpoints.push_back(e.path());
    ASSERT_EQ(checkpoints.size(), 1u);
    blastsph::Particles<1> P;
    std::vector<blastsph::FlawTable> flaws;
    blastsph::CheckpointState state;
    blastsph::readCheckpoint<1>(checkpoints[0], P, flaws, state);
    ASSERT_GT(state.time, 1e-6);
    ASSERT_LT(state.time, 3e-6);
    const fs::path cut = variantCase(d, {{"end_time = 4e-6", fmt::format("end_time = {}", state.time)},
                                         {"times = [1e-6, 3e-6]", "times = [1e-6]\ngauge_every = 0.4e-6"}}, "cut.toml");
    ASSERT_EQ(sh(exe + " run " + cut.string() + " -o " + u.string() + " -q --threads 1"), 0);
    const std::string gaugeRows = slurp(u / "gauges" / "x50mm.csv");
    ASSERT_NE(gaugeRows.find(fmt::format("\n{},", state.time)), std::string::npos) << "the uninterrupted run's end row";
    for (const fs::path& out : {b, a}) {  // a new folder, then the run's own
        ASSERT_EQ(sh(exe + " run " + cut.string() + " -o " + out.string() + " -q --threads 1 --restart " +
                     checkpoints[0].string()), 0) << out;
        const std::string pvd = slurp(out / "snapshots.pvd");
        EXPECT_NE(pvd.find(fmt::format("timestep=\"{}\"", state.time)), std::string::npos) << out << "\n" << pvd;
        std::vector<double> times;
        for (const auto& e : fs::directory_iterator(out / "snapshots"))
            if (e.path().extension() == ".vtu") times.push_back(blastsph::readVtu(e.path()).time);
        std::sort(times.begin(), times.end());
        ASSERT_FALSE(times.empty()) << out;
        EXPECT_EQ(times.back(), state.time) << out << ": the end snapshot, and none after it";
        EXPECT_NE(slurp(out / "summary.json").find("\"status\": \"completed\""), std::string::npos) << out;
        EXPECT_TRUE(slurp(out / "gauges" / "x50mm.csv") == gaugeRows) << out << ": the gauge as the uninterrupted run's";
    }
    // a case ending within rounding of the checkpoint but before it is refused, every digit shown
    const fs::path before = variantCase(d, {{"end_time = 4e-6", fmt::format("end_time = {}", state.time * (1 - 1e-11))},
                                            {"times = [1e-6, 3e-6]", "times = [1e-6]"}}, "before.toml");
    const auto [rc, log] = runLogged(before.string() + " -o " + (d / "c").string() + " -q --restart " +
                                     checkpoints[0].string(), d / "before.log");
    EXPECT_EQ(rc, 1) << log;
    EXPECT_NE(log.find(fmt::format("checkpoint at t = {} s lies past the case's end_time", state.time)), std::string::npos) << log;
}

