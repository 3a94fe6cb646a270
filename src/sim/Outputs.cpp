#include "sim/Outputs.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <fmt/format.h>
#include <numeric>
#include <regex>

#include <toml++/toml.h>

#include "core/Error.hpp"
#include "io/AtomicFile.hpp"
#include "physics/StressSplit.hpp"
#include "sim/SetupReport.hpp"
#include "sph/Kernel.hpp"

namespace blastsph {

namespace fs = std::filesystem;

namespace {

/// The Cauchy stress particle a acts with (tension positive): a solid's stress, -p I for gas.
template <int D>
Mat3 actingStress(const Particles<D>& P, const std::vector<Material>& mats, std::size_t a) {
    return mats[P.material[a]].isSolid() ? P.stress[a] : Mat3(-P.p[a] * Mat3::Identity());
}

}  // namespace

template <int D>
std::vector<VtuField> particleFields(const Simulation<D>& sim) {
    const auto& P = sim.particles();
    const std::size_t n = P.size();
    auto scalar = [&](const char* name, auto get) {
        VtuField f{name, 1, std::vector<double>(n)};
        for (std::size_t a = 0; a < n; ++a) f.data[a] = get(a);
        return f;
    };
    std::vector<VtuField> out;
    out.push_back(scalar("id", [&](std::size_t a) { return double(P.id[a]); }));
    out.push_back(scalar("material", [&](std::size_t a) { return double(P.material[a]); }));
    VtuField vel{"velocity", 3, std::vector<double>(3 * n)};
    for (std::size_t a = 0; a < n; ++a) {
        const Vec3 v = embed<D>(P.v[a]);
        for (int k = 0; k < 3; ++k) vel.data[3 * a + k] = v[k];
    }
    out.push_back(std::move(vel));
    out.push_back(scalar("density", [&](std::size_t a) { return P.rho[a]; }));
    out.push_back(scalar("pressure", [&](std::size_t a) { return P.p[a]; }));
    out.push_back(scalar("internal_energy", [&](std::size_t a) { return P.e[a]; }));
    out.push_back(scalar("burn_fraction", [&](std::size_t a) { return P.burnFraction[a]; }));
    out.push_back(scalar("smoothing_length", [&](std::size_t a) { return P.h[a]; }));
    out.push_back(scalar("sound_speed", [&](std::size_t a) { return P.c[a]; }));
    out.push_back(scalar("alpha", [&](std::size_t a) { return P.alpha[a]; }));
    out.push_back(scalar("mass", [&](std::size_t a) { return P.mass[a]; }));
    out.push_back(scalar("damage", [&](std::size_t a) { return P.damage[a]; }));
    out.push_back(scalar("plastic_strain", [&](std::size_t a) { return P.plasticStrain[a]; }));
    out.push_back(scalar("peak_speed", [&](std::size_t a) { return P.peakSpeed[a]; }));
    VtuField stress{"stress", 9, std::vector<double>(9 * n)};
    VtuField principal{"principal_stress", 3, std::vector<double>(3 * n)};
    const auto& mats = sim.spec().materials;
    for (std::size_t a = 0; a < n; ++a) {
        const Mat3 s = actingStress(P, mats, a);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) stress.data[9 * a + 3 * i + j] = s(i, j);
        const Vec3 ps = principalStresses(s);
        for (int k = 0; k < 3; ++k) principal.data[3 * a + k] = ps[k];
    }
    out.push_back(std::move(stress));
    out.push_back(std::move(principal));
    return out;
}

template <int D>
Outputs<D>::Outputs(fs::path dir, const Simulation<D>& sim) : dir_(std::move(dir)), pvd_(dir_ / "snapshots.pvd") {
    fs::create_directories(dir_ / "snapshots");
    if (D == 1 && sim.spec().output.profiles) fs::create_directories(dir_ / "profiles");
    if (!sim.spec().gauges.empty()) fs::create_directories(dir_ / "gauges");
    const auto& P = sim.particles();
    for (const auto& g : sim.spec().gauges) {
        Gauge gauge{g, -1, ""};
        if (g.follow) gauge.particleId = P.id[nearestParticle<D>(P, g.position)];
        gauges_.push_back(std::move(gauge));
    }
}

