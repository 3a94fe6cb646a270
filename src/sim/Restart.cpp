// Checkpoint bookkeeping of a run and the checks of a restart (see Restart.hpp).
#include "sim/Restart.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace blastsph {

namespace fs = std::filesystem;

namespace {

/// Each material's parameters as used (its table of used_parameters.toml, without the name and
/// the source, which may change harmlessly), for the checkpoint: a restart must find them unchanged.
std::vector<std::string> materialParameters(const CaseSpec& spec) {
    std::vector<std::string> out;
    if (const auto* materials = spec.used["material"].as_array())
        for (const auto& node : *materials)
            if (const auto* table = node.as_table()) {
                toml::table copy = *table;
                copy.erase("name");
                copy.erase("source");
                std::ostringstream text;
                text << toml::toml_formatter(copy);
                out.push_back(text.str());
            }
    return out;
}

/// The materials of the checkpoint (when it records them: checkpoints before 2026-12-17 do not)
/// against the case's.
void checkMaterials(const CaseSpec& spec, const CheckpointState& s, const std::string& file) {
    const std::vector<std::string> m = materialParameters(spec);
    for (std::size_t k = 0; k < m.size(); ++k)
        for (const auto& [key, text] : s.texts)
            if (key == fmt::format("case.material.{}", k) && text != m[k])
                throw std::runtime_error(fmt::format("{}: material {} ('{}') has other parameters in the case than in the "
                                                     "checkpoint: a restart continues the same materials",
                                                     file, k, spec.materials[k].name));
}

}  // namespace

fs::path checkpointPath(const fs::path& dir, long step) { return dir / fmt::format("checkpoint_{:010d}.bsph", step); }

/// The step of a file named as checkpointPath names it (checkpoint_<10 digits>.bsph), else -1.
static long checkpointStep(const fs::path& file) {
    const std::string name = file.filename().string();
    if (name.size() == 26 && name.rfind("checkpoint_", 0) == 0 && file.extension() == ".bsph" &&
        std::all_of(name.begin() + 11, name.begin() + 21, [](char ch) { return ch >= '0' && ch <= '9'; }))
        return std::stol(name.substr(11, 10));
    return -1;
}

void pruneCheckpoints(const fs::path& dir, long step) {
    // Only names of this pattern, and only steps before the one just written: a checkpoint of a
    // later step is left for the run to reach (and overwrite) or for its user.
    std::vector<long> before;
    for (const auto& e : fs::directory_iterator(dir)) {
        const long k = checkpointStep(e.path());
        if (k >= 0 && k < step) before.push_back(k);
    }
    std::sort(before.begin(), before.end());
    for (std::size_t i = 0; i + 1 < before.size(); ++i) fs::remove(checkpointPath(dir, before[i]));
}

int removeCheckpointsAfter(const fs::path& dir, long step) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return 0;
    static const std::regex kTemporary(R"(checkpoint_\d+\.bsph\.tmp\.\d+)");  // a killed write's
    std::vector<fs::path> doomed;
    int later = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file(ec)) continue;
        const bool after = checkpointStep(e.path()) > step;
        later += after;
        if (after || std::regex_match(e.path().filename().string(), kTemporary)) doomed.push_back(e.path());
    }
    for (const fs::path& f : doomed) fs::remove(f);
    return later;
}

void exportCounters(const RunCounters& c, CheckpointState& s) {
    s.numbers.emplace_back("run.particle_steps", c.particleSteps);
    s.numbers.emplace_back("run.pair_steps", c.pairSteps);
    const double v[] = {c.start.mass, c.start.momentum[0], c.start.momentum[1], c.start.momentum[2],
                        c.start.momentumScale, c.start.kinetic, c.start.internal};
    for (int k = 0; k < 7; ++k) s.numbers.emplace_back(fmt::format("run.start.{}", k), v[k]);
}

/// The counters exportCounters wrote (a checkpoint before 2026-12-17 also holds a "run.next",
/// no longer read).
static void importCounters(RunCounters& c, const CheckpointState& s) {
    auto get = [&](const std::string& key) {
        for (const auto& [k, v] : s.numbers)
            if (k == key) return v;
        throw std::runtime_error("checkpoint lacks '" + key + "'");
    };
    c.particleSteps = get("run.particle_steps");
    c.pairSteps = get("run.pair_steps");
    double v[7];
    for (int k = 0; k < 7; ++k) v[k] = get(fmt::format("run.start.{}", k));
    c.start.mass = v[0];
    c.start.momentum = Vec3(v[1], v[2], v[3]);
    c.start.momentumScale = v[4];
    c.start.kinetic = v[5];
    c.start.internal = v[6];
}

void exportCaseParameters(const CaseSpec& spec, CheckpointState& s) {
    const std::vector<std::string> m = materialParameters(spec);
    for (std::size_t k = 0; k < m.size(); ++k) s.texts.emplace_back(fmt::format("case.material.{}", k), m[k]);
    std::ostringstream numerics;
    if (const auto* t = spec.used["numerics"].as_table()) numerics << toml::toml_formatter(*t);
    s.texts.emplace_back("case.numerics", numerics.str());
}

