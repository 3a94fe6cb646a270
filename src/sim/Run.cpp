#include "sim/Run.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <omp.h>
#include <optional>
#include <sstream>
#include <unistd.h>
#include <sys/resource.h>

#include <toml++/toml.h>

#include "analysis/FragmentRun.hpp"
#include "io/AtomicFile.hpp"
#include "io/CaseWarnings.hpp"
#include "io/Checkpoint.hpp"
#include "io/Json.hpp"
#include "sim/Outputs.hpp"
#include "io/DirectoryLock.hpp"
#include "sim/Restart.hpp"
#include "sim/Setup.hpp"
#include "sim/SetupReport.hpp"

namespace blastsph {

namespace fs = std::filesystem;

std::string usedParametersToml(const CaseSpec& spec) {
    // The case's path in a comment: as ASCII (other bytes as '?'), so that a file name that is not
    // UTF-8 cannot make the file unreadable as TOML.
    std::string path = spec.file.string();
    for (char& ch : path)
        if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7f) ch = '?';
    std::ostringstream s;
    s << kUsedParametersHeader << path << " (defaults included)\n";
    s << toml::toml_formatter(spec.used) << "\n";
    return s.str();
}

/// The absolute tolerance of a match with the output time `target`.
static double timeTolerance(double target) { return kTimeRounding * std::max(target, 1e-30); }

static std::vector<double> snapshotTimes(const CaseSpec& spec) {
    std::vector<double> t = spec.output.times;
    if (spec.output.every > 0)
        for (double x = spec.output.every; x < spec.endTime * (1 - kTimeRounding); x += spec.output.every) t.push_back(x);
    t.push_back(0.0);
    t.push_back(spec.endTime);
    std::sort(t.begin(), t.end());
    t.erase(std::unique(t.begin(), t.end(), [](double a, double b) { return std::abs(a - b) <= 1e-15 + kTimeRounding * std::abs(b); }), t.end());
    return t;
}

/// The step loop's match of an output time: t is `target` to within its rounding.
static bool atTime(double t, double target) { return std::abs(t - target) <= timeTolerance(target); }

/// Index of the first of `times` after t (one written at t, within the tolerance of the step
/// loop's match, counts as passed).
static std::size_t firstTimeAfter(const std::vector<double>& times, double t) {
    std::size_t i = 0;
    while (i < times.size() && times[i] <= t + timeTolerance(times[i])) ++i;
    return i;
}

/// The next checkpoint time of `--checkpoint-every every` after t: the first multiple of every past
/// t (a checkpoint at t, within the step loop's tolerance, counts as passed). Computed, not stepped:
/// an interval below the rounding of t would otherwise never get past it and stall the run; then
/// a checkpoint comes every step, as asked.
static double checkpointAfter(double t, double every) {
    const double passed = t * (1 + kTimeRounding);
    const double next = (std::floor(passed / every) + 1) * every;
    return next > passed ? next : passed * (1 + kTimeRounding) + every;
}

/// The state files a stopped or failed run leaves for inspection (snapshots/NAME.vtu, and in 1D
/// profiles/NAME.csv).
static const char* const kLastStates[] = {"stopped_state", "blowup_last_state", "max_steps_last_state"};

static JsonObject conservedJson(const Conserved& c) {
    JsonObject j;
    j.add("mass", c.mass);
    j.add("momentum", std::vector<double>{c.momentum[0], c.momentum[1], c.momentum[2]});
    j.add("momentum_scale", c.momentumScale);
    j.add("kinetic_energy", c.kinetic);
    j.add("internal_energy", c.internal);
    j.add("interface_work", c.interfaceWork);
    j.add("total_energy", c.total());
    return j;
}

/// Progress: a self-overwriting line on a terminal, a plain log line every 10% otherwise. The rate
/// and the ETA are this process's: particleSteps and wall count from its start (a restart's too).
class Progress {
public:
    Progress(double endTime, bool quiet) : end_(endTime), quiet_(quiet), tty_(isatty(fileno(stderr))) {}
    /// A restart: the run goes on from time t, and the ETA counts the rest from there.
    void resumeAt(double t) {
        startFrac_ = t / end_;
        while (nextFrac_ <= startFrac_) nextFrac_ += 0.1;
    }
    void update(double t, long steps, double particleSteps, double wall, bool force = false) {
        if (quiet_) return;
        const double frac = t / end_;
        const bool due = tty_ ? wall - lastWall_ > 0.5 : frac >= nextFrac_;
        if (!due && !force) return;
        // the closing (forced) line of a log repeats none already written for the same step
        if (force && !tty_ && steps == lastSteps_) return;
        lastWall_ = wall;
        lastSteps_ = steps;
        while (nextFrac_ <= frac) nextFrac_ += 0.1;
        const double rate = wall > 0 ? particleSteps / wall : 0;
        const double eta = frac > startFrac_ ? wall * (1 - frac) / (frac - startFrac_) : 0;
        const std::string line = fmt::format("t = {:.4e} s ({:5.1f}%)  steps {}  {:.3g} particle-steps/s  ETA {:.0f} s",
                                             t, 100 * frac, steps, rate, eta);
        if (tty_) fmt::print(stderr, "\r{}\033[K{}", line, force ? "\n" : "");
        else fmt::print(stderr, "{}\n", line);
    }

private:
    double end_;
    bool quiet_, tty_;
    double lastWall_ = -1, nextFrac_ = 0, startFrac_ = 0;
    long lastSteps_ = -1;
};