template <int D>
void Outputs<D>::snapshot(const Simulation<D>& sim, const std::string& tag) {
    // the gauges first: small files, written even when the snapshot's VTU then fails (a full disk)
    flushGauges();
    const auto& P = sim.particles();
    const std::string base = tag.empty() ? fmt::format("snap_{:04d}", snapshotIndex_++) : tag;
    // the state of a blow-up or a stop is written for inspection even when snapshots are off
    if (sim.spec().output.vtu || !tag.empty()) {
        std::vector<std::array<double, 3>> pts(P.size());
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Vec3 x = embed<D>(P.x[a]);
            pts[a] = {x[0], x[1], x[2]};
        }
        const std::string rel = "snapshots/" + base + ".vtu";
        writeVtu(dir_ / rel, pts, particleFields(sim), sim.time());
        if (tag.empty()) pvd_.add(sim.time(), rel);
    }
    if (D == 1 && sim.spec().output.profiles) {
        std::vector<std::size_t> order(P.size());
        std::iota(order.begin(), order.end(), 0);
        // by x, a NaN position (a blow-up's state) last: std::sort needs a strict weak order
        std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
            const double xa = P.x[a][0], xb = P.x[b][0];
            return std::isnan(xb) ? !std::isnan(xa) : xa < xb;
        });
        std::string csv = fmt::format("# t = {}\nx,rho,p,v,e,Y,h,alpha,c,material,escaped\n", sim.time());
        for (std::size_t a : order)
            csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", P.x[a][0], P.rho[a], P.p[a], P.v[a][0], P.e[a],
                               P.burnFraction[a], P.h[a], P.alpha[a], P.c[a], P.material[a], sim.escaped(a) ? 1 : 0);
        writeFileAtomically(dir_ / "profiles" / (base + ".csv"), csv);
    }
}

/// The sampling interval [k every, (k + 1) every) that t lies in: k (a time within rounding below a
/// multiple of `every` counts as that multiple).
static double gaugeInterval(double t, double every) { return std::floor(t / every + 1e-9); }

template <int D>
void Outputs<D>::sampleGauges(const Simulation<D>& sim, bool endTime) {
    if (gauges_.empty()) return;
    const double every = sim.spec().output.gaugeEvery;
    // With gauge_every, a row at the first step of each interval: about end_time / gauge_every rows
    // whatever the time step.
    if (every > 0 && !endTime && gaugeInterval(sim.time(), every) <= gaugeInterval(lastGaugeTime_, every)) return;
    if (sim.time() == lastGaugeTime_) return;  // a row per time
    lastGaugeTime_ = sim.time();
    const auto& P = sim.particles();
    const auto& mats = sim.spec().materials;
    for (auto& g : gauges_) {
        Vec3 x, v;
        double rho, p, Y, dmg;
        Mat3 s;
        if (g.spec.follow) {
            const std::size_t a = sim.indexOf(g.particleId);
            x = embed<D>(P.x[a]);
            v = embed<D>(P.v[a]);
            rho = P.rho[a]; p = P.p[a]; Y = P.burnFraction[a]; dmg = P.damage[a];
            s = actingStress(P, mats, a);
        } else {
            // Shepard-normalised SPH interpolation at the fixed point, over the particles still in the
            // calculation (an escaped one's volume m/rho at the density cut-off would swamp it).
            x = g.spec.position;
            double w = 0;
            v.setZero(); rho = p = Y = dmg = 0; s.setZero();
            for (std::size_t a = 0; a < P.size(); ++a) {
                if (sim.escaped(a)) continue;
                const double r = (embed<D>(P.x[a]) - x).norm();
                const double wa = P.mass[a] / P.rho[a] * CubicSpline<D>::value(r, P.h[a]);
                if (wa == 0) continue;
                w += wa;
                v += wa * embed<D>(P.v[a]);
                rho += wa * P.rho[a]; p += wa * P.p[a]; Y += wa * P.burnFraction[a]; dmg += wa * P.damage[a];
                s += wa * actingStress(P, mats, a);
            }
            if (w > 0) { v /= w; rho /= w; p /= w; Y /= w; dmg /= w; s /= w; }
        }
        g.rows += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", sim.time(), x[0], x[1], x[2], rho,
                              p, v[0], v[1], v[2], Y, s(0, 0), s(1, 1), s(2, 2), s(0, 1), dmg, s(0, 2), s(1, 2));
    }
}

