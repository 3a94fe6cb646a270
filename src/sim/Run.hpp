// Whole runs: `blastsph run` (time loop, snapshots at the requested times, gauges, progress
// line, summary.json, used_parameters.toml, blow-up handling, checkpoints every so often and on a
// graceful stop (SIGINT/SIGTERM or a file named STOP in the output directory), restart from a
// checkpoint) and `blastsph check`.
#pragma once
#include <filesystem>
#include <string>

#include "io/CaseSpec.hpp"

namespace blastsph {

struct RunOptions {
    std::filesystem::path outDir;
    int threads = 0;       ///< 0: OpenMP default
    bool quiet = false;    ///< no progress output (why a run stopped is still reported)
    double checkpointEvery = 0;         ///< simulated seconds between checkpoints (0: off)
    double checkpointWallMinutes = 0;   ///< wall-clock minutes between checkpoints (0: off)
    std::filesystem::path restart;      ///< continue from this checkpoint
    std::string program = "blastsph";   ///< how the executable was invoked (argv[0]): the resume command's
};

struct RunResult {
    bool completed = false;
    bool stopped = false;    ///< stopped on request (signal or STOP file); resumable
    bool stepLimit = false;  ///< stopped at numerics.max_steps (exit 3, like a blow-up)
    std::string message;     ///< blow-up or step-limit description when !completed
    long steps = 0;
    double wallSeconds = 0;
};

/// A completed run whose total energy (interface work included) moved by more than this fraction
/// is reported, in a warning and in summary.json's "warning" (the paper's rock blast drifts by
/// 1.25%; a time step far too long for a case, by tens of percent or more).
inline constexpr double kEnergyDriftWarning = 0.05;

/// The warning for a run's relative energy drift, "" within kEnergyDriftWarning (NaN warns).
std::string energyDriftWarning(double relativeDrift);

/// Run a validated case. Creates outDir (checked writable before anything runs).
RunResult runCase(const CaseSpec& spec, const RunOptions& options);

/// Set-up only: particle count, estimated steps and memory, as text.
std::string checkCase(const CaseSpec& spec);

/// Write the parameters actually used (defaults included) as TOML text.
std::string usedParametersToml(const CaseSpec& spec);

}  // namespace blastsph
