// Tests of the ParaView writers (io/Vtu), their reader (io/VtuReader) and atomic file output (io/AtomicFile).
// The .vtu files are checked with an independent reader (Python meshio, VTK XML file formats)
// that compares every value read with the values written, bit for bit.
#include "io/AtomicFile.hpp"
#include "io/Vtu.hpp"
#include "io/VtuReader.hpp"
#include "sim/Outputs.hpp"
#include "sim/Setup.hpp"
#include "sim/Simulation.hpp"
#include "GasColumn.hpp"
#include "PaperRock.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace blastsph;

namespace {

constexpr const char* kPython = "/usr/bin/python3";

class VtuTest : public ::testing::Test {
protected:
    void SetUp() override {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::temp_directory_path() /
               fmt::format("blastsph_test_vtu_{}_{}", ::getpid(), info->name());
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void writeText(const fs::path& p, const std::string& s) { std::ofstream(p, std::ios::binary) << s; }

bool haveMeshio() {
    return std::system(fmt::format("{} -c 'import meshio' >/dev/null 2>&1", kPython).c_str()) == 0;
}

// JSON list of doubles in shortest round-trip form (Python's float() reads them back exactly).
std::string jsonList(const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += fmt::format("{}{}", i ? "," : "", v[i]);
    return s + "]";
}

bool noTemporaries(const fs::path& dir) {
    for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename().string().find(".tmp.") != std::string::npos) return false;
    return true;
}

// Reads <vtu> with meshio and compares it with <json>: exits 0 only if everything matches exactly.
constexpr const char* kCheckVtu = R"PY(
import json, sys
import numpy as np
import meshio
vtu, ref = sys.argv[1], json.load(open(sys.argv[2]))
m = meshio.read(vtu)
n = len(ref["points"]) // 3
errors = []
if not np.array_equal(m.points.reshape(-1), np.array(ref["points"])):
    errors.append(f"points differ: {m.points.tolist()}")
if len(m.cells) != 1 or m.cells[0].type != "vertex" or \
   not np.array_equal(m.cells[0].data.reshape(-1), np.arange(n)):
    errors.append(f"cells differ: {m.cells}")
if set(m.point_data) != set(ref["fields"]):
    errors.append(f"point data names {sorted(m.point_data)} != {sorted(ref['fields'])}")
for name, f in ref["fields"].items():
    a = m.point_data.get(name)
    if a is None:
        continue
    if a.dtype != np.float64 or a.shape[0] != n or a.size != n * f["components"] or \
       (a.ndim == 2 and a.shape[1] != f["components"]):
        errors.append(f"{name}: dtype {a.dtype} shape {a.shape}")
    elif not np.array_equal(a.reshape(-1), np.array(f["data"])):
        errors.append(f"{name} differs: {a.tolist()} != {f['data']}")
tv = m.field_data.get("TimeValue")
if tv is None or tv.size != 1 or float(tv.reshape(-1)[0]) != ref["time"]:
    errors.append(f"TimeValue {tv} != {ref['time']}")
for e in errors:
    print("MISMATCH:", e)
sys.exit(1 if errors else 0)
)PY";

// Parses a .pvd with Python's XML parser and prints "timestep file" lines.
constexpr const char* kDumpPvd = R"PY(
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
assert root.tag == "VTKFile" and root.get("type") == "Collection"
with open(sys.argv[2], "w") as out:
    for ds in root.find("Collection").findall("DataSet"):
        out.write(f"{float(ds.get('timestep'))!r} {ds.get('file')}\n")
)PY";

}  // namespace