std::string gaugeRowsWithShear(const std::string& rows) {
    std::string out;
    out.reserve(rows.size());
    std::size_t begin = 0;
    while (begin < rows.size()) {
        std::size_t end = rows.find('\n', begin);
        if (end == std::string::npos) end = rows.size();
        const std::string row = rows.substr(begin, end - begin);
        out += row;
        if (std::count(row.begin(), row.end(), ',') == 14) out += ",nan,nan";  // 15 columns: without sxz, syz
        out += '\n';
        begin = end + 1;
    }
    return out;
}

namespace {

// What a run, a stop or `blastsph fragments` writes, by name (also as the temporary name
// writeFileAtomically gives it, NAME.tmp.PID, which a killed run can leave).
const std::regex kRunFile(R"((snap_\d+|stopped_state|blowup_last_state|max_steps_last_state)\.(vtu|csv)(\.tmp\.\d+)?)");
const std::regex kCheckpointFile(R"(checkpoint_\d+\.bsph(\.tmp\.\d+)?)");
const std::regex kFragmentFile(R"((fragments\.(vtu|csv|json)|passing\.csv|size_distribution\.json)(\.tmp\.\d+)?)");
const std::regex kSnapshotFragmentsDir(R"((snap_\d+|stopped_state|blowup_last_state|max_steps_last_state)(_fragments)?)");
const std::regex kStagedHistoryDir(R"(\.fragments_history\.(tmp|old)\.\d+)");
const std::regex kGaugeFile(R"(.*\.csv(\.tmp\.\d+)?)");
const std::regex kGaugeTemporary(R"(.*\.csv\.tmp\.\d+)");
// What killed writes leave in the run's folder itself (ensureWritableDirectory's probe among them)
const std::regex kRunTemporary(R"((snapshots\.pvd|summary\.json|used_parameters\.toml)\.tmp\.\d+|\.blastsph_write_probe\.\d+)");

bool isFile(const fs::directory_entry& e) { return e.is_regular_file() && !e.is_symlink(); }

/// Removes the regular files of `dir` whose names match `re` (and for which `also` holds).
template <class Pred>
void removeFiles(const fs::path& dir, const std::regex& re, Pred also) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return;
    std::vector<fs::path> doomed;
    for (const auto& e : fs::directory_iterator(dir))
        if (isFile(e) && std::regex_match(e.path().filename().string(), re) && also(e.path())) doomed.push_back(e.path());
    for (const auto& f : doomed) fs::remove(f);
}
void removeFiles(const fs::path& dir, const std::regex& re) {
    removeFiles(dir, re, [](const fs::path&) { return true; });
}

/// A gauge CSV of a run: its first line is the gauge header (or the 15-column one of runs before
/// 2026-12-17, without sxz and syz: the same start). A temporary NAME.csv.tmp.PID counts whatever
/// it holds (a killed run can leave it empty).
bool isGaugeCsv(const fs::path& file) {
    if (std::regex_match(file.filename().string(), kGaugeTemporary)) return true;
    std::ifstream in(file);
    std::string first;
    std::getline(in, first);
    const std::string header = kGaugeHeader;
    return first == header || first == header.substr(0, header.rfind(",sxz,syz"));
}

/// The fragment files of dir's subfolders whose names match `re` (snap_NNNN_fragments of
/// `fragments CASE SNAPSHOT`, snap_NNNN of fragments_history), and the subfolders left empty.
template <class Pred>
void removeFragmentFolders(const fs::path& dir, const std::regex& re, Pred also) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return;
    std::vector<fs::path> sub;
    for (const auto& e : fs::directory_iterator(dir))
        if (e.is_directory() && !e.is_symlink() && std::regex_match(e.path().filename().string(), re) && also(e.path()))
            sub.push_back(e.path());
    for (const auto& d : sub) {
        removeFiles(d, kFragmentFile);
        if (fs::is_empty(d, ec)) fs::remove(d, ec);
    }
}
void removeFragmentFolders(const fs::path& dir, const std::regex& re) {
    removeFragmentFolders(dir, re, [](const fs::path&) { return true; });
}