namespace {

volatile std::sig_atomic_t stopSignal = 0;
extern "C" void onStopSignal(int) { stopSignal = 1; }

/// SIGINT and SIGTERM stop the run with a checkpoint, except a signal the process was started
/// with ignored (SIGINT in a script's background job, `trap '' TERM`): it stays ignored, as POSIX
/// shells expect of their background jobs.
void catchStopSignals() {
    stopSignal = 0;
    for (const int sig : {SIGINT, SIGTERM})
        if (std::signal(sig, onStopSignal) == SIG_IGN) std::signal(sig, SIG_IGN);
}

}  // namespace

/// A run that reached numerics.max_steps: stopped like a blow-up (exit 3), reported as itself.
class StepLimitError : public BlowUpError {
public:
    using BlowUpError::BlowUpError;
};

/// A stop requested by a signal or by a STOP file in the output folder. One process looks for the
/// file every 20 steps and stops on a signal at once. The processes of a distributed run must stop
/// at the same step: they agree every 20 steps, on whether any of them got a signal or the root
/// found the file.
struct StopRequest {
    bool requested = false, byFile = false;
};
static StopRequest stopRequest(const Ranks& ranks, long steps, const fs::path& stopFile) {
    StopRequest r;
    const bool due = steps % 20 == 0;
    if (!ranks.distributed()) {
        r.byFile = due && fs::exists(stopFile);
        r.requested = stopSignal || r.byFile;
        return r;
    }
    if (!due) return r;
    r.byFile = ranks.root() && fs::exists(stopFile);
    r.requested = ranks.any(stopSignal || r.byFile);
    return r;
}

/// The case's simulation, set up, and the checkpoint it continues from with `--restart` (input
/// errors, a bad checkpoint among them, surface here, before any output).
template <int D>
struct Prepared {
    Simulation<D> sim;
    std::optional<RestartState<D>> restart;
    Prepared(const CaseSpec& spec, const RunOptions& opt, const Ranks& ranks) : sim(spec, setupParticles<D>(spec), ranks) {
        if (!opt.restart.empty()) restart = readRestart<D>(opt.restart, sim.particles(), spec);
        else sim.checkInitialState();  // an initial state without a finite time step is the case's error
    }
};

/// Start the simulation: from the checkpoint (its particles and flaws are moved out of it) or from
/// its initial state. Returns the index of the first output time after the start (a time the
/// checkpoint has passed is not written, and with a restart [output] may have changed).
template <int D>
static std::size_t startSimulation(Prepared<D>& run, const std::vector<double>& times) {
    if (run.restart) {
        const CheckpointState& s = run.restart->state;
        run.sim.restore(std::move(run.restart->particles), std::move(run.restart->flaws), s.time, s.dt, s.steps);
        run.sim.importState(s);
    } else {
        run.sim.initialise();
    }
    return firstTimeAfter(times, run.sim.time());
}

/// The step loop, from output time `next` to the last (end_time), the same for every process of a
/// distributed run: they make the same calls of the simulation in the same order. After each step
/// `afterStep(atOutputTime)` runs (next still that time's index), then `++next` at an output time,
/// then the stop check: a requested stop ends the loop and is returned, unless the last output time
/// was just reached. Otherwise `betweenSteps()` runs. Throws StepLimitError at numerics.max_steps.
template <int D, class AfterStep, class BetweenSteps>
static StopRequest stepThroughOutputTimes(Simulation<D>& sim, const CaseSpec& spec, const Ranks& ranks,
                                          const fs::path& stopFile, const std::vector<double>& times, std::size_t& next,
                                          AfterStep&& afterStep, BetweenSteps&& betweenSteps) {
    while (next < times.size()) {
        if (sim.steps() >= spec.numerics.maxSteps)
            throw StepLimitError(fmt::format("numerics.max_steps = {} reached at t = {:.6e} s (time step {:.3e} s)",
                                             spec.numerics.maxSteps, sim.time(), sim.dt()));
        sim.step(times[next] - sim.time());
        const bool atOutputTime = atTime(sim.time(), times[next]);
        afterStep(atOutputTime);
        if (atOutputTime) ++next;
        const StopRequest stop = stopRequest(ranks, sim.steps(), stopFile);
        if (stop.requested && next < times.size()) return stop;
        betweenSteps();
    }
    return {};
}