TEST_F(VtuTest, MeshioReadsBackExactValues) {
    if (!haveMeshio()) GTEST_SKIP() << kPython << " with meshio is not available";

    const int n = 5;
    std::vector<std::array<double, 3>> points;
    VtuField rho{"density", 1, {}}, vel{"velocity", 3, {}}, sig{"stress", 9, {}};
    for (int i = 0; i < n; ++i) {
        points.push_back({0.1 * i, std::sin(1.0 + i) * 1e-3, i % 2 ? -1.0 / 3.0 : 1e300});
        rho.data.push_back(1630.0 + std::exp(0.37 * i));
        for (int c = 0; c < 3; ++c) vel.data.push_back(c == 2 ? 0.0 : std::cos(i + 0.5 * c) * 7e3);
        for (int c = 0; c < 9; ++c) sig.data.push_back((c - 4) * 1.1e9 / (i + 1) + 1e-310 * c);
    }
    const double time = 1.0 / 7.0 * 1e-5;
    const fs::path vtu = dir_ / "out_0001.vtu";
    writeVtu(vtu, points, {rho, vel, sig}, time);

    std::vector<double> flat;
    for (const auto& p : points) flat.insert(flat.end(), p.begin(), p.end());
    std::string json = fmt::format("{{\"time\": {}, \"points\": {}, \"fields\": {{", time, jsonList(flat));
    bool first = true;
    for (const VtuField* f : {&rho, &vel, &sig}) {
        json += fmt::format("{}\"{}\": {{\"components\": {}, \"data\": {}}}", first ? "" : ", ",
                            f->name, f->components, jsonList(f->data));
        first = false;
    }
    json += "}}";
    writeText(dir_ / "expected.json", json);
    writeText(dir_ / "check.py", kCheckVtu);

    const std::string cmd = fmt::format("{} '{}' '{}' '{}'", kPython, (dir_ / "check.py").string(),
                                        vtu.string(), (dir_ / "expected.json").string());
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    EXPECT_TRUE(noTemporaries(dir_));
}

TEST_F(VtuTest, RejectsFieldOfWrongSize) {
    const std::vector<std::array<double, 3>> points{{0, 0, 0}, {1, 0, 0}};
    EXPECT_THROW(writeVtu(dir_ / "a.vtu", points, {{"v", 3, {1, 2, 3}}}, 0.0), std::invalid_argument);
    EXPECT_FALSE(fs::exists(dir_ / "a.vtu"));
}

TEST_F(VtuTest, PvdListsEntriesAndReloads) {
    const fs::path pvd = dir_ / "series.pvd";
    const std::vector<std::pair<double, std::string>> written{
        {0.0, "out_0000.vtu"}, {1.0 / 3.0 * 1e-4, "out_0001.vtu"}, {2e-4, "sub/out&<2>.vtu"}};
    {
        PvdSeries s(pvd);
        for (const auto& [t, f] : written) s.add(t, f);
        EXPECT_EQ(s.entries(), written);
    }
    const std::string text = readFile(pvd);
    EXPECT_NE(text.find("type=\"Collection\""), std::string::npos);
    EXPECT_NE(text.find("file=\"out_0001.vtu\""), std::string::npos);
    EXPECT_TRUE(noTemporaries(dir_));

    // Independent check: Python's XML parser sees the same entries, times exact.
    ASSERT_EQ(std::system(fmt::format("{} -c '' >/dev/null 2>&1", kPython).c_str()), 0)
        << kPython << " is missing (tools/install_deps.sh, run by make test, installs it)";
    {
        writeText(dir_ / "dump.py", kDumpPvd);
        const std::string cmd = fmt::format("{} '{}' '{}' '{}'", kPython, (dir_ / "dump.py").string(),
                                            pvd.string(), (dir_ / "dump.txt").string());
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        std::istringstream dump(readFile(dir_ / "dump.txt"));
        std::vector<std::pair<double, std::string>> parsed;
        double t = 0.0;
        std::string file;
        while (dump >> t && std::getline(dump >> std::ws, file)) parsed.emplace_back(t, file);
        EXPECT_EQ(parsed, written);
    }

    PvdSeries reloaded(pvd);
    reloaded.load();
    EXPECT_EQ(reloaded.entries(), written);  // exact time round trip

    reloaded.truncateAfter(1e-4);
    ASSERT_EQ(reloaded.entries().size(), 2u);
    reloaded.add(1.5e-4, "out_0002.vtu");
    PvdSeries again(pvd);
    again.load();
    ASSERT_EQ(again.entries().size(), 3u);
    EXPECT_EQ(again.entries()[1], written[1]);
    EXPECT_EQ(again.entries()[2], std::make_pair(1.5e-4, std::string("out_0002.vtu")));

    PvdSeries missing(dir_ / "none.pvd");
    EXPECT_THROW(missing.load(), std::runtime_error);
}