/// What `blastsph fragments CASE RUN` wrote into `base` (the run's folder, or its snapshots/ when
/// that was named): fragments_history.csv, the snapshots' folders in fragments_history/, and the
/// staging folders a killed analysis left.
void removeFragmentHistory(const fs::path& base) {
    removeFiles(base, std::regex(R"(fragments_history\.csv(\.tmp\.\d+)?)"));
    removeFragmentFolders(base / "fragments_history", kSnapshotFragmentsDir);
    std::error_code ec;
    if (fs::is_directory(base / "fragments_history", ec) && fs::is_empty(base / "fragments_history", ec))
        fs::remove(base / "fragments_history", ec);
    if (!fs::is_directory(base, ec)) return;
    std::vector<fs::path> staged;
    for (const auto& e : fs::directory_iterator(base))
        if (e.is_directory() && !e.is_symlink() && std::regex_match(e.path().filename().string(), kStagedHistoryDir))
            staged.push_back(e.path());
    for (const auto& d : staged) fs::remove_all(d, ec);  // named by the analysis for itself alone
}

}  // namespace

void checkOutputPaths(const fs::path& dir, const CaseSpec& spec) {
    std::error_code ec;
    const auto notA = [&](const fs::path& p, bool wantDirectory) {
        if (!fs::exists(fs::symlink_status(p, ec))) return;
        if (fs::is_directory(p, ec) != wantDirectory)
            throw std::runtime_error(fmt::format("'{}' is {}: the run writes {} there; move it away or give another -o",
                                                 p.string(), wantDirectory ? "not a directory" : "a directory",
                                                 wantDirectory ? "a folder of results" : "a file"));
    };
    // only what this run writes: snapshots/ and checkpoints/ always (a stop writes its state and a
    // checkpoint), profiles/ in 1D, gauges/ with gauges, fragments/ with damaging rock
    notA(dir / "snapshots", true);
    notA(dir / "checkpoints", true);
    if (spec.dim == 1 && spec.output.profiles) notA(dir / "profiles", true);
    if (!spec.gauges.empty()) notA(dir / "gauges", true);
    for (const char* file : {"summary.json", "used_parameters.toml", "snapshots.pvd"}) notA(dir / file, false);
    for (const GaugeSpec& g : spec.gauges) notA(dir / "gauges" / (g.name + ".csv"), false);
    if (hasDamagingRock(spec)) {
        notA(dir / "fragments", true);
        for (const char* file : {"fragments.vtu", "fragments.csv", "fragments.json", "passing.csv", "size_distribution.json"})
            notA(dir / "fragments" / file, false);
    }
    // snap_NNNN.vtu, the stopped, blow-up and max_steps states, and the profiles' .csv (how many
    // snapshots is known only as the run goes): any entry with a run file's name
    for (const char* sub : {"snapshots", "profiles"}) {
        if (!fs::is_directory(dir / sub, ec)) continue;
        for (const auto& e : fs::directory_iterator(dir / sub, ec))
            if (std::regex_match(e.path().filename().string(), kRunFile)) notA(e.path(), false);
    }
}

bool writtenByARun(const fs::path& dir) {
    std::ifstream used(dir / "used_parameters.toml");
    std::string first;
    std::getline(used, first);
    return first.rfind(kUsedParametersHeader, 0) == 0;
}

std::optional<std::string> earlierRunCaseName(const fs::path& dir) {
    if (!writtenByARun(dir)) return std::nullopt;
    try {
        const toml::table t = toml::parse_file((dir / "used_parameters.toml").string());
        if (auto name = t["case"]["name"].value<std::string>()) return *name;
    } catch (const toml::parse_error&) {
    }
    return std::nullopt;  // a run's folder, but which case's cannot be read: not known to be another's
}

bool clearEarlierResults(const fs::path& dir) {
    if (!writtenByARun(dir)) return false;
    // Only files a run writes, by name: a file of the user's in these folders (notes, the case file
    // itself) is kept, and so is every folder that still holds something.
    removeFiles(dir / "snapshots", kRunFile);
    removeFragmentFolders(dir / "snapshots", kSnapshotFragmentsDir);
    removeFiles(dir / "profiles", kRunFile);
    removeFiles(dir / "gauges", kGaugeFile, isGaugeCsv);
    removeFiles(dir / "fragments", kFragmentFile);
    removeFiles(dir / "checkpoints", kCheckpointFile);
    removeFragmentHistory(dir);
    removeFragmentHistory(dir / "snapshots");
    removeFiles(dir, std::regex(R"((snapshots\.pvd|summary\.json))"));
    removeFiles(dir, kRunTemporary);
    std::error_code ec;
    for (const char* sub : {"snapshots", "profiles", "gauges", "fragments", "checkpoints"})
        if (fs::is_directory(dir / sub, ec) && fs::is_empty(dir / sub, ec)) fs::remove(dir / sub, ec);
    return true;
}