/// A process of a distributed run other than the root (core/Ranks.hpp): it runs the root's step
/// loop and writes nothing; the root writes every result. Its result says how the run ended, for
/// the exit status.
template <int D>
static RunResult followRoot(const CaseSpec& spec, const RunOptions& opt, const Ranks& ranks) {
    Prepared<D> run(spec, opt, ranks);
    const std::vector<double> times = snapshotTimes(spec);
    RunResult res;
    catchStopSignals();
    try {
        std::size_t next = startSimulation(run, times);
        res.stopped = stepThroughOutputTimes(run.sim, spec, ranks, opt.outDir / "STOP", times, next, [](bool) {}, [] {}).requested;
        res.completed = !res.stopped;
    } catch (const BlowUpError& e) {
        res.message = e.what();
        res.stepLimit = dynamic_cast<const StepLimitError*>(&e) != nullptr;
    }
    res.steps = run.sim.steps();
    return res;
}

/// The first parameter (its key path) where two used_parameters.toml tables differ, quoted from
/// both ("material[1].E: 2e10 there, 3e10 here"); empty when they agree. `path` is the key so far.
static std::string firstDifference(const toml::node* a, const toml::node* b, const std::string& path) {
    const auto quote = [](const toml::node* n) {
        if (!n) return std::string("(none)");
        std::ostringstream o;
        if (const toml::table* t = n->as_table()) o << *t;
        else if (const toml::array* arr = n->as_array()) o << *arr;
        else n->visit([&](auto&& v) { o << v; });
        return o.str();
    };
    const toml::table* ta = a ? a->as_table() : nullptr;
    const toml::table* tb = b ? b->as_table() : nullptr;
    if (ta && tb) {
        std::vector<std::string> keys;
        for (const auto& [k, v] : *ta) keys.emplace_back(k.str());
        for (const auto& [k, v] : *tb)
            if (!ta->contains(k.str())) keys.emplace_back(k.str());
        for (const std::string& k : keys)
            if (std::string d = firstDifference(ta->get(k), tb->get(k), path.empty() ? k : path + "." + k); !d.empty())
                return d;
        return "";
    }
    const toml::array* aa = a ? a->as_array() : nullptr;
    const toml::array* ab = b ? b->as_array() : nullptr;
    if (aa && ab && aa->is_array_of_tables() && ab->is_array_of_tables()) {
        for (std::size_t i = 0; i < std::max(aa->size(), ab->size()); ++i)
            if (std::string d = firstDifference(aa->get(i), ab->get(i), fmt::format("{}[{}]", path, i)); !d.empty())
                return d;
        return "";
    }
    const std::string qa = quote(a), qb = quote(b);  // one writer made both: equal values print alike
    return qa == qb ? "" : fmt::format("{}: {} there, {} here", path, qa, qb);
}

/// Where the run recorded in `file` (a run folder's used_parameters.toml) and this run (`text`,
/// usedParametersToml) differ in what decides their states, quoted; empty when they do not. What a
/// restart may change (end_time, [output], [numerics]) and where a material's data came from
/// (`source`, a path that depends on the case's path and the current directory) are left out.
static std::string differentRunParameter(const fs::path& file, const std::string& text) {
    toml::table there, here;
    try {
        there = toml::parse_file(file.string());
        here = toml::parse(text);
    } catch (const toml::parse_error& e) {
        return fmt::format("its {} cannot be read: {}", file.string(), e.description());
    }
    for (toml::table* t : {&there, &here}) {
        t->erase("output");
        t->erase("numerics");
        if (toml::table* c = (*t)["case"].as_table()) c->erase("end_time");
        if (toml::array* materials = (*t)["material"].as_array())
            for (toml::node& m : *materials)
                if (toml::table* mt = m.as_table()) mt->erase("source");
    }
    return firstDifference(&there, &here, "");
}

/// A word for a POSIX shell: as it is when it has only safe characters, else in single quotes.
static std::string shellWord(const std::string& w) {
    const bool safe = !w.empty() && w.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                                        "0123456789_-+=./:,@%") == std::string::npos;
    if (safe) return w;
    std::string q = "'";
    for (char ch : w) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
}

/// The command that continues a run from its checkpoint `file`, to paste into a shell (under
/// mpirun -np N for a distributed run): the executable as it was invoked, the same case, folder,
/// thread count and checkpoint interval. mpirun's own options (--bind-to, --oversubscribe, --host)
/// are the user's to repeat (README).
static std::string resumeCommand(const CaseSpec& spec, const RunOptions& opt, const Ranks& ranks, const fs::path& file) {
    const std::string launcher = ranks.distributed() ? fmt::format("mpirun -np {} ", ranks.size()) : "";
    std::string cmd = fmt::format("{}{} run {} -o {} --restart {}", launcher, shellWord(opt.program),
                                  shellWord(spec.file.string()), shellWord(opt.outDir.string()), shellWord(file.string()));
    if (opt.threads > 0) cmd += fmt::format(" --threads {}", opt.threads);
    if (opt.checkpointEvery > 0) cmd += fmt::format(" --checkpoint-every {}", opt.checkpointEvery);
    if (opt.checkpointWallMinutes > 0) cmd += fmt::format(" --checkpoint-every {}min", opt.checkpointWallMinutes);
    return cmd;
}