TEST_F(VtuTest, AtomicWriteReplacesContent) {
    const fs::path p = dir_ / "file.txt";
    writeFileAtomically(p, "first version, longer than the second\n");
    EXPECT_EQ(readFile(p), "first version, longer than the second\n");
    writeFileAtomically(p, "second\n");
    EXPECT_EQ(readFile(p), "second\n");
    writeFileAtomically(p, "");
    EXPECT_EQ(readFile(p), "");
    EXPECT_TRUE(noTemporaries(dir_));
}

TEST_F(VtuTest, AtomicWriteOfSeveralFilesReplacesEachContent) {
    const fs::path a = dir_ / "a.csv", b = dir_ / "sub" / "b.csv";
    fs::create_directory(dir_ / "sub");
    writeFileAtomically(a, "old a, longer than the new\n");
    writeFilesAtomically({{a, {"head", "\n", "rows\n"}}, {b, {"b only\n"}}});
    EXPECT_EQ(readFile(a), "head\nrows\n");
    EXPECT_EQ(readFile(b), "b only\n");
    writeFilesAtomically({{a, {}}, {b, {"", "again\n"}}});
    EXPECT_EQ(readFile(a), "");
    EXPECT_EQ(readFile(b), "again\n");
    writeFilesAtomically({});
    EXPECT_TRUE(noTemporaries(dir_));
    EXPECT_TRUE(noTemporaries(dir_ / "sub"));
}

TEST_F(VtuTest, AtomicWriteOfSeveralFilesChangesNoneWhenOneCannotBeWritten) {
    const fs::path a = dir_ / "a.csv", c = dir_ / "c.csv";
    writeFileAtomically(a, "old a\n");
    writeFileAtomically(c, "old c\n");
    const fs::path regular = dir_ / "somefile";
    writeText(regular, "x");
    const fs::path bad = regular / "b.csv";  // under a file: no permission makes it writable (tests may run as root)
    try {
        writeFilesAtomically({{a, {"new a\n"}}, {bad, {"b\n"}}, {c, {"new c\n"}}});
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
    }
    // nothing was renamed before every temporary was written: both keep their old content
    EXPECT_EQ(readFile(a), "old a\n");
    EXPECT_EQ(readFile(c), "old c\n");
    EXPECT_TRUE(noTemporaries(dir_));
}

TEST_F(VtuTest, UnwritableLocationThrows) {
    // Tests may run as root, so use paths that no permission can make writable.
    const fs::path regular = dir_ / "somefile";
    writeText(regular, "x");
    const fs::path target = regular / "sub" / "x.vtu";
    try {
        writeFileAtomically(target, "data");
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    }
    EXPECT_THROW(writeVtu(target, {{0, 0, 0}}, {}, 0.0), std::runtime_error);
    EXPECT_THROW(writeFileAtomically("/proc/blastsph_x.vtu", "data"), std::runtime_error);
    EXPECT_THROW(PvdSeries(regular / "s.pvd").add(0.0, "a.vtu"), std::runtime_error);
    EXPECT_TRUE(noTemporaries(dir_));

    try {
        ensureWritableDirectory(regular / "sub");
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find((regular / "sub").string()), std::string::npos)
            << e.what();
    }
    EXPECT_THROW(ensureWritableDirectory(regular), std::runtime_error);  // a file, not a directory
    EXPECT_THROW(ensureWritableDirectory("/proc/blastsph_out"), std::runtime_error);
}

