// blastsph command-line interface:
//   blastsph run CASE.toml [-o DIR] [--threads N] [--quiet]
//   blastsph check CASE.toml
//   blastsph exact CASE.toml --time T [-n POINTS]
//   blastsph fragments CASE.toml SNAPSHOT.vtu [-o DIR] [--threshold 0.9]
//   blastsph run ... [--checkpoint-every 5e-6|10min] [--restart CHECKPOINT]
//   mpirun -np N blastsph run ...   (several processes, built with MPI: docs/design.md "Several machines")
// Exit codes: 0 success, 1 input or I/O error, 2 usage error, 3 simulation blew up,
// 4 stopped on request (SIGINT/SIGTERM or a STOP file; resumable from the checkpoint it names).
#include <algorithm>
#include <cctype>
#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <system_error>
#include <fmt/format.h>
#include <omp.h>

#include "OptionSuggestion.hpp"
#include "analysis/ExactCase.hpp"
#include "analysis/FragmentRun.hpp"
#include "core/Error.hpp"
#include "core/Ranks.hpp"
#include "io/CaseSpec.hpp"
#include "io/CaseWarnings.hpp"
#include "sim/Run.hpp"
#ifdef BLASTSPH_HAVE_MPI
#include "parallel/MpiRanks.hpp"
#endif

using namespace blastsph;

/// A finite number that is the whole of `text` ("5x", "nan" and "" are not).
static bool finiteNumber(const std::string& text, double& value) {
    try {
        std::size_t used = 0;
        value = std::stod(text, &used);
        return used == text.size() && std::isfinite(value);
    } catch (const std::exception&) {
        return false;
    }
}

/// --checkpoint-every: a positive number of simulated seconds ("5e-6") or of wall-clock minutes
/// ("10min"), nothing else (a "10m" or "5x" is a usage error, not 10 or 5 simulated seconds).
static bool parseCheckpointInterval(const std::string& text, RunOptions& opt) {
    const bool minutes = text.size() > 3 && text.compare(text.size() - 3, 3, "min") == 0;
    double value = 0;
    if (!finiteNumber(minutes ? text.substr(0, text.size() - 3) : text, value) || !(value > 0)) return false;
    (minutes ? opt.checkpointWallMinutes : opt.checkpointEvery) = value;
    return true;
}

constexpr int kMaxThreads = 1024;

/// --threads: a whole number from 1 to kMaxThreads ("" when it is one, else the usage message).
static std::string threadCount(const std::string& text) {
    const bool digits = !text.empty() && text.size() <= 4 &&
                        std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
    if (digits && std::stoi(text) >= 1 && std::stoi(text) <= kMaxThreads) return "";
    return fmt::format("expected a whole number of threads from 1 to {}, got '{}'", kMaxThreads, text);
}

/// `name` is one of the app's subcommands.
static bool isSubcommand(CLI::App& app, const std::string& name) {
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
        if (sub->get_name() == name) return true;
    return false;
}

/// After an unexpected argument or a missing required option (the usage errors a misspelt option
/// gives): for each "--word" of the subcommand's arguments, up to a bare "--", that is none of its
/// options, the nearest option's name, if one is near (app/OptionSuggestion.hpp).
static void suggestOptions(CLI::App& app, int argc, char** argv) {
    if (argc < 3 || !isSubcommand(app, argv[1])) return;
    const CLI::App* sub = app.get_subcommand(argv[1]);
    std::vector<std::string> names;
    for (const CLI::Option* o : sub->get_options())
        for (const std::string& n : o->get_lnames()) names.push_back(n);
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--") break;
        if (arg.size() < 3 || arg.compare(0, 2, "--") != 0) continue;
        std::string word = arg.substr(2);
        word = word.substr(0, word.find('='));  // --name=value: the name
        if (std::find(names.begin(), names.end(), word) != names.end()) continue;
        if (const std::string near = nearestName(word, names); !near.empty())
            fmt::print(stderr, "blastsph: '--{}' is not an option of '{}': did you mean '--{}'?\n", word, argv[1], near);
    }
}

static int runCommandLine(int argc, char** argv);
static bool ranARun = false;  // the command was `run` (every process took part in it)

