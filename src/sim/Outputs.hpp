// Run outputs (README "Outputs"): VTU snapshots + PVD series, 1D CSV profiles, gauge CSV
// histories, summary.json, used_parameters.toml. Every file is written atomically (write to a
// temporary name, then rename), so a killed run never leaves a truncated file.
#pragma once
#include <filesystem>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "io/Checkpoint.hpp"
#include "io/Vtu.hpp"
#include "sim/Simulation.hpp"

namespace blastsph {

template <int D>
class Outputs {
public:
    Outputs(std::filesystem::path dir, const Simulation<D>& sim);

    /// Write a snapshot of the current state (VTU + PVD entry, and a CSV profile in 1D).
    void snapshot(const Simulation<D>& sim, const std::string& tag = "");
    /// Record one gauge row (called every step; with output.gauge_every only the first step past
    /// each multiple of it records one, and the step that reaches end_time always does).
    void sampleGauges(const Simulation<D>& sim, bool endTime = false);
    /// Rewrite the gauge CSV files with everything recorded so far.
    void flushGauges() const;
    const std::filesystem::path& dir() const { return dir_; }
    /// The number of the next snapshot (snap_NNNN).
    int nextSnapshotIndex() const { return snapshotIndex_; }
    /// The snapshots of the series so far: (time, file relative to the run's folder).
    const std::vector<std::pair<double, std::string>>& series() const { return pvd_.entries(); }
    /// Bookkeeping for a checkpoint (gauge rows, followed particles, snapshot counter).
    void exportState(CheckpointState& s) const;
    /// Continue after a restart at time t: reload the PVD series (entries after t dropped) and
    /// the gauge rows recorded up to the checkpoint.
    void importState(const CheckpointState& s, double t);

private:
    struct Gauge {
        GaugeSpec spec;
        std::int64_t particleId = -1;  ///< followed material point
        std::string rows;
    };
    std::filesystem::path pvd_path() const { return dir_ / "snapshots.pvd"; }
    std::filesystem::path dir_;
    PvdSeries pvd_;
    std::vector<Gauge> gauges_;
    int snapshotIndex_ = 0;
    double lastGaugeTime_ = -1e300;
};

/// The first line of used_parameters.toml, which marks a folder as a run's.
inline constexpr const char* kUsedParametersHeader = "# Parameters used by blastsph for ";

/// The columns of a gauge CSV (SI units; the stress is the acting Cauchy stress, tension positive;
/// sxz and syz are zero in 1D and 2D).
inline constexpr const char* kGaugeHeader = "t,x,y,z,rho,p,vx,vy,vz,Y,sxx,syy,szz,sxy,damage,sxz,syz";

/// Gauge rows from a checkpoint written before sxz and syz were recorded (15 columns) get the two
/// columns "nan" (not recorded; a number to CSV readers): the continued file keeps one column
/// count. Other rows are returned unchanged.
std::string gaugeRowsWithShear(const std::string& rows);

/// Before a run that does not restart: removes what an earlier run wrote into `dir` (snapshots
/// and the states of a stop or blow-up, the PVD series, profiles, gauge CSVs, fragments,
/// checkpoints, summary.json, and what `blastsph fragments` wrote beside them), so that no result
/// of it is left beside the new ones. Only in a folder whose used_parameters.toml a run wrote (a
/// folder of other files is left alone); returns whether it did. Files are recognised by name (a
/// gauge CSV by its header line), so anything else in these folders, a case file among them, is
/// kept, with the folders that hold it.
bool clearEarlierResults(const std::filesystem::path& dir);

/// Whether `dir` holds a run's results: its used_parameters.toml starts with kUsedParametersHeader.
bool writtenByARun(const std::filesystem::path& dir);

/// At a restart into a run's folder (writtenByARun before the restart writes into it): removes
/// what the run being continued wrote after its checkpoint, which the continued run writes again
/// or would leave stale: the snapshots from number `firstRewritten` on (with their profiles and
/// the analyses of `blastsph fragments`), the analyses of the stop or blow-up state that ended it,
/// the closing fragment analysis (fragments/), and the fragment history of `blastsph fragments
/// CASE RUN` (which the continued run leaves incomplete: run it again), summary.json (of the run
/// continued; the new one writes its own), the CSVs of gauges not among `gauges` (the case's: a
/// gauge taken out of the case), and the temporaries NAME.tmp.PID that killed writes left (the
/// checkpoints' are removeCheckpointsAfter's, sim/Restart.hpp). Only by name, like
/// clearEarlierResults. A file that cannot be removed is a std::runtime_error naming it.
void clearResultsAfterCheckpoint(const std::filesystem::path& dir, int firstRewritten, const std::vector<std::string>& gauges);

/// Whether a snapshot file (or folder) named `name` (snap_NNNN.vtu, stopped_state.vtu, ...) is one
/// a restart writes again when the checkpoint's next snapshot number is `firstRewritten`: a
/// numbered one from that number on (a number too long for an integer is past it), every state of
/// a stop or blow-up, and every temporary.
bool rewrittenAfterCheckpoint(const std::string& name, int firstRewritten);

/// Throws std::runtime_error naming the path when something in `dir` stands where the run will
/// write: a directory where it writes a file (summary.json, a gauge's CSV, ...), or a file where it
/// makes a folder (snapshots/, gauges/, ...). Called before the run, so that it does not fail at
/// its end.
void checkOutputPaths(const std::filesystem::path& dir, const CaseSpec& spec);

/// The case name ([case] name) in the used_parameters.toml of the run whose results `dir` holds;
/// nullopt when no run wrote into it or that file cannot be read as TOML.
std::optional<std::string> earlierRunCaseName(const std::filesystem::path& dir);

/// Throws unless the checkpoint state s holds every record Outputs::importState reads for this
/// case: the snapshot counter and each gauge's followed particle and rows (a missing gauge is an
/// InputError naming the case's line of it). `file` names the checkpoint in messages.
void checkOutputsState(const CaseSpec& spec, const CheckpointState& s, const std::string& file);

/// All per-particle output fields of the current state (also used for the blow-up snapshot).
template <int D>
std::vector<VtuField> particleFields(const Simulation<D>& sim);

}  // namespace blastsph