bool rewrittenAfterCheckpoint(const std::string& name, int firstRewritten) {
    static const std::regex kNumbered(R"(snap_0*(\d+).*)");
    static const std::regex kTemporary(R"(.*\.tmp\.\d+)");
    std::smatch m;
    if (!std::regex_match(name, m, kNumbered)) return true;  // a stop's or blow-up's state
    if (std::regex_match(name, kTemporary)) return true;     // a killed write's, whatever its number
    const std::string first = std::to_string(firstRewritten);
    const std::string n = m[1].str();  // no leading zeros: compare by length, then digits
    return n.size() != first.size() ? n.size() > first.size() : n >= first;
}

void clearResultsAfterCheckpoint(const fs::path& dir, int firstRewritten, const std::vector<std::string>& gauges) {
    const auto rewritten = [&](const fs::path& p) { return rewrittenAfterCheckpoint(p.filename().string(), firstRewritten); };
    // A gauge the case no longer has (its rows after the checkpoint would stay beside the others'),
    // and every gauge temporary a killed write left (isGaugeCsv counts it, and no gauge has its name)
    const auto notTheCases = [&](const fs::path& p) {
        const std::string name = p.filename().string();
        return isGaugeCsv(p) && std::none_of(gauges.begin(), gauges.end(), [&](const std::string& g) { return name == g + ".csv"; });
    };
    try {
        // the run's summary speaks of results removed here: the continued run writes its own
        removeFiles(dir, std::regex(R"(summary\.json)"));
        removeFiles(dir / "gauges", kGaugeFile, notTheCases);
        removeFiles(dir / "snapshots", kRunFile, rewritten);
        removeFiles(dir / "profiles", kRunFile, rewritten);
        removeFragmentFolders(dir / "snapshots", kSnapshotFragmentsDir, rewritten);
        removeFiles(dir / "fragments", kFragmentFile);
        removeFragmentHistory(dir);
        removeFragmentHistory(dir / "snapshots");
        // what killed writes left in the folder itself (the snapshots' and gauges' are removed above)
        removeFiles(dir, kRunTemporary);
    } catch (const fs::filesystem_error& e) {
        throw std::runtime_error(fmt::format("cannot remove '{}', a result of the run being continued: {}",
                                             e.path1().string(), e.code().message()));
    }
}

// The keys of the outputs' records in a checkpoint.
static const char* const kSnapshotIndexKey = "outputs.snapshot_index";
static const char* const kLastGaugeTimeKey = "outputs.last_gauge_time";
static std::string gaugeParticleKey(const GaugeSpec& g) { return "gauge." + g.name + ".particle"; }
static std::string gaugeRowsKey(const GaugeSpec& g) { return "gauge." + g.name + ".rows"; }
// The gauge's definition (mode, position), which a restart must not change: its rows continue.
static std::string gaugeFollowKey(const GaugeSpec& g) { return "gauge." + g.name + ".follow"; }
static std::string gaugePositionKey(const GaugeSpec& g, int i) { return fmt::format("gauge.{}.position{}", g.name, i); }

template <class List>
static const typename List::value_type::second_type* findRecord(const List& list, const std::string& key) {
    for (const auto& [k, v] : list)
        if (k == key) return &v;
    return nullptr;
}