int main(int argc, char** argv) {
#ifdef BLASTSPH_HAVE_MPI
    // Under an MPI launcher only; MPI_Finalize when `mpi` goes, after the command.
    const std::unique_ptr<Ranks> mpi = startMpiIfLaunched(argc, argv);
    Ranks::setWorld(mpi.get());
#endif
    const int status = runCommandLine(argc, argv);
    // An error (status 1) may be one process's alone, which would leave the others waiting for it:
    // stop them all. A blow-up, a stop or a usage error ends every process alike (each prints its
    // own error message, so none is lost when the abort ends the others first).
    if (status == 1 && Ranks::world().distributed()) Ranks::world().abort(status);
    // Otherwise every process ends here alike: they wait for one another (a collective call) before
    // any exits, so that a launcher that ends the job at the first non-zero exit (3 or 4) cannot cut
    // the first process's last writes short (MPI_Finalize need not wait, by the standard).
    // (after `run` only: the other commands are the first process's alone, and the others would
    // busy-wait here for as long as it works)
    if (Ranks::world().distributed() && ranARun) Ranks::world().any(false);
    return status;
}

/// Messages of the processes of a distributed run other than the first name their rank.
static std::string errorPrefix() {
    const Ranks& ranks = Ranks::world();
    return ranks.root() ? "blastsph: error: " : fmt::format("blastsph (rank {}): error: ", ranks.rank());
}