std::vector<std::string> numericsChanges(const CaseSpec& spec, const CheckpointState& s) {
    std::vector<std::string> out;
    const toml::table* now = spec.used["numerics"].as_table();
    for (const auto& [key, text] : s.texts) {
        if (key != "case.numerics" || !now) continue;
        toml::table then;
        try {
            then = toml::parse(text);
        } catch (const toml::parse_error&) {
            return {"(the checkpoint's record of them is unreadable)"};
        }
        auto show = [](const toml::node* n) {
            if (!n) return std::string("unset");
            if (const auto* x = n->as_floating_point()) return fmt::format("{}", x->get());  // shortest form
            std::ostringstream o;
            n->visit([&](const auto& v) { o << toml::toml_formatter(v); });
            return o.str();
        };
        for (const auto& [k, v] : *now) {
            if (k.str() == "max_steps") continue;  // a limit on the run, not part of its solution
            const toml::node* old = then.get(k);
            if (!old || show(old) != show(&v))
                out.push_back(fmt::format("{} = {} (checkpoint: {})", k.str(), show(&v), show(old)));
        }
    }
    return out;
}

template <int D>
RestartState<D> readRestart(const fs::path& file, const Particles<D>& set, const CaseSpec& spec) {
    const double endTime = spec.endTime;
    const std::string name = file.string();
    if (checkpointDimension(file) != D) throw std::runtime_error(name + ": checkpoint of another dimension than the case");
    RestartState<D> r;
    readCheckpoint<D>(file, r.particles, r.flaws, r.state);
    const Particles<D>& P = r.particles;
    if (P.size() != set.size())
        throw std::runtime_error(fmt::format("{}: checkpoint has {} particles, the case {}", name, P.size(), set.size()));
    std::vector<std::size_t> slot(set.size(), set.size());
    for (std::size_t b = 0; b < set.size(); ++b)
        if (set.id[b] >= 0 && static_cast<std::size_t>(set.id[b]) < set.size()) slot[static_cast<std::size_t>(set.id[b])] = b;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const std::int64_t id = P.id[a];
        const std::size_t b = id >= 0 && static_cast<std::size_t>(id) < set.size() ? slot[static_cast<std::size_t>(id)] : set.size();
        const auto same = [](double x, double y) { return x == y || (std::isinf(x) && std::isinf(y)); };
        // The first property that differs, with both values and what in the case sets it.
        std::string what;
        if (b == set.size()) what = "the case has no particle of that id";
        else if (P.material[a] != set.material[b])
            what = fmt::format("its material: number {} in the checkpoint, {} ('{}') in the case (regions or materials)",
                               P.material[a], set.material[b], spec.materials[set.material[b]].name);
        else if (!same(P.mass[a], set.mass[b]))
            what = fmt::format("its mass: {} kg in the checkpoint, {} in the case (a region's spacing or density)", P.mass[a], set.mass[b]);
        else if (!same(P.h0[a], set.h0[b]))
            what = fmt::format("its initial smoothing length: {} m in the checkpoint, {} in the case (h_factor or spacing)", P.h0[a], set.h0[b]);
        else if (!same(P.burnTime[a], set.burnTime[b]))
            what = fmt::format("its burn time: {} s in the checkpoint, {} in the case (a detonator's position or time, "
                               "the explosive's D_CJ, or, for a charge of several explosives, a checkpoint written "
                               "before 2026-12-25, when its decks were lit in straight lines)", P.burnTime[a], set.burnTime[b]);
        else if (!same(P.burnInterval[a], set.burnInterval[b]))
            what = fmt::format("its burn interval: {} s in the checkpoint, {} in the case ([burn] n_b or reaction_zone)",
                               P.burnInterval[a], set.burnInterval[b]);
        else if (P.flawStrength[a] != set.flawStrength[b])
            what = fmt::format("its flaw strength: {} in the checkpoint, {} in the case (a joint's strength)", P.flawStrength[a], set.flawStrength[b]);
        else if (P.body[a] != set.body[b])
            what = fmt::format("its body: {} in the checkpoint, {} in the case (the open joints)", P.body[a], set.body[b]);
        if (!what.empty())
            throw std::runtime_error(fmt::format("{}: particle {} of the checkpoint differs from the case's, {}: the checkpoint is "
                                                 "not of this case, or the case has changed since",
                                                 name, id, what));
    }
    checkMaterials(spec, r.state, name);
    // Every record the run and its outputs continue from, before anything is written.
    try {
        importCounters(r.counters, r.state);
    } catch (const std::runtime_error& e) {
        throw std::runtime_error(name + ": " + e.what());
    }
    checkOutputsState(spec, r.state, name);
    if (r.state.time > endTime * (1 + kTimeRounding))
        throw std::runtime_error(fmt::format("{}: checkpoint at t = {} s lies past the case's end_time ({} s)", name,
                                             r.state.time, endTime));  // every digit: they may differ in the 10th
    return r;
}

template RestartState<1> readRestart<1>(const fs::path&, const Particles<1>&, const CaseSpec&);
template RestartState<2> readRestart<2>(const fs::path&, const Particles<2>&, const CaseSpec&);
template RestartState<3> readRestart<3>(const fs::path&, const Particles<3>&, const CaseSpec&);

}  // namespace blastsph
