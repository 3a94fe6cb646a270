// Checkpoint bookkeeping of a run (docs/design.md "Checkpoints"): the run's counters and the
// case's material parameters stored in a checkpoint, pruning to the last two, and reading a
// checkpoint to restart from, checked against the case before anything is written.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "io/CaseSpec.hpp"
#include "io/Checkpoint.hpp"
#include "material/GradyKipp.hpp"
#include "sim/Outputs.hpp"
#include "sim/Simulation.hpp"
#include "sph/Particles.hpp"

namespace blastsph {

/// Relative rounding of the simulated time: two times closer than this are the same output or
/// checkpoint time (t is a sum of thousands of steps, and a case's times are decimal).
inline constexpr double kTimeRounding = 1e-12;

/// A run's work and conservation counters. (Its next output time is not stored: a restart finds
/// it from the checkpoint's time, as the output times may have changed.)
struct RunCounters {
    double particleSteps = 0, pairSteps = 0;
    Conserved start;       ///< mass, momentum and energy at t = 0
};

void exportCounters(const RunCounters& c, CheckpointState& s);

/// Each material's parameters and the [numerics] used, recorded so that a restart can check them.
void exportCaseParameters(const CaseSpec& spec, CheckpointState& s);

/// The [numerics] keys whose values differ from the checkpoint's, as "key = now (checkpoint:
/// then)"; empty when they are the same or the checkpoint does not record them (before
/// 2026-12-17). A restart may change them (a smaller time step, say), but the continued run is
/// then not the uninterrupted one. max_steps, a limit on the run rather than part of its
/// solution, is not named.
std::vector<std::string> numericsChanges(const CaseSpec& spec, const CheckpointState& s);

/// checkpoints/checkpoint_<step>.bsph of a run.
std::filesystem::path checkpointPath(const std::filesystem::path& dir, long step);

/// After writing the checkpoint of `step` in `dir`: keep it and the newest earlier one, remove the
/// older ones. Files of later steps (left by an earlier, longer run in the same folder) and files
/// of other names are not touched.
void pruneCheckpoints(const std::filesystem::path& dir, long step);

/// At a restart from the checkpoint of `step` into its run's folder (with clearResultsAfterCheckpoint):
/// removes the checkpoints of later steps in `dir`, which describe the snapshots that removes (a
/// restart from one would leave a gap), and the checkpoint temporaries NAME.bsph.tmp.PID that
/// killed writes left. Returns the number of later checkpoints removed.
int removeCheckpointsAfter(const std::filesystem::path& dir, long step);

/// A checkpoint to restart from, read and checked against the case before anything is written.
template <int D>
struct RestartState {
    Particles<D> particles;
    std::vector<FlawTable> flaws;
    CheckpointState state;
    RunCounters counters;  ///< read from `state`
};

/// Reads `file` and checks it against the case (`set`: the case's particles as set up): the same
/// count, and for each particle (by id) the same material, mass, smoothing length, burn time and
/// interval, joint strength factor and body, and each material with the same parameters; its time
/// not past end_time. So a changed region (spacing, shape, density), h_factor, material, joint or
/// burn is refused; a changed end_time, output or [numerics] is not (a run may be continued
/// further, or with a smaller time step). The run's counters and every gauge's record must be in
/// the checkpoint. Throws std::runtime_error naming the file (InputError for a gauge the
/// checkpoint lacks: it names the case's line and key).
template <int D>
RestartState<D> readRestart(const std::filesystem::path& file, const Particles<D>& set, const CaseSpec& spec);

}  // namespace blastsph