static int runCommandLine(int argc, char** argv) {
    const CLI::Validator nonEmpty([](std::string& v) { return v.empty() ? std::string("must not be empty") : std::string(); },
                                  "NONEMPTY");
    // A number in [lo, hi] (lo excluded when openLow); NaN is never in it.
    auto within = [](double lo, double hi, bool openLow, const char* what) {
        return CLI::Validator(
            [=](std::string& v) {
                double x = 0;
                const bool ok = finiteNumber(v, x) && (openLow ? x > lo : x >= lo) && x <= hi;
                return ok ? std::string() : std::string("must be ") + what;
            },
            what);
    };
    // A whole number in [lo, hi] ("2.5" and "1e3" are not: CLI11's range check would call them out of range).
    auto wholeWithin = [](long lo, long hi) {
        return CLI::Validator(
            [=](std::string& v) {
                std::size_t used = 0;
                long n = 0;
                try {
                    n = std::stol(v, &used);
                } catch (const std::exception&) {
                    used = 0;
                }
                const bool ok = used > 0 && used == v.size() && n >= lo && n <= hi;
                return ok ? std::string() : fmt::format("must be a whole number from {} to {}", lo, hi);
            },
            fmt::format("{}-{}", lo, hi));
    };
    CLI::App app{"blastsph: SPH simulation of explosive detonation and rock fragmentation"};
    app.require_subcommand(1);
    std::string caseFile, outDir;
    int threads = 0, points = 2001;
    bool quiet = false;
    double time = 0;

    auto* run = app.add_subcommand("run", "run a case");
    run->add_option("case", caseFile, "case file (TOML)")->required()->check(nonEmpty);
    run->add_option("-o,--output", outDir, "output directory (default: out/<case name>)")->check(nonEmpty);
    run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(threadCount, "1-1024");
    run->add_flag("-q,--quiet", quiet, "no progress output");
    std::string checkpointEvery, restart;
    run->add_option("--checkpoint-every", checkpointEvery,
                    "checkpoint interval: simulated seconds (e.g. 5e-6) or wall-clock minutes (e.g. 10min)")
        ->check(nonEmpty);
    run->add_option("--restart", restart, "continue from this checkpoint (checkpoints/checkpoint_*.bsph)")->check(nonEmpty);
    run->footer("A file named STOP in the output directory, SIGINT or SIGTERM stops the run with a checkpoint and\n"
                "prints the command that resumes it.\n"
                "Exit status: 0 completed; 1 bad input (found before any result is written) or another error, such\n"
                "as a full disk; 2 bad command line; 3 blow-up or max_steps (the last state in snapshots/);\n"
                "4 stopped (a checkpoint written).");

    auto* check = app.add_subcommand("check", "validate a case; print particle count, steps and memory");
    check->add_option("case", caseFile, "case file (TOML)")->required()->check(nonEmpty);

    auto* exact = app.add_subcommand("exact", "exact 1D solution of the case's [exact] section as CSV");
    exact->add_option("case", caseFile, "case file (TOML)")->required()->check(nonEmpty);
    exact->add_option("--time", time, "time, s")->required()->check(within(0.0, 1e300, false, "a finite time >= 0"));
    exact->add_option("-n,--points", points, "number of sample points (default 2001)")->check(wholeWithin(2, 10000000));

    auto* frag = app.add_subcommand("fragments", "fragment analysis of a snapshot, or of every snapshot of a run: sizes, "
                                                 "crushed zone, cracks");
    std::string snapshot;
    double threshold = FragmentOptions{}.damageThreshold;
    frag->add_option("case", caseFile, "the case file of the run")->required()->check(nonEmpty);
    frag->add_option("snapshot", snapshot, "snapshot .vtu written by the run, or the run's folder (or its snapshots/) "
                                           "for the history of every snapshot")->required()->check(nonEmpty);
    frag->add_option("-o,--output", outDir, "output directory (default: next to the snapshot, <name>_fragments; for "
                                            "a run, the run's folder)")->check(nonEmpty);
    frag->add_option("--threshold", threshold,
                     fmt::format("damage below which rock is intact, in (0, 1] (default {})", threshold))
        ->check(within(0.0, 1.0, true, "a number in (0, 1]"));
    frag->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(threadCount, "1-1024");

    // CLI11 answers an unknown subcommand with "A subcommand is required": name it instead.
    if (argc > 1 && argv[1][0] != '-' && !isSubcommand(app, argv[1])) {
        fmt::print(stderr, "blastsph: error: unknown subcommand '{}' (run, check, exact or fragments)\n"
                           "Run with --help for more information.\n", argv[1]);
        return 2;
    }
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0; every usage error exits 2 (CLI11's own codes vary)
        if (app.exit(e) == 0) return 0;
        if (dynamic_cast<const CLI::ExtrasError*>(&e) || dynamic_cast<const CLI::RequiredError*>(&e))
            suggestOptions(app, argc, argv);
        return 2;
    }
    // a usage error (exit 2) before the case is read: a malformed option is reported whatever the case
    RunOptions opt;
    if (*run && !checkpointEvery.empty() && !parseCheckpointInterval(checkpointEvery, opt)) {
        fmt::print(stderr, "blastsph: error: --checkpoint-every '{}': expected positive simulated seconds (5e-6) "
                   "or wall-clock minutes (10min)\n", checkpointEvery);
        return 2;
    }
    try {
        const CaseSpec spec = readCase(caseFile);
        if (*run) {
            opt.outDir = outDir.empty() ? std::filesystem::path("out") / spec.name : std::filesystem::path(outDir);
            opt.threads = threads;
            opt.quiet = quiet;
            opt.restart = restart;
            opt.program = argv[0];
            ranARun = true;
            const RunResult r = runCase(spec, opt);
            if (r.stopped) return 4;
            if (!r.completed) return 3;
            if (!quiet && Ranks::world().root()) fmt::print(stderr, "blastsph: finished {} steps in {:.1f} s; results in {}\n", r.steps, r.wallSeconds, opt.outDir.string());
        } else if (!Ranks::world().root()) {
            return 0;  // the other commands are one process's: under an MPI launcher the first runs them
        } else if (*check) {
            fmt::print("{}", checkCase(spec));
            printCaseWarnings(spec);  // after the set-up: a case it refuses gets its error alone
            fmt::print("case is valid\n");
        } else if (*exact) {
            const std::string csv = exactSolutionCsv(spec, time, points);  // refuses a case it cannot solve
            if (const std::string w = exactSolutionWarning(spec, time); !w.empty()) fmt::print(stderr, "blastsph: warning: {}\n", w);
            fmt::print("{}", csv);
        } else if (*frag) {
            if (threads > 0) omp_set_num_threads(threads);
            std::filesystem::path snap(snapshot);
            std::error_code ec;  // a symlink loop or an unreadable folder: named, not the library's message
            const bool isRun = std::filesystem::is_directory(snap, ec);
            if (ec && ec != std::errc::no_such_file_or_directory)
                throw std::runtime_error(snapshot + ": cannot read it: " + ec.message());
            if (isRun) {  // a run: every snapshot, and the holes' history
                const std::filesystem::path run = snap.filename() == "snapshots" ? snap.parent_path() : snap;
                const auto dir = outDir.empty() ? run : std::filesystem::path(outDir);
                fmt::print("{}", fragmentHistory(spec, snap, dir, threshold));
                fmt::print("written to {} and {}\n", (dir / "fragments_history.csv").string(),
                           (dir / "fragments_history").string());
            } else {
                const auto dir = outDir.empty() ? snap.parent_path() / (snap.stem().string() + "_fragments")
                                                : std::filesystem::path(outDir);
                fmt::print("{}", fragmentsFromSnapshot(spec, snap, dir, threshold));
                fmt::print("written to {}\n", dir.string());
            }
        }
    } catch (const InputError& e) {
        fmt::print(stderr, "{}{}\n", errorPrefix(), e.what());
        return 1;
    } catch (const std::exception& e) {
        fmt::print(stderr, "{}{}\n", errorPrefix(), e.what());
        return 1;
    }
    return 0;
}