std::string energyDriftWarning(double relativeDrift) {
    if (std::abs(relativeDrift) <= kEnergyDriftWarning) return "";  // NaN warns
    return fmt::format("the total energy changed by {:+.3g}% over the run (relative_energy_drift in summary.json; the "
                       "paper's rock blast drifts by 1.25%): do not trust these results. The time step is probably too "
                       "long for this case (bodies closing across a gap faster than their sound speed, which no term "
                       "of Eqs. 30-32 sees, say): run it again with a smaller [numerics] cfl",
                       100 * relativeDrift);
}

template <int D>
static RunResult runDim(const CaseSpec& spec, const RunOptions& opt) {
    using clock = std::chrono::steady_clock;
    const Ranks& ranks = Ranks::world();
    if (!ranks.root()) return followRoot<D>(spec, opt, ranks);
    Prepared<D> run(spec, opt, ranks);  // input errors surface here, before any output
    Simulation<D>& sim = run.sim;
    const std::optional<RestartState<D>>& restart = run.restart;
    ensureWritableDirectory(opt.outDir);
    const DirectoryLock lock(opt.outDir);  // one run at a time in a folder
    if (!lock.warning().empty()) fmt::print(stderr, "blastsph: warning: {}\n", lock.warning());
    checkOutputPaths(opt.outDir, spec);
    // A restart continues the run its checkpoint came from: into that run's folder (the checkpoint's
    // grandparent), a new one, or one holding a run of the same case name; another case's run is
    // not mixed in.
    if (restart) {
        std::error_code ec;
        // absolute first: a checkpoint given as checkpoints/NAME has no grandparent of its own
        const bool ownFolder = fs::equivalent(fs::absolute(opt.restart, ec).parent_path().parent_path(), opt.outDir, ec);
        // Another case's run is refused; another run of this case when its physics differ (the
        // folder's snapshots before the checkpoint, which the restart keeps, would not be this run's).
        if (const auto other = earlierRunCaseName(opt.outDir); !ownFolder && other) {
            if (*other != spec.name)
                throw std::runtime_error(fmt::format(
                    "'{}' holds the results of case '{}' (its used_parameters.toml), not of '{}', and the checkpoint is "
                    "not one of its run's: a restart continues its own run; give another -o", opt.outDir.string(), *other,
                    spec.name));
            if (const std::string diff = differentRunParameter(opt.outDir / "used_parameters.toml", usedParametersToml(spec));
                !diff.empty())
                throw std::runtime_error(fmt::format(
                    "'{}' holds a run of case '{}' with other parameters than this one's ({}), and the checkpoint is "
                    "not one of its run's: the results it keeps would not be this run's; restart into the checkpoint's "
                    "own folder or a new one (another -o)", opt.outDir.string(), spec.name, diff));
        }
        // The restart continues the folder's snapshot collection (Outputs::importState): one it
        // cannot read is refused now, before used_parameters.toml or a gauge record is rewritten.
        if (const fs::path pvd = opt.outDir / "snapshots.pvd"; fs::exists(pvd)) PvdSeries(pvd).load();
    }
    printCaseWarnings(spec);  // only now: a case the set-up refuses gets its error alone
    // A time step so small that the run cannot end within max_steps (check's estimate says so too;
    // the shipped cases' steps have stayed within 0.89-2.0 times its lower end, so ten times is certain).
    if (!restart && spec.endTime / sim.dt() > 10.0 * static_cast<double>(spec.numerics.maxSteps))
        fmt::print(stderr, "blastsph: warning: at its initial time step ({:.3e} s, {}) the run needs about {:.3g} "
                           "steps to end_time, more than ten times numerics.max_steps ({}): it will stop there "
                           "(exit 3); check the materials' density and moduli, or raise max_steps\n",
                   sim.dt(), sim.timeStepLimiter(), spec.endTime / sim.dt(), spec.numerics.maxSteps);
    // The blast holes of the closing fragment analysis, from the particles as set up.
    const bool damagingRock = hasDamagingRock(spec);
    const std::vector<BlastHole> holes = damagingRock ? chargeHoles<D>(spec, sim.particles()) : std::vector<BlastHole>{};
    std::vector<std::string> placementWarnings;
    gaugePlacement<D>(spec, sim.particles(), placementWarnings);
    chargeWarnings<D>(spec, sim.particles(), placementWarnings);
    for (const std::string& w : placementWarnings) fmt::print(stderr, "blastsph: warning: {}\n", w);
    // A restart into a run's folder removes what that run wrote after the checkpoint, the state
    // it stopped in among it (below); a folder that no run wrote is left alone, as without --restart.
    const bool intoARunsFolder = restart && writtenByARun(opt.outDir);
    if (restart) {
        for (const std::string& change : numericsChanges(spec, restart->state))
            fmt::print(stderr, "blastsph: warning: [numerics] differs from the checkpoint's: {}; the continued run is not "
                               "the uninterrupted one\n", change);
    } else if (clearEarlierResults(opt.outDir) && !opt.quiet) {
        fmt::print(stderr, "blastsph: replacing the results of an earlier run in {}\n", opt.outDir.string());
    }
    // A STOP file already there when the run begins stops it at its first look (every 20 steps),
    // as asked; one left from before (a run that a STOP file stops, or that completes past one,
    // removes it) would do so unnoticed, so it is named.
    if (fs::exists(opt.outDir / "STOP"))
        fmt::print(stderr, "blastsph: warning: {} exists: the run stops at its first look for it (every 20 steps; "
                           "remove the file to let it go on)\n", (opt.outDir / "STOP").string());
    RunResult res;
    const auto t0 = clock::now();
    auto wall = [&] { return std::chrono::duration<double>(clock::now() - t0).count(); };
    writeFileAtomically(opt.outDir / "used_parameters.toml", usedParametersToml(spec));
    Outputs<D> out(opt.outDir, sim);
    Progress progress(spec.endTime, opt.quiet);
    const std::vector<double> times = snapshotTimes(spec);
    RunCounters k;
    std::size_t next = 0;  // index of the next output time
    double& particleSteps = k.particleSteps;  // of the whole run, a restart's predecessors included
    double& pairSteps = k.pairSteps;
    double particleSteps0 = 0, pairSteps0 = 0;  // those of the run before a restart: not this process's
    Conserved& start = k.start;
    const fs::path ckptDir = opt.outDir / "checkpoints";
    auto writeCheckpointNow = [&]() {
        fs::create_directories(ckptDir);
        CheckpointState s{sim.time(), sim.dt(), sim.steps(), {}, {}};
        exportCounters(k, s);
        exportCaseParameters(spec, s);
        sim.exportState(s);
        out.exportState(s);
        const fs::path file = checkpointPath(ckptDir, sim.steps());
        writeCheckpoint<D>(file, sim.particles(), sim.flaws(), s);
        pruneCheckpoints(ckptDir, sim.steps());
        return file;
    };
    catchStopSignals();
    double nextCheckpoint = opt.checkpointEvery > 0 ? opt.checkpointEvery : 1e300;
    double lastCheckpointWall = 0;
    constexpr double kFallingDtRatio = 1e-3;  // of the initial time step: warn once
    bool warnedFallingDt = false;
    constexpr double kSqueezeRatio = 1.1;  // an unburnt explosive compressed by 10% with no pressure of its own
    bool warnedSqueeze = false;
    try {
        next = startSimulation(run, times);
        if (restart) {
            const CheckpointState& s = restart->state;  // its particles and flaws are the simulation's now
            k = restart->counters;
            particleSteps0 = particleSteps;
            pairSteps0 = pairSteps;
            progress.resumeAt(sim.time());
            out.importState(s, s.time);
            int later = 0;
            if (intoARunsFolder) {
                std::vector<std::string> gauges;
                for (const GaugeSpec& g : spec.gauges) gauges.push_back(g.name);
                clearResultsAfterCheckpoint(opt.outDir, out.nextSnapshotIndex(), gauges);
                later = removeCheckpointsAfter(ckptDir, sim.steps());
            }
            if (opt.checkpointEvery > 0) nextCheckpoint = checkpointAfter(sim.time(), opt.checkpointEvery);
            if (!opt.quiet) fmt::print(stderr, "blastsph: restarted from {} at t = {:.6e} s (step {})\n", opt.restart.string(), sim.time(), sim.steps());
            if (!opt.quiet && later > 0)
                fmt::print(stderr, "blastsph: removed {} checkpoint{} of later steps from {}: the results after this "
                                   "checkpoint are written again\n",
                           later, later == 1 ? "" : "s", ckptDir.string());
            // A checkpoint at end_time (a case cut short to it): no step is left, but the end's
            // snapshot is written all the same, unless the series has it already (a review's restart
            // wrote none, and into the run's folder removed the later one)
            const auto& series = out.series();
            if (next == times.size() && (series.empty() || !atTime(series.back().first, sim.time()))) {
                out.sampleGauges(sim, true);  // end_time always gets a row (none if the checkpoint's step has one)
                out.snapshot(sim);
            }
        } else {
            start = sim.conserved();
            out.sampleGauges(sim);
            for (std::size_t i = 0; i < next; ++i) out.snapshot(sim);  // the time 0 snapshot
        }
        auto afterStep = [&](bool atOutputTime) {
            // every 20 steps (one pass over the particles) until it has warned once
            if (!warnedSqueeze && sim.steps() % 20 == 0)
                if (const std::string w = sim.squeezedUnburntExplosive(kSqueezeRatio); !w.empty()) {
                    warnedSqueeze = true;
                    fmt::print(stderr, "\nblastsph: warning: {}\n", w);
                }
            particleSteps += static_cast<double>(sim.particles().size());
            pairSteps += static_cast<double>(sim.pairCount());
            out.sampleGauges(sim, atOutputTime && next + 1 == times.size());  // end_time always gets a row
            if (atOutputTime) out.snapshot(sim);
            progress.update(sim.time(), sim.steps(), particleSteps - particleSteps0, wall());
            if (!warnedFallingDt && sim.dt() < kFallingDtRatio * sim.dtInitial()) {
                // Between here and the collapse (1e-6 of the initial step) a run can crawl for a long time.
                warnedFallingDt = true;
                fmt::print(stderr, "\nblastsph: warning: at t = {:.6e} s (step {}) the time step has fallen to {:.3e} s, "
                               "below {:g} of the initial {:.3e} s, {}; the run stops as a blow-up if it falls to 1e-6 "
                               "of the initial\n", sim.time(), sim.steps(), sim.dt(), kFallingDtRatio, sim.dtInitial(),
                           sim.timeStepLimiter());
            }
        };
        auto betweenSteps = [&] {
            const bool simDue = sim.time() >= nextCheckpoint * (1 - kTimeRounding);
            const bool wallDue = opt.checkpointWallMinutes > 0 && wall() - lastCheckpointWall >= 60 * opt.checkpointWallMinutes;
            if ((simDue || wallDue) && next < times.size()) {
                writeCheckpointNow();
                lastCheckpointWall = wall();
                if (opt.checkpointEvery > 0) nextCheckpoint = checkpointAfter(sim.time(), opt.checkpointEvery);
            }
        };
        const StopRequest stop = stepThroughOutputTimes(sim, spec, ranks, opt.outDir / "STOP", times, next, afterStep, betweenSteps);
        if (stop.requested) {
            const fs::path file = writeCheckpointNow();
            out.snapshot(sim, kLastStates[0]);
            if (stop.byFile) fs::remove(opt.outDir / "STOP");
            res.stopped = true;
            res.message = fmt::format("stopped by {} at t = {:.6e} s (step {}); checkpoint {}",
                                      stop.byFile ? "a STOP file" : "a signal", sim.time(), sim.steps(), file.string());
            fmt::print(stderr, "\nblastsph: {}\nblastsph: resume with: {}\n", res.message,
                       resumeCommand(spec, opt, ranks, file));
        }
        progress.update(sim.time(), sim.steps(), particleSteps - particleSteps0, wall(), true);
        res.completed = !res.stopped;
        // A STOP file that came after the last look (every 20 steps) would stop the folder's next run
        if (res.completed && fs::exists(opt.outDir / "STOP")) {
            fs::remove(opt.outDir / "STOP");
            if (!opt.quiet) fmt::print(stderr, "blastsph: the run completed before it saw the STOP file; removed it\n");
        }
        if (damagingRock && res.completed) {
            const std::string s = writeFragmentAnalysis<D>(sim.particles(), spec, holes, opt.outDir / "fragments",
                                                           FragmentOptions{}.damageThreshold, sim.time());
            if (!opt.quiet) fmt::print(stderr, "{}", s);
        }
    } catch (const BlowUpError& e) {
        // Reported with or without --quiet: it says why the run stopped and where its last state is.
        res.message = e.what();
        res.stepLimit = dynamic_cast<const StepLimitError*>(&e) != nullptr;
        const std::string name = res.stepLimit ? kLastStates[2] : kLastStates[1];
        // The message first: a state that cannot be written (a full disk) must not hide it.
        fmt::print(stderr, "\nblastsph: {}\n", res.message);
        try {
            out.snapshot(sim, name);
            fmt::print(stderr, "blastsph: last state written to {}\n", (opt.outDir / "snapshots" / (name + ".vtu")).string());
        } catch (const std::exception& w) {
            res.message += fmt::format("; its last state could not be written: {}", w.what());
            fmt::print(stderr, "blastsph: error: the last state could not be written: {}\n", w.what());
        }
        if (res.stepLimit) {
            // A complete step's state (the limit is checked before a step): the run can go on
            // from it with a larger numerics.max_steps.
            const fs::path file = writeCheckpointNow();
            fmt::print(stderr, "blastsph: to go on, raise numerics.max_steps in {} and run: {}\n", spec.file.string(),
                       resumeCommand(spec, opt, ranks, file));
            res.message += "; checkpoint " + file.string();
        }
    }
    res.steps = sim.steps();
    res.wallSeconds = wall();
    const Conserved end = sim.conserved();
    JsonObject j;
    j.add("case", spec.name);
    j.add("dimension", static_cast<long>(D));
    j.add("status", res.completed ? "completed" : res.stopped ? "stopped" : res.stepLimit ? "max_steps" : "blow-up");
    if (!res.completed) j.add("message", res.message);
    j.add("particles", static_cast<long>(sim.particles().size()));
    j.add("escaped_particles", static_cast<long>(sim.escapedCount()));
    j.add("steps", res.steps);
    j.add("end_time", sim.time());
    j.add("threads", static_cast<long>(omp_get_max_threads()));
    j.add("processes", static_cast<long>(ranks.size()));  // MPI ranks (docs/design.md "Several machines")
    if (ranks.distributed()) j.add("exchange_wall_time_s", sim.exchangeSeconds());  // the root's
    j.add("wall_time_s", res.wallSeconds);
    // rates of this process's own steps (a restart's wall time counts from its checkpoint)
    j.add("particle_steps_per_s", res.wallSeconds > 0 ? (particleSteps - particleSteps0) / res.wallSeconds : 0.0);
    j.add("pair_interactions_per_s", res.wallSeconds > 0 ? (pairSteps - pairSteps0) / res.wallSeconds : 0.0);
    j.add("start", conservedJson(start));
    j.add("end", conservedJson(end));
    const double de = start.total() != 0 ? (end.total() - start.total()) / std::abs(start.total()) : 0.0;
    j.add("relative_energy_drift", de);
    if (const std::string w = energyDriftWarning(de); !w.empty() && res.completed) {
        j.add("warning", w);
        fmt::print(stderr, "blastsph: warning: {}\n", w);
    }
    const double pscale = std::max(end.momentumScale, start.momentumScale);
    j.add("relative_momentum_error", pscale > 0 ? (end.momentum - start.momentum).norm() / pscale : 0.0);
    j.add("relative_mass_error", (end.mass - start.mass) / start.mass);
    writeFileAtomically(opt.outDir / "summary.json", j.str() + "\n");
    return res;
}

