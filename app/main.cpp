// blastsph command-line interface:
//   blastsph run CASE.toml [-o DIR] [--threads N] [--quiet]
//   blastsph check CASE.toml
//   blastsph exact CASE.toml --time T [-n POINTS]
//   blastsph fragments CASE.toml SNAPSHOT.vtu [-o DIR] [--threshold 0.9]
//   blastsph run ... [--checkpoint-every 5e-6|10min] [--restart CHECKPOINT]
// Exit codes: 0 success, 1 input or I/O error, 2 usage error, 3 simulation blew up,
// 4 stopped on request (SIGINT/SIGTERM or a STOP file; resumable from the checkpoint it names).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "analysis/ExactCase.hpp"
#include "analysis/FragmentRun.hpp"
#include "core/Error.hpp"
#include "io/CaseSpec.hpp"
#include "io/CaseWarnings.hpp"
#include "sim/Run.hpp"

using namespace blastsph;

int main(int argc, char** argv) {
    CLI::App app{"blastsph: SPH simulation of explosive detonation and rock fragmentation"};
    app.require_subcommand(1);
    std::string caseFile, outDir;
    int threads = 0, points = 2001;
    bool quiet = false;
    double time = 0;

    auto* run = app.add_subcommand("run", "run a case");
    run->add_option("case", caseFile, "case file (TOML)")->required();
    run->add_option("-o,--output", outDir, "output directory (default: out/<case name>)");
    run->add_option("--threads", threads, "OpenMP threads (default: all cores)");
    run->add_flag("-q,--quiet", quiet, "no progress output");
    std::string checkpointEvery, restart;
    run->add_option("--checkpoint-every", checkpointEvery,
                    "checkpoint interval: simulated seconds (e.g. 5e-6) or wall-clock minutes (e.g. 10min)");
    run->add_option("--restart", restart, "continue from this checkpoint (checkpoints/checkpoint_*.bsph)");

    auto* check = app.add_subcommand("check", "validate a case; print particle count, steps and memory");
    check->add_option("case", caseFile, "case file (TOML)")->required();

    auto* exact = app.add_subcommand("exact", "exact 1D solution of the case's [exact] section as CSV");
    exact->add_option("case", caseFile, "case file (TOML)")->required();
    exact->add_option("--time", time, "time, s")->required();
    exact->add_option("-n,--points", points, "number of sample points");

    auto* frag = app.add_subcommand("fragments", "fragment analysis of a snapshot: sizes, crushed zone, cracks");
    std::string snapshot;
    double threshold = 0.9;
    frag->add_option("case", caseFile, "the case file of the run")->required();
    frag->add_option("snapshot", snapshot, "snapshot .vtu written by the run")->required();
    frag->add_option("-o,--output", outDir, "output directory (default: next to the snapshot, <name>_fragments)");
    frag->add_option("--threshold", threshold, "damage below which rock is intact (default 0.9)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version exit 0; every usage error exits 2 (CLI11's own codes vary)
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        const CaseSpec spec = readCase(caseFile);
        if (*run || *check)
            for (const std::string& w : caseWarnings(spec)) fmt::print(stderr, "blastsph: warning: {}\n", w);
        if (*run) {
            RunOptions opt;
            opt.outDir = outDir.empty() ? std::filesystem::path("out") / spec.name : std::filesystem::path(outDir);
            opt.threads = threads;
            opt.quiet = quiet;
            opt.restart = restart;
            if (!checkpointEvery.empty()) {
                const bool minutes = checkpointEvery.size() > 3 && checkpointEvery.substr(checkpointEvery.size() - 3) == "min";
                double value = 0;
                try {
                    value = std::stod(minutes ? checkpointEvery.substr(0, checkpointEvery.size() - 3) : checkpointEvery);
                } catch (const std::exception&) {
                    value = 0;
                }
                if (!(value > 0)) {
                    fmt::print(stderr, "blastsph: error: --checkpoint-every '{}': expected seconds (5e-6) or minutes (10min)\n", checkpointEvery);
                    return 2;
                }
                (minutes ? opt.checkpointWallMinutes : opt.checkpointEvery) = value;
            }
            const RunResult r = runCase(spec, opt);
            if (r.stopped) return 4;
            if (!r.completed) return 3;
            if (!quiet) fmt::print(stderr, "blastsph: finished {} steps in {:.1f} s; results in {}\n", r.steps, r.wallSeconds, opt.outDir.string());
        } else if (*check) {
            fmt::print("{}", checkCase(spec));
            fmt::print("case is valid\n");
        } else if (*exact) {
            fmt::print("{}", exactSolutionCsv(spec, time, points));
        } else if (*frag) {
            std::filesystem::path snap(snapshot);
            const auto dir = outDir.empty() ? snap.parent_path() / (snap.stem().string() + "_fragments")
                                            : std::filesystem::path(outDir);
            fmt::print("{}", fragmentsFromSnapshot(spec, snap, dir, threshold));
            fmt::print("written to {}\n", dir.string());
        }
    } catch (const InputError& e) {
        fmt::print(stderr, "blastsph: error: {}\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        fmt::print(stderr, "blastsph: error: {}\n", e.what());
        return 1;
    }
    return 0;
}