TEST_F(VtuTest, EnsureWritableDirectoryCreatesIt) {
    const fs::path out = dir_ / "a" / "b";
    ensureWritableDirectory(out);
    EXPECT_TRUE(fs::is_directory(out));
    EXPECT_TRUE(fs::is_empty(out));  // probe removed
    ensureWritableDirectory(out);    // existing directory is fine
    // a link to a folder that does not exist is named as such ("File exists", before)
    fs::create_directory_symlink(dir_ / "nowhere", dir_ / "link");
    try {
        ensureWritableDirectory(dir_ / "link");
        ADD_FAILURE() << "no error for a dangling link";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("is a symbolic link to"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("which does not exist"), std::string::npos) << e.what();
    }
    // a link to itself is named as a loop ("which does not exist" would be wrong)
    fs::create_directory_symlink("loop", dir_ / "loop");
    try {
        ensureWritableDirectory(dir_ / "loop");
        ADD_FAILURE() << "no error for a loop of links";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("a loop of symbolic links"), std::string::npos) << e.what();
    }
}

namespace {

/// A two-point snapshot: density (1 component) and velocity (3), as writeVtu writes them.
fs::path writeSmallVtu(const fs::path& p) {
    writeVtu(p, {{0, 0, 0}, {1, 0, 0}}, {{"density", 1, {1.0, 2.0}}, {"velocity", 3, {1, 2, 3, 4, 5, 6}}}, 0.5);
    return p;
}

/// `text` with its first `from` replaced by `to` (which must be there).
std::string replacedOnce(std::string text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

std::string base64(const std::string& raw) {
    const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < raw.size(); i += 3) {
        unsigned v = static_cast<unsigned char>(raw[i]) << 16;
        if (i + 1 < raw.size()) v |= static_cast<unsigned char>(raw[i + 1]) << 8;
        if (i + 2 < raw.size()) v |= static_cast<unsigned char>(raw[i + 2]);
        const std::size_t used = std::min<std::size_t>(3, raw.size() - i);  // bytes in this group: used + 1 characters
        for (std::size_t k = 0; k < 4; ++k) out += k <= used ? a[(v >> (18 - 6 * k)) & 63] : '=';
    }
    return out;
}

/// readVtu(p) throws std::runtime_error whose message names p and contains `part`.
void expectReadError(const fs::path& p, const std::string& part) {
    try {
        readVtu(p);
        ADD_FAILURE() << "no exception for " << part;
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(p.string() + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(part), std::string::npos) << what;
    }
}

}  // namespace

TEST_F(VtuTest, ReaderReadsBackWhatWasWritten) {
    const VtuData d = readVtu(writeSmallVtu(dir_ / "a.vtu"));
    EXPECT_EQ(d.time, 0.5);
    EXPECT_EQ(d.numPoints(), 2u);
    EXPECT_EQ(d.fields.at("velocity"), (std::vector<double>{1, 2, 3, 4, 5, 6}));
    EXPECT_EQ(d.components.at("velocity"), 3);
    EXPECT_EQ(d.components.at("density"), 1);
}

// A byte count near 2^64 (bytes + 8 used to overflow and pass the size check).
TEST_F(VtuTest, ReaderRejectsAByteCountLargerThanItsData) {
    const fs::path p = writeSmallVtu(dir_ / "a.vtu");
    std::string raw(16, '\0');
    const std::uint64_t huge = ~std::uint64_t(7);  // a multiple of 8
    std::memcpy(raw.data(), &huge, 8);
    const std::string text = readFile(p);
    const auto open = text.find('>', text.find("Name=\"density\"")) + 1, close = text.find("</DataArray>", open);
    writeText(p, text.substr(0, open) + base64(raw) + text.substr(close));
    expectReadError(p, "bad data array density");
}

TEST_F(VtuTest, ReaderRejectsANonNumericComponentCount) {
    const fs::path p = writeSmallVtu(dir_ / "a.vtu");
    writeText(p, replacedOnce(readFile(p), "Name=\"velocity\" NumberOfComponents=\"3\"", "Name=\"velocity\" NumberOfComponents=\"three\""));
    expectReadError(p, "'velocity' has NumberOfComponents=\"three\"");
}