RunResult runCase(const CaseSpec& spec, const RunOptions& opt) {
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    switch (spec.dim) {
        case 1: return runDim<1>(spec, opt);
        case 2: return runDim<2>(spec, opt);
        default: return runDim<3>(spec, opt);
    }
}

/// This process's largest resident memory so far, bytes (getrusage: Linux gives kilobytes).
static double peakResidentBytes() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return 1024.0 * static_cast<double>(usage.ru_maxrss);
}

template <int D>
static std::string checkDim(const CaseSpec& spec) {
    const double baseBytes = peakResidentBytes();  // the program and the case, before any particle
    Simulation<D> sim(spec, setupParticles<D>(spec));
    std::vector<std::string> placementWarnings;  // the particles the run's gauges would follow
    const std::vector<std::string> gauges = gaugePlacement<D>(spec, sim.particles(), placementWarnings);
    chargeWarnings<D>(spec, sim.particles(), placementWarnings);
    sim.initialise();
    const std::size_t n = sim.particles().size();
    const double pairs = static_cast<double>(sim.pairCount());
    const double dt0 = sim.dt(), estSteps = spec.endTime / dt0;
    // Eq. 31's time step grows about twofold once the viscosity switch relaxes from alpha(0) to
    // alpha*, which it does within a few tens of steps away from the shocks: the run's steps
    // typically lie between the two counts, or up to ~10% below the lower one when the time step
    // grows as the flow expands (docs/design.md, "check's step estimate").
    double dtRelaxed = dt0;
    if (spec.numerics.viscositySwitch && spec.numerics.alphaInitial > spec.numerics.alphaMin) {
        for (double& alpha : sim.particles().alpha) alpha = spec.numerics.alphaMin;
        sim.initialise();
        dtRelaxed = std::max(dt0, sim.dt());
    }
    // whole steps, the last one shortened to land on end_time, so never 0; a count beyond 1e9 as such
    const auto steps = [](double x) { return x < 1e9 ? fmt::format("{:.0f}", std::ceil(x)) : fmt::format("{:.3g}", x); };
    std::string s = fmt::format("case '{}' ({}), dimension {}\n", spec.name, spec.file.string(), D);
    s += fmt::format("particles: {}\n", n);
    const char* massUnit = D == 1 ? "kg/m^2" : D == 2 ? "kg/m" : "kg";  // per unit area, thickness
    double explosiveMass = 0, rockMass = 0;
    for (std::size_t k = 0; k < spec.materials.size(); ++k) {
        std::size_t cnt = 0;
        double mass = 0;
        for (std::size_t a = 0; a < n; ++a)
            if (sim.particles().material[a] == static_cast<int>(k)) ++cnt, mass += sim.particles().mass[a];
        s += fmt::format("  material {} '{}': {} particles, mass {:.4g} {}  [{}]\n", k, spec.materials[k].name, cnt, mass,
                         massUnit, spec.materials[k].source);
        if (spec.materials[k].isSolid()) rockMass += mass;
        if (spec.materials[k].kind() == MaterialKind::Explosive) explosiveMass += mass;
    }
    if (explosiveMass > 0 && rockMass > 0)  // the powder factor, by mass (a bench blast: about 0.2-1 kg/t)
        s += fmt::format("explosive per rock mass: {:.3g} kg per tonne of rock\n", 1e3 * explosiveMass / rockMass);
    for (const std::string& g : gauges) s += g + "\n";
    for (const std::string& w : placementWarnings) s += "warning: " + w + "\n";
    s += fmt::format("neighbours per particle: {:.1f}\n", pairs / std::max<std::size_t>(n, 1));
    if (dtRelaxed > dt0 * (1.0 + 1e-9))
        s += fmt::format("initial time step: {:.3e} s, {:.3e} s once the viscosity switch has relaxed to alpha* = {:g}; "
                         "estimated steps to end_time {:.3e} s: {} to {} (fewer if the time step grows as the flow expands, "
                         "more if it falls)\n",
                         dt0, dtRelaxed, spec.numerics.alphaMin, spec.endTime, steps(spec.endTime / dtRelaxed), steps(estSteps));
    else
        s += fmt::format("initial time step: {:.3e} s; estimated steps to end_time {:.3e} s: {} (more if the time step "
                         "falls)\n", dt0, spec.endTime, steps(estSteps));
    const double maxSteps = static_cast<double>(spec.numerics.maxSteps);
    if (!(spec.endTime / dtRelaxed <= maxSteps))
        s += fmt::format("warning: that is more than numerics.max_steps ({}): the run will probably stop there (exit 3)\n",
                         spec.numerics.maxSteps);
    else if (!(estSteps <= maxSteps))
        s += fmt::format("warning: numerics.max_steps ({}) is within that range: the run may stop there (exit 3)\n",
                         spec.numerics.maxSteps);
    // Every output time ends a step (the step loop lands on it): more of them than steps lengthen
    // the run, and each snapshot rewrites the series and every gauge's file whole.
    const std::size_t snapshots = snapshotTimes(spec).size();
    s += fmt::format("snapshots: {} (0, end_time, [output] times and every){}\n", snapshots,
                     spec.output.vtu ? "" : "; VTU off, the gauges' files are written at each");
    if (static_cast<double>(snapshots) > spec.endTime / dtRelaxed)
        s += fmt::format("warning: that is more than the estimated steps: each output time ends a step, so the run takes "
                         "at least {} steps; give fewer output times or a longer [output] every\n", snapshots);
    // Memory: this process's peak after the set-up and the first rates (the particles, neighbour
    // lists, flaws), measured, plus the largest of what a run adds at times: a snapshot is built
    // whole in memory (the fields' copies and their base64 text), and damaging rock's closing
    // fragment analysis; both per particle as measured on the shipped cases (docs/design.md,
    // "check's memory estimate"). The arrays' own count was 2-3 times too low for rock (a review).
    const double setUpBytes = peakResidentBytes();
    constexpr double kSnapshotBytes = 800, kFragmentBytes = 750;  // per particle
    const double extra = std::max(spec.output.vtu ? kSnapshotBytes : 0.0, hasDamagingRock(spec) ? kFragmentBytes : 0.0);
    // The gauges' rows are held until the end, one a step (the lower count: the time step once the
    // switch has relaxed) or one per gauge_every interval; a row's length as measured on the shipped
    // cases (73, 185 and 258 characters in 1D, 2D and 3D: more columns are non-zero).
    const double gaugeRowBytes = D == 1 ? 100 : D == 2 ? 200 : 270;
    const double relaxedSteps = spec.endTime / dtRelaxed;
    const double gaugeRows = spec.output.gaugeEvery > 0 ? std::min(relaxedSteps, spec.endTime / spec.output.gaugeEvery) : relaxedSteps;
    const double gaugeBytes = gaugeRowBytes * static_cast<double>(spec.gauges.size()) * std::ceil(gaugeRows);
    const double peak = setUpBytes + extra * static_cast<double>(n) + gaugeBytes;
    s += fmt::format("memory: {:.1f} MB at set-up (measured: this process's peak), about {:.1f} MB at the run's peak "
                     "({}{}; {:.0f} bytes per particle beyond the {:.1f} MB the program held before the set-up)\n",
                     setUpBytes / 1e6, peak / 1e6,
                     extra == 0 ? "no snapshots, no fragment analysis"
                     : extra == kSnapshotBytes ? "writing a snapshot" : "the closing fragment analysis",
                     gaugeBytes >= 1e5 ? fmt::format(", with {:.1f} MB of gauge rows", gaugeBytes / 1e6) : std::string(),
                     (peak - baseBytes) / std::max<double>(1.0, n), baseBytes / 1e6);
    return s;
}

std::string checkCase(const CaseSpec& spec) {
    switch (spec.dim) {
        case 1: return checkDim<1>(spec);
        case 2: return checkDim<2>(spec);
        default: return checkDim<3>(spec);
    }
}

}  // namespace blastsph
