#include "analysis/FragmentRun.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <memory>
#include <unistd.h>

#include "analysis/Fragments.hpp"
#include "analysis/SizeDistribution.hpp"
#include "io/AtomicFile.hpp"
#include "io/DirectoryLock.hpp"
#include "io/Vtu.hpp"
#include "io/VtuReader.hpp"
#include "sim/Outputs.hpp"
#include "sim/Setup.hpp"
#include "sim/SetupReport.hpp"

namespace blastsph {

/// Fewer fragments than this: the size statistics are flagged as indicative.
constexpr std::size_t kFewFragments = 10;

template <int D>
std::string writeFragmentAnalysis(const Particles<D>& P, const CaseSpec& spec, const std::vector<BlastHole>& holes,
                                  const std::filesystem::path& dir, double damageThreshold, double time,
                                  FragmentReport* out) {
    std::vector<int> solids;
    for (std::size_t k = 0; k < spec.materials.size(); ++k)
        if (spec.materials[k].isSolid()) solids.push_back(static_cast<int>(k));
    FragmentOptions opt;
    opt.damageThreshold = damageThreshold;
    opt.holes = holes;
    opt.time = time;
    FragmentReport report = findFragments<D>(P, solids, opt);
    std::filesystem::create_directories(dir);
    writeFragmentReport(dir, report);
    {   // per-particle fragment ids with damage, for maps (tools/plot.py fragments) and ParaView
        std::vector<std::array<double, 3>> pts(P.size());
        for (std::size_t a = 0; a < P.size(); ++a) {
            const Vec3 x = embed<D>(P.x[a]);
            pts[a] = {x[0], x[1], x[2]};
        }
        VtuField damage{"damage", 1, P.damage}, material{"material", 1, std::vector<double>(P.material.begin(), P.material.end())};
        writeVtu(dir / "fragments.vtu", pts, {fragmentVtuField(report), damage, material}, time);
    }
    std::string s = fmt::format("fragments: {} (damage < {}), intact mass {:.4g} of {:.4g}\n", report.fragments.size(),
                                damageThreshold, report.intactMass, report.solidMass);
    for (std::size_t k = 0; k < report.holes.size(); ++k) {
        const auto& h = report.holes[k];
        const bool cylinder = !h.axis.isZero(0.0);
        if (!h.fired)
            s += std::isfinite(h.firesAt)
                     ? fmt::format("hole {} fires at {:.4g} us, after this state: what follows is other charges' doing\n",
                                   k, h.firesAt * 1e6)
                     : fmt::format("hole {} is never lit (no detonator in its charge): what follows is other charges' "
                                   "doing\n", k);
        s += fmt::format("hole {}{}: wall {:.2f} mm, crushed radius {:.2f} mm{}, ", k,
                         cylinder ? fmt::format(" (cylindrical, axis ({:.3g}, {:.3g}, {:.3g}), {:.1f} mm long)", h.axis[0],
                                                h.axis[1], h.axis[2], 2e3 * h.halfLength)
                                  : "",
                         h.holeRadius * 1e3, h.crushedRadius * 1e3,
                         h.crushedToEdge ? " (crushed out to the farthest rock: the block bounds it)" : "");
        if (h.measuredParticles == 0 && cylinder && h.halfLength <= h.spacing)
            s += fmt::format("no rock measured (the rock beside a cylinder is measured a spacing, {:.2f} mm, in from "
                             "its ends, and the charge is only {:.2f} mm long)\n", h.spacing * 1e3, 2e3 * h.halfLength);
        else if (h.measuredParticles == 0) s += "no rock measured (none nearer to it than to another hole)\n";
        else if (report.dim == 1) s += "no cracks (1D)\n";
        else if (report.dim == 3 && !cylinder) s += "no crack count (compact 3D hole)\n";
        else if (!h.cracksTraced) s += "no cracks traced (no rock in its mid-plane)\n";
        else
            s += fmt::format("{} radial cracks{} (longest {:.1f} mm; {} reach a free face)\n", h.crackCount,
                             cylinder ? " in its mid-plane" : "", h.maxCrackLength * 1e3, h.cracksToFace);
        if (h.ppvFitted)
            s += fmt::format("  peak particle velocity {:.3g} m/s at {:.1f} mm; from {:.1f} to {:.1f} mm PPV = {:.3g} m/s "
                             "(d / 1 m)^-{:.3g} ({} rings)\n", h.ppvMedian.front(), h.ppvDistance.front() * 1e3,
                             h.ppvFitFrom * 1e3, h.ppvFitTo * 1e3, h.ppvCoefficient, h.ppvExponent, h.ppvRings);
        if (!h.profile.empty()) {
            std::vector<std::string> crushed, cracks;
            for (const PlaneProfile& p : h.profile) {
                crushed.push_back(p.rockParticles > 0 ? fmt::format("{:.1f}", p.crushedRadius * 1e3) : "-");
                cracks.push_back(p.rockParticles > 0 ? std::to_string(p.crackCount) : "-");
            }
            const bool horizontal = std::abs(h.axis.z()) <= BlastHole::kHorizontal;
            s += fmt::format("  along its axis, {} ({} planes {:.1f} mm apart): crushed radius {} mm; "
                             "radial cracks {}\n", horizontal ? "from its end at -axis" : "bottom to top", h.profile.size(),
                             h.profile.size() > 1 ? (h.profile[1].along - h.profile[0].along) * 1e3 : 0.0,
                             fmt::join(crushed, " / "), fmt::join(cracks, " / "));
        }
    }
    // What the resolution limits: one-particle fragments are the lattice, not the rock; a fit to a
    // handful of sizes says little.
    long singles = 0;
    for (const Fragment& f : report.fragments) singles += f.particles == 1;
    if (singles > 0)
        s += fmt::format("{} of the {} fragments are single particles: sizes near the particle spacing are set by the "
                         "resolution\n", singles, report.fragments.size());
    if (report.fragments.size() >= 2 && report.fragments.size() < kFewFragments)
        s += fmt::format("only {} fragments: the percentiles and fits below are indicative\n", report.fragments.size());
    if (report.fragments.size() < 2) {
        // no distribution: an earlier analysis's in the same folder must not stand for this one
        for (const char* stale : {"passing.csv", "size_distribution.json"}) std::filesystem::remove(dir / stale);
    } else {
        const SizeDistribution sd = sizeDistribution(report);
        writeFileAtomically(dir / "passing.csv", passingCurveCsv(sd));
        writeFileAtomically(dir / "size_distribution.json", sizeDistributionJson(sd).str() + "\n");
        s += fmt::format("sizes (equivalent diameter): x20 {:.3g} mm, x50 {:.3g} mm, x80 {:.3g} mm\n", sd.x20 * 1e3,
                         sd.x50 * 1e3, sd.x80 * 1e3);
        // a fit needs more sizes than parameters, and a refinement that ends in a minimum
        const auto noFit = [&](const char* name, std::size_t parameters) {
            return fmt::format("{}: no fit ({})\n", name, sd.size.size() <= parameters
                                                              ? fmt::format("{} distinct sizes, too few", sd.size.size())
                                                              : std::string("no least-squares minimum found"));
        };
        if (sd.rosinRammler.ok)
            s += fmt::format("Rosin-Rammler: x50 {:.3g} mm, n {:.3g}, R^2 {:.4f}\n", sd.rosinRammler.x50 * 1e3,
                             sd.rosinRammler.n, sd.rosinRammler.r2);
        else
            s += noFit("Rosin-Rammler", 2);
        if (!sd.swebrec.ok)
            s += noFit("Swebrec", 3);
        else if (!sd.swebrec.bounded)
            s += fmt::format("Swebrec: no bounded fit (xmax runs away to {:.3g} mm: the sizes show no maximum below the "
                             "largest fragment)\n", sd.swebrec.xmax * 1e3);
        else if (sd.swebrec.ok)
            s += fmt::format("Swebrec: x50 {:.3g} mm, xmax {:.3g} mm, b {:.3g}, R^2 {:.4f}\n", sd.swebrec.x50 * 1e3,
                             sd.swebrec.xmax * 1e3, sd.swebrec.b, sd.swebrec.r2);
    }
    if (out) *out = std::move(report);
    return s;
}

/// The snapshot must be one of the case's (`initial`: its particles as set up): the same particles
/// (by count, id and material) in its dimension. Each particle's body (cut by open joints) and
/// lattice spacing come from the initial lattice, as snapshots do not store them.
template <int D>
static Particles<D> fromSnapshot(const VtuData& v, const Particles<D>& initial) {
    const std::size_t n = v.numPoints();
    if (n != initial.size())
        throw std::runtime_error(fmt::format("the snapshot has {} particles, the case {}: not a snapshot of this case", n,
                                             initial.size()));
    Particles<D> P;
    P.resize(n);
    // A field of the snapshot with the components a particle needs (1, or 3 for the velocity).
    auto field = [&](const char* name, int components) -> const std::vector<double>& {
        auto it = v.fields.find(name);
        if (it == v.fields.end()) throw std::runtime_error(std::string("the snapshot lacks field ") + name);
        const auto c = v.components.find(name);
        const int given = c == v.components.end() ? 1 : c->second;
        if (given != components || it->second.size() != n * static_cast<std::size_t>(components))
            throw std::runtime_error(fmt::format("field {} has {} components and {} values, not {} and {} ({} particles)",
                                                 name, given, it->second.size(), components, n * components, n));
        return it->second;
    };
    const auto &id = field("id", 1), &mat = field("material", 1), &mass = field("mass", 1), &rho = field("density", 1),
               &h = field("smoothing_length", 1), &dmg = field("damage", 1), &vel = field("velocity", 3);
    // peak_speed: written since 2026-12-20; without it the analysis reports no PPV
    const std::vector<double>* peak = v.fields.count("peak_speed") ? &field("peak_speed", 1) : nullptr;
    if (!peak) P.peakSpeed.clear();
    for (std::size_t a = 0; a < n; ++a) {
        P.id[a] = static_cast<std::int64_t>(id[a]);
        P.material[a] = static_cast<int>(mat[a]);
        if (!(id[a] >= 0 && id[a] < static_cast<double>(n)) || P.material[a] != initial.material[static_cast<std::size_t>(P.id[a])])
            throw std::runtime_error(fmt::format("particle {} of the snapshot (id {}, material {}) is not one of the case's: "
                                                 "not a snapshot of this case", a, id[a], mat[a]));
        for (int k = 0; k < 3; ++k)
            if (k >= D && (v.points[3 * a + k] != 0 || vel[3 * a + k] != 0))
                throw std::runtime_error(fmt::format("the snapshot is not {}D, as the case is (particle {} has a coordinate {})",
                                                     D, a, "xyz"[k]));
        for (int k = 0; k < D; ++k) {
            P.x[a][k] = v.points[3 * a + k];
            P.v[a][k] = vel[3 * a + k];
        }
        P.mass[a] = mass[a];
        P.rho[a] = rho[a];
        P.h[a] = h[a];
        P.damage[a] = dmg[a];
        if (peak) P.peakSpeed[a] = (*peak)[a];
        // A blow-up's last state may hold NaN or infinite values: the analysis's grids and radii
        // need finite positions and volumes (an infinite one made it loop for ever).
        const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
        std::string bad;
        for (const auto& [wrong, field] :
             {std::pair{!P.x[a].allFinite(), "a non-finite position"}, {!positive(mass[a]), "a non-positive or non-finite mass"},
              {!positive(rho[a]), "a non-positive or non-finite density"},
              {!positive(h[a]), "a non-positive or non-finite smoothing length"}, {!std::isfinite(dmg[a]), "a non-finite damage"},
              {peak && !std::isfinite((*peak)[a]), "a non-finite peak speed"}})
            if (wrong) bad += (bad.empty() ? "" : ", ") + std::string(field);
        if (!bad.empty())
            throw std::runtime_error(fmt::format("particle {} (id {}) has {} (the last state of a blow-up?): the fragment "
                                                 "analysis needs a sound state", a, id[a], bad));
    }
    for (std::size_t a = 0; a < n; ++a) {
        P.body[a] = initial.body[static_cast<std::size_t>(P.id[a])];
        P.spacing[a] = initial.spacing[static_cast<std::size_t>(P.id[a])];
    }
    return P;
}

/// The case's particles as set up and its holes: what every snapshot of a run is read against.
template <int D>
struct CaseLattice {
    explicit CaseLattice(const CaseSpec& spec) : initial(setupParticles<D>(spec)), holes(chargeHoles<D>(spec, initial)) {}
    Particles<D> initial;
    std::vector<BlastHole> holes;
};

/// The snapshot's particles, analysed into `dir`. An error in the snapshot names it; one of the
/// output folder (writing the results) names that folder only.
template <int D>
static std::string analyseSnapshot(const CaseSpec& spec, const CaseLattice<D>& lattice, const std::filesystem::path& vtu,
                                   const std::filesystem::path& dir, double thr, FragmentReport* report = nullptr,
                                   double* time = nullptr) {
    const VtuData v = readVtu(vtu);
    Particles<D> P;
    try {
        P = fromSnapshot<D>(v, lattice.initial);
    } catch (const InputError&) {
        throw;
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(vtu.string() + ": " + e.what());
    }
    if (time) *time = v.time;
    return fmt::format("snapshot at t = {:.6g} s\n", v.time) +
           writeFragmentAnalysis<D>(P, spec, lattice.holes, dir, thr, v.time, report);
}

/// The checks every analysis of a case makes before reading anything: rock, and an output folder
/// that is one (or does not exist yet).
static void checkAnalysis(const CaseSpec& spec, const std::filesystem::path& dir) {
    if (std::none_of(spec.materials.begin(), spec.materials.end(), [](const Material& m) { return m.isSolid(); }))
        throw InputError(spec.file.string(), 0, "material", "the case has no rock: there are no fragments to find");
    std::error_code ec;
    if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
        throw std::runtime_error(dir.string() + ": exists and is not a directory (the output folder, -o)");
}

/// The analysis writes into `dir`, often a run's folder or a folder inside one (a snapshot's
/// snap_NNNN_fragments/, the run's fragments/): while a run writes there (or another analysis),
/// it is refused, as a second run would be (io/DirectoryLock.hpp). So it locks every run's folder
/// above `dir` (one with a lock file that a run wrote: this also keeps a run from starting there
/// and clearing it while the analysis writes; a plain folder that an analysis once locked is not
/// one, or every analysis below it would take its lock), and `dir` itself where it exists and
/// either no folder above it was locked or it has a lock file of its own.
static std::vector<std::unique_ptr<DirectoryLock>> lockOutputFolder(const std::filesystem::path& dir) {
    namespace fs = std::filesystem;
    std::vector<std::unique_ptr<DirectoryLock>> locks;
    std::error_code ec;
    fs::path above = fs::weakly_canonical(fs::absolute(dir, ec), ec);
    while (!ec && above.has_relative_path()) {
        above = above.parent_path();
        std::error_code missing;  // a folder without a lock file sets it
        if (fs::is_regular_file(above / DirectoryLock::kFileName, missing) && writtenByARun(above))
            locks.push_back(std::make_unique<DirectoryLock>(above));
    }
    if (fs::is_directory(dir, ec) && (locks.empty() || fs::is_regular_file(dir / DirectoryLock::kFileName, ec)))
        locks.push_back(std::make_unique<DirectoryLock>(dir));
    return locks;
}

std::string fragmentsFromSnapshot(const CaseSpec& spec, const std::filesystem::path& vtu, const std::filesystem::path& dir,
                                  double thr) {
    checkAnalysis(spec, dir);
    const auto lock = lockOutputFolder(dir);
    switch (spec.dim) {
        case 1: return analyseSnapshot<1>(spec, CaseLattice<1>(spec), vtu, dir, thr);
        case 2: return analyseSnapshot<2>(spec, CaseLattice<2>(spec), vtu, dir, thr);
        default: return analyseSnapshot<3>(spec, CaseLattice<3>(spec), vtu, dir, thr);
    }
}

std::vector<std::filesystem::path> runSnapshots(const std::filesystem::path& folder) {
    std::error_code ec;
    std::filesystem::path snaps = folder;
    if (std::filesystem::is_directory(folder / "snapshots", ec)) snaps = folder / "snapshots";
    if (!std::filesystem::is_directory(snaps, ec))
        throw std::runtime_error(folder.string() + ": not a folder (a run's folder, or its snapshots/)");
    std::vector<std::filesystem::path> list;
    for (const auto& entry : std::filesystem::directory_iterator(snaps, ec)) {
        const std::string name = entry.path().filename().string();
        if (entry.is_regular_file() && name.rfind("snap_", 0) == 0 && entry.path().extension() == ".vtu")
            list.push_back(entry.path());
    }
    if (list.empty())
        throw std::runtime_error(snaps.string() + ": holds no snapshot (snap_*.vtu): was the run written with vtu = false?");
    std::sort(list.begin(), list.end());
    return list;
}

template <int D>
static std::string history(const CaseSpec& spec, const std::vector<std::filesystem::path>& snaps,
                           const std::filesystem::path& dir, double thr) {
    const CaseLattice<D> lattice(spec);
    std::string csv = "time,snapshot,hole,hole_radius,crushed_radius,crushed_to_edge,crack_count,cracks_to_free_face,"
                      "max_crack_length,fragments,intact_mass_fraction,ppv_coefficient,ppv_exponent,fired\n";
    std::string table = fmt::format("{:>12}  {:>4}  {:>9}  {:>12}  {:>6}  {:>7}  {:>12}  {:>9}\n", "t (us)", "hole",
                                    "wall (mm)", "crushed (mm)", "cracks", "to face", "longest (mm)", "fragments");
    // Every snapshot's files go to a staging folder that replaces fragments_history/ only once all
    // are analysed: a bad snapshot stops the analysis with the earlier history intact, and no
    // mixture of the two is left.
    namespace fs = std::filesystem;
    std::error_code ec;
    const bool dirExisted = fs::exists(dir, ec);
    const fs::path final = dir / "fragments_history";
    const fs::path stage = dir / fmt::format(".fragments_history.tmp.{}", ::getpid());
    const fs::path old = dir / fmt::format(".fragments_history.old.{}", ::getpid());
    fs::remove_all(stage, ec);
    struct Cleanup {  // on failure: no staging folder left, nor an output folder made for it
        const fs::path &stage, &dir;
        bool dirExisted, done = false;
        ~Cleanup() {
            std::error_code e;
            if (done) return;
            fs::remove_all(stage, e);
            if (!dirExisted && fs::is_empty(dir, e)) fs::remove(dir, e);
        }
    } cleanup{stage, dir, dirExisted};
    for (const std::filesystem::path& vtu : snaps) {
        FragmentReport r;
        double t = 0.0;
        analyseSnapshot<D>(spec, lattice, vtu, stage / vtu.stem(), thr, &r, &t);
        const double intact = r.solidMass > 0.0 ? r.intactMass / r.solidMass : 0.0;
        if (r.holes.empty()) {  // no charge: the fragments alone
            csv += fmt::format("{},{},,,,,,,,{},{},,,\n", t, vtu.filename().string(), r.fragments.size(), intact);
            table += fmt::format("{:>12.4g}  {:>4}  {:>9}  {:>12}  {:>6}  {:>7}  {:>12}  {:>9}\n", t * 1e6, "-", "", "", "",
                                 "", "", r.fragments.size());
        }
        for (std::size_t k = 0; k < r.holes.size(); ++k) {
            const HoleReport& h = r.holes[k];
            csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, vtu.filename().string(), k, h.holeRadius,
                               h.crushedRadius, h.crushedToEdge ? 1 : 0, h.crackCount, h.cracksToFace,
                               h.maxCrackLength, r.fragments.size(), intact,
                               h.ppvFitted ? fmt::format("{}", h.ppvCoefficient) : "",
                               h.ppvFitted ? fmt::format("{}", h.ppvExponent) : "", h.fired ? 1 : 0);
            table += fmt::format("{:>12.4g}  {:>4}  {:>9.2f}  {:>11.2f}{}  {:>6}  {:>7}  {:>12.1f}  {:>9}\n", t * 1e6,
                                 fmt::format("{}{}", k, h.fired ? "" : "*"),
                                 h.holeRadius * 1e3, h.crushedRadius * 1e3, h.crushedToEdge ? "+" : " ",
                                 h.cracksTraced ? std::to_string(h.crackCount) : "-",
                                 h.cracksTraced ? std::to_string(h.cracksToFace) : "-", h.maxCrackLength * 1e3,
                                 r.fragments.size());
        }
    }
    fs::remove_all(old, ec);
    const bool hadHistory = fs::exists(final, ec);
    if (hadHistory) fs::rename(final, old);
    try {
        fs::rename(stage, final);
    } catch (...) {
        if (hadHistory) fs::rename(old, final, ec);  // the earlier history back in its place
        throw;
    }
    cleanup.done = true;
    writeFileAtomically(dir / "fragments_history.csv", csv);
    fs::remove_all(old, ec);
    return table + "(+: crushed out to the farthest rock, the block bounds it; -: no cracks traced, or no charge; "
                   "*: the charge has not fired yet, its rock's damage is other charges' doing)\n";
}

std::string fragmentHistory(const CaseSpec& spec, const std::filesystem::path& run, const std::filesystem::path& dir,
                            double thr) {
    checkAnalysis(spec, dir);
    const auto lock = lockOutputFolder(dir);
    const std::vector<std::filesystem::path> snaps = runSnapshots(run);
    switch (spec.dim) {
        case 1: return history<1>(spec, snaps, dir, thr);
        case 2: return history<2>(spec, snaps, dir, thr);
        default: return history<3>(spec, snaps, dir, thr);
    }
}

template std::string writeFragmentAnalysis<1>(const Particles<1>&, const CaseSpec&, const std::vector<BlastHole>&,
                                                 const std::filesystem::path&, double, double, FragmentReport*);
template std::string writeFragmentAnalysis<2>(const Particles<2>&, const CaseSpec&, const std::vector<BlastHole>&,
                                                 const std::filesystem::path&, double, double, FragmentReport*);
template std::string writeFragmentAnalysis<3>(const Particles<3>&, const CaseSpec&, const std::vector<BlastHole>&,
                                                 const std::filesystem::path&, double, double, FragmentReport*);

}  // namespace blastsph
