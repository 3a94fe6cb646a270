// blastsph command-line interface:
//   blastsph run CASE.toml [-o DIR] [--threads N] [--quiet]
//   blastsph check CASE.toml
//   blastsph exact CASE.toml --time T [-n POINTS]
// Exit codes: 0 success, 1 input or I/O error, 2 usage error, 3 simulation blew up.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "analysis/ExactCase.hpp"
#include "core/Error.hpp"
#include "io/CaseSpec.hpp"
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

    auto* check = app.add_subcommand("check", "validate a case; print particle count, steps and memory");
    check->add_option("case", caseFile, "case file (TOML)")->required();

    auto* exact = app.add_subcommand("exact", "exact 1D solution of the case's [exact] section as CSV");
    exact->add_option("case", caseFile, "case file (TOML)")->required();
    exact->add_option("--time", time, "time, s")->required();
    exact->add_option("-n,--points", points, "number of sample points");

    CLI11_PARSE(app, argc, argv);
    try {
        const CaseSpec spec = readCase(caseFile);
        if (*run) {
            RunOptions opt;
            opt.outDir = outDir.empty() ? std::filesystem::path("out") / spec.name : std::filesystem::path(outDir);
            opt.threads = threads;
            opt.quiet = quiet;
            const RunResult r = runCase(spec, opt);
            if (!r.completed) return 3;
            if (!quiet) fmt::print(stderr, "blastsph: finished {} steps in {:.1f} s; results in {}\n", r.steps, r.wallSeconds, opt.outDir.string());
        } else if (*check) {
            fmt::print("{}", checkCase(spec));
            fmt::print("case is valid\n");
        } else if (*exact) {
            fmt::print("{}", exactSolutionCsv(spec, time, points));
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