void checkOutputsState(const CaseSpec& spec, const CheckpointState& s, const std::string& file) {
    for (const char* key : {kSnapshotIndexKey, kLastGaugeTimeKey})
        if (!findRecord(s.numbers, key))
            throw std::runtime_error(fmt::format("{}: the checkpoint lacks '{}' (written for another case?)", file, key));
    for (std::size_t k = 0; k < spec.gauges.size(); ++k) {
        const GaugeSpec& g = spec.gauges[k];
        if (!findRecord(s.numbers, gaugeParticleKey(g)) || !findRecord(s.texts, gaugeRowsKey(g)))
            throw InputError(spec.file.string(), g.line, fmt::format("gauge[{}]", k),
                             fmt::format("the checkpoint {} has no gauge '{}': a restart continues the case's gauges, "
                                         "so the checkpoint's must be the same", file, g.name));
        // Checkpoints before the definition was recorded carry only the followed particle (-1 for a
        // fixed-point gauge), which still tells the mode.
        const double* follow = findRecord(s.numbers, gaugeFollowKey(g));
        const bool followed = follow ? *follow != 0 : *findRecord(s.numbers, gaugeParticleKey(g)) >= 0;
        auto refuse = [&](const std::string& what) {
            throw InputError(spec.file.string(), g.line, fmt::format("gauge[{}]", k),
                             fmt::format("gauge '{}' {} since the checkpoint {}: a restart continues the gauge's "
                                         "record, so its definition must stay the same (rename the gauge to start "
                                         "a new one in a fresh run)", g.name, what, file));
        };
        if (followed != g.follow)
            refuse(fmt::format("changed mode from \"{}\" to \"{}\"", followed ? "material" : "fixed",
                               g.follow ? "material" : "fixed"));
        Vec3 was = g.position;
        for (int i = 0; i < 3; ++i)
            if (const double* xi = findRecord(s.numbers, gaugePositionKey(g, i))) was[i] = *xi;
        if (was != g.position)
            refuse(fmt::format("moved from ({}, {}, {}) to ({}, {}, {})", was[0], was[1], was[2], g.position[0],
                               g.position[1], g.position[2]));
    }
}

template <int D>
void Outputs<D>::exportState(CheckpointState& s) const {
    s.numbers.emplace_back(kSnapshotIndexKey, snapshotIndex_);
    s.numbers.emplace_back(kLastGaugeTimeKey, lastGaugeTime_);
    for (const auto& g : gauges_) {
        s.numbers.emplace_back(gaugeParticleKey(g.spec), static_cast<double>(g.particleId));
        s.numbers.emplace_back(gaugeFollowKey(g.spec), g.spec.follow ? 1.0 : 0.0);
        for (int i = 0; i < 3; ++i) s.numbers.emplace_back(gaugePositionKey(g.spec, i), g.spec.position[i]);
        s.texts.emplace_back(gaugeRowsKey(g.spec), g.rows);
    }
}

template <int D>
void Outputs<D>::importState(const CheckpointState& s, double t) {
    // checkOutputsState has been called on s before anything was written (readRestart)
    auto require = [](const auto* record, const std::string& key) {
        if (!record) throw std::runtime_error("checkpoint lacks '" + key + "'");
        return *record;
    };
    snapshotIndex_ = static_cast<int>(require(findRecord(s.numbers, kSnapshotIndexKey), kSnapshotIndexKey));
    lastGaugeTime_ = require(findRecord(s.numbers, kLastGaugeTimeKey), kLastGaugeTimeKey);
    for (auto& g : gauges_) {
        g.particleId = static_cast<std::int64_t>(require(findRecord(s.numbers, gaugeParticleKey(g.spec)), gaugeParticleKey(g.spec)));
        g.rows = gaugeRowsWithShear(require(findRecord(s.texts, gaugeRowsKey(g.spec)), gaugeRowsKey(g.spec)));
    }
    if (fs::exists(pvd_path())) {
        pvd_.load();
        // by time and by number: a folder of another run of the case can hold other snapshot times
        pvd_.truncateAfter(t, [&](const std::string& file) {
            return rewrittenAfterCheckpoint(fs::path(file).filename().string(), snapshotIndex_);
        });
    }
    flushGauges();
}

template <int D>
void Outputs<D>::flushGauges() const {
    std::vector<AtomicWrite> files;
    files.reserve(gauges_.size());
    for (const auto& g : gauges_)
        files.push_back({dir_ / "gauges" / (g.spec.name + ".csv"), {kGaugeHeader, "\n", g.rows}});
    writeFilesAtomically(files);
}

template class Outputs<1>;
template class Outputs<2>;
template class Outputs<3>;
template std::vector<VtuField> particleFields<1>(const Simulation<1>&);
template std::vector<VtuField> particleFields<2>(const Simulation<2>&);
template std::vector<VtuField> particleFields<3>(const Simulation<3>&);

}  // namespace blastsph