// A field must hold NumberOfPoints x components values: a velocity of n values (not 3n) used to be
// accepted, and `blastsph fragments` read past its end.
TEST_F(VtuTest, ReaderRejectsAFieldOfTheWrongLength) {
    const fs::path p = writeSmallVtu(dir_ / "a.vtu");
    const std::string text = readFile(p);
    writeText(p, replacedOnce(text, "Name=\"density\" NumberOfComponents=\"1\"", "Name=\"density\" NumberOfComponents=\"3\""));
    expectReadError(p, "'density' holds 2 values, not 6");
    writeText(p, replacedOnce(text, "Name=\"velocity\" NumberOfComponents=\"3\"", "Name=\"velocity\" NumberOfComponents=\"1\""));
    expectReadError(p, "'velocity' holds 6 values, not 2");
}

// A file cut short by a few bytes (its closing tags gone) and a Piece whose NumberOfPoints is not
// the arrays' count used to be read as if whole.
TEST_F(VtuTest, ReaderRejectsACutEndAndAWrongPointCount) {
    const fs::path p = writeSmallVtu(dir_ / "a.vtu");
    const std::string text = readFile(p);
    for (std::size_t cut : {2, 10, 25, 40}) {  // 1 would take only the final newline
        writeText(p, text.substr(0, text.size() - cut));
        expectReadError(p, "truncated");
    }
    writeText(p, text + "\n\n");
    EXPECT_NO_THROW(readVtu(p));
    for (const char* wrong : {"99999999", "-5", "", "2x"}) {
        writeText(p, replacedOnce(text, "NumberOfPoints=\"2\"", std::string("NumberOfPoints=\"") + wrong + "\""));
        expectReadError(p, "NumberOfPoints");
    }
}

TEST_F(VtuTest, ReaderSaysADirectoryIsOne) {
    fs::create_directories(dir_ / "snap.vtu");
    expectReadError(dir_ / "snap.vtu", "is a directory");
}

// The snapshot's stress fields (README "Outputs": the Cauchy stress, tension positive): for gas
// sigma = -p I (physics.md: sigma_ij = -p delta_ij + S_ij, S = 0 for fluids), so a gas at p > 0 is
// in compression, every principal stress -p; for rock its stress P.stress. A gas column (p = 1 Pa)
// beside a rock block compressed 0.5% (p > 0 by its linear EOS).
TEST(ParticleFields, StressIsMinusPressureForGasAndTheRockStressForRock) {
    const CaseSpec spec = test::gasColumn("vtu_stress_fields", R"(
)" + std::string(blastsph::test::kPaperRockTable) + R"(damage = false

[[region]]
material = "rock"
spacing = 0.01
density = 2272.3
shape = { type = "segment", min = 1.005, max = 1.1 }
)");
    Simulation<1> sim(spec, setupParticles<1>(spec));
    sim.initialise();
    const auto& P = sim.particles();
    const std::vector<VtuField> fields = particleFields(sim);
    auto field = [&](const std::string& name) -> const VtuField& {
        const auto it = std::find_if(fields.begin(), fields.end(), [&](const VtuField& f) { return f.name == name; });
        EXPECT_NE(it, fields.end()) << name;
        return *it;
    };
    const VtuField& stress = field("stress");
    const VtuField& principal = field("principal_stress");
    ASSERT_EQ(stress.components, 9);
    ASSERT_EQ(principal.components, 3);
    int gas = 0, rock = 0;
    for (std::size_t a = 0; a < P.size(); ++a) {
        const bool isRock = spec.materials[P.material[a]].isSolid();
        const double p = P.p[a];
        ASSERT_GT(p, 0.0) << "particle " << P.id[a];
        (isRock ? rock : gas)++;
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) {
                const double expected = isRock ? P.stress[a](i, j) : (i == j ? -p : 0.0);
                EXPECT_EQ(stress.data[9 * a + 3 * i + j], expected) << "particle " << P.id[a] << " (" << i << j << ")";
            }
            if (!isRock) EXPECT_EQ(principal.data[3 * a + i], -p) << "particle " << P.id[a];
        }
        if (isRock) EXPECT_LT(stress.data[9 * a], 0.0) << "compressed rock: sigma_xx < 0";
    }
    EXPECT_GT(gas, 90);
    EXPECT_GT(rock, 5);
}
