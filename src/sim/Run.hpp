// Whole runs: `blastsph run` (time loop, snapshots at the requested times, gauges, progress
// line, summary.json, used_parameters.toml, blow-up handling) and `blastsph check`.
#pragma once
#include <filesystem>
#include <string>

#include "io/CaseSpec.hpp"

namespace blastsph {

struct RunOptions {
    std::filesystem::path outDir;
    int threads = 0;       ///< 0: OpenMP default
    bool quiet = false;    ///< no progress output
};

struct RunResult {
    bool completed = false;
    std::string message;   ///< blow-up description when !completed
    long steps = 0;
    double wallSeconds = 0;
};

/// Run a validated case. Creates outDir (checked writable before anything runs).
RunResult runCase(const CaseSpec& spec, const RunOptions& options);

/// Set-up only: particle count, estimated steps and memory, as text.
std::string checkCase(const CaseSpec& spec);

/// Write the parameters actually used (defaults included) as TOML text.
std::string usedParametersToml(const CaseSpec& spec);

}  // namespace blastsph
