// Bad input through the command line: `blastsph run bad.toml -o OUTDIR` must exit with code 1,
// print one error on stderr that names the case file, the line and the key, and leave no output
// behind (OUTDIR is not created). One case per class of input error; a valid case is the control
// (exit 0, OUTDIR created), so that the checks can tell the two apart.
#include <gtest/gtest.h>

#include "sph/Particles.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <vector>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

long lineOf(const std::string& text, const std::string& marker) {
    std::istringstream in(text);
    std::string l;
    for (long n = 1; std::getline(in, l); ++n)
        if (l.find(marker) != std::string::npos) return n;
    return 0;
}

std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

struct CliResult {
    int exitCode = -1;
    std::string out, err;
};

/// Runs BLASTSPH_EXE with the arguments, stdout and stderr captured in files under `dir`; under
/// coreutils `timeout` where available, so that a hanging run fails (exit code 124) instead of
/// blocking the suite. `wrapper`, if given, is a command that execs the executable with its
/// arguments after changing the environment (e.g. a resource limit).
CliResult runCli(const fs::path& dir, const std::string& args, int timeoutSeconds = 300,
                 const std::string& wrapper = "") {
    const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    const std::string guard = fs::exists("/usr/bin/timeout") ? fmt::format("/usr/bin/timeout {} ", timeoutSeconds) : "";
    const std::string cmd = fmt::format("{}{}{} {} >{} 2>{}", guard, wrapper.empty() ? "" : wrapper + " ",
                                        quote(BLASTSPH_EXE), args, quote(out.string()), quote(err.string()));
    const int status = std::system(cmd.c_str());
    CliResult r;
    if (status != -1 && WIFEXITED(status)) r.exitCode = WEXITSTATUS(status);
    r.out = readFile(out);
    r.err = readFile(err);
    return r;
}

/// An empty scratch directory for one test, unique to this process.
fs::path freshDir(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("blastsph_verify_{}_{}", name, ::getpid());
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

struct BadCase {
    const char* name;
    const char* text;    ///< case file
    const char* marker;  ///< text on the line the error must name
    const char* key;     ///< key the error must name ("" for a TOML syntax error)
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

// Common parts.
#define GAS_HEAD \
    "[case]\n"                 \
    "name = \"bad\"\n"         \
    "dimension = 1\n"          \
    "end_time = 1e-3\n"        \
    "\n"                       \
    "[[material]]\n"           \
    "name = \"air\"\n"         \
    "type = \"ideal_gas\"\n"   \
    "gamma = 1.4\n"            \
    "rho0 = 1.2\n"             \
    "\n"

#define GAS_REGION \
    "[[region]]\n"             \
    "material = \"air\"\n"     \
    "spacing = 0.01\n"         \
    "pressure = 1e5\n"         \
    "shape = { type = \"segment\", min = 0.0, max = 1.0 }\n"

const BadCase kCases[] = {
    {"TomlSyntax", GAS_HEAD "[[region]]\nmaterial = \"air\"\nspacing = = 0.01\n", "spacing = =", ""},
    {"UnknownKey", GAS_HEAD GAS_REGION "\n[numerics]\ncfll = 0.3\n", "cfll", "numerics.cfll"},
    {"OutOfRange", GAS_HEAD GAS_REGION "\n[numerics]\ngradient_correction_limit = 0.5\n", "gradient_correction_limit",
     "numerics.gradient_correction_limit"},
    {"AlphaOutsideItsClamp", GAS_HEAD GAS_REGION "\n[numerics]\nviscosity_switch = false\nalpha_initial = 0.0\n",
     "alpha_initial", "numerics.alpha_initial"},
    {"MissingKey", GAS_HEAD "[[region]]\nmaterial = \"air\"\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n",
     "[[region]]", "region[0].spacing"},
    {"NegativeDensity",
     GAS_HEAD "[[region]]\nmaterial = \"air\"\nspacing = 0.01\ndensity = -1\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n",
     "density = -1", "region[0].density"},
    {"DetonatorOutsideExplosive",
     "[case]\nname = \"bad\"\ndimension = 1\nend_time = 1e-6\n\n"
     "[[material]]\nname = \"tnt\"\nfile = \"data/explosives/tnt.toml\"\n\n"
     "[[region]]\nmaterial = \"tnt\"\nspacing = 1e-3\nshape = { type = \"segment\", min = 0.0, max = 0.02 }\n\n"
     "[[detonator]]\nposition = 0.5\n",
     "[[detonator]]", "detonator[0].position"},
    {"ZeroParticles",
     GAS_HEAD "[[region]]\nmaterial = \"air\"\nspacing = 0.01\nshape = { type = \"segment\", min = 0.0, max = 0.004 }\n",
     "[[region]]", "region[0].shape"},
    {"WrongVectorLength",
     "[case]\nname = \"bad\"\ndimension = 2\nend_time = 1e-3\n\n"
     "[[material]]\nname = \"air\"\ntype = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.2\n\n"
     "[[region]]\nmaterial = \"air\"\nspacing = 0.01\nvelocity = [1.0, 2.0, 3.0]\n"
     "shape = { type = \"box\", min = [0.0, 0.0], max = [1.0, 1.0] }\n",
     "velocity", "region[0].velocity"},
    {"UnknownMaterialName",
     GAS_HEAD "[[region]]\nmaterial = \"steel\"\nspacing = 0.01\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n",
     "steel", "region[0].material"},
    // Parameters each valid alone whose initial state has no finite time step (a rock of
    // 1e-300 kg/m^3: infinite sound speed) or is not finite (a gas so thin that its energy
    // overflows): errors of the [[material]] (the message also names the region), found before
    // anything is written.
    {"NoFiniteTimeStep",
     "[case]\nname = \"bad\"\ndimension = 1\nend_time = 1e-6\n\n[[material]]\nname = \"granite\"\ntype = \"rock\"\n"
     "rho0 = 1e-300\nE = 17.83e9\nnu = 0.271\nsigma_c = 106e6\nsigma_t = 5e6\n\n[[region]]\nmaterial = \"granite\"\n"
     "spacing = 0.02\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n",
     "[[material]]", "material[0]"},
    {"InitialRatesNotFinite",
     "[case]\nname = \"bad\"\ndimension = 1\nend_time = 1e-6\n\n[[material]]\nname = \"granite\"\ntype = \"rock\"\n"
     "rho0 = 2261.0\nE = 17.83e9\nnu = 0.271\nsigma_c = 106e6\nsigma_t = 5e6\ndamage = false\n\n[[region]]\nmaterial = \"granite\"\n"
     "spacing = 0.02\ndensity = 1e-290\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n",
     "[[material]]", "material[0]"},
    // A damaging rock region set up more than 1% below its material's rho0 starts separated
    // (docs/design.md "Separation") and would be fully damaged at the first step.
    {"SeparatedRockRegion",
     "[case]\nname = \"bad\"\ndimension = 1\nend_time = 1e-6\n\n[[material]]\nname = \"granite\"\ntype = \"rock\"\n"
     "rho0 = 2261.0\nE = 17.83e9\nnu = 0.271\nsigma_c = 106e6\nsigma_t = 5e6\n\n[[region]]\nmaterial = \"granite\"\n"
     "spacing = 0.02\ndensity = 2200.0\nshape = { type = \"segment\", min = 0.0, max = 1.0 }\n",
     "density = 2200.0", "region[0].density"},
    {"InitialStateNotFinite",
     "[case]\nname = \"bad\"\ndimension = 1\nend_time = 1e-3\n\n[[material]]\nname = \"air\"\ntype = \"ideal_gas\"\n"
     "gamma = 1.4\nrho0 = 1e-320\n\n" GAS_REGION,
     "[[material]]", "material[0]"},
    {"UnknownShapeType",
     GAS_HEAD "[[region]]\nmaterial = \"air\"\nspacing = 0.01\nshape = { type = \"hexagon\", min = 0.0, max = 1.0 }\n",
     "hexagon", "region[0].shape.type"},
};

class BadInputCli : public ::testing::TestWithParam<BadCase> {
protected:
    void SetUp() override {
        dir_ = freshDir(std::string("bad_input_") + GetParam().name);
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

}  // namespace

TEST_P(BadInputCli, ExitsWithOneNamesFileLineKeyAndLeavesNoOutput) {
    const BadCase& bc = GetParam();
    const std::string text = bc.text;
    const fs::path file = dir_ / "bad.toml";
    std::ofstream(file, std::ios::binary) << text;
    const fs::path outDir = dir_ / "out" / "run";  // neither exists
    const long line = lineOf(text, bc.marker);
    ASSERT_GT(line, 0) << "test case error: marker not found";

    const CliResult r = runCli(dir_, fmt::format("run {} -o {}", quote(file.string()), quote(outDir.string())));
    std::cout << "[" << bc.name << "] exit " << r.exitCode << ", stderr: " << r.err;

    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find(fmt::format("{}:{}", file.string(), line)), std::string::npos)
        << "stderr does not name file:line " << file.string() << ":" << line << "\n" << r.err;
    if (*bc.key) {
        EXPECT_NE(r.err.find(fmt::format("'{}'", bc.key)), std::string::npos) << "stderr does not name the key\n" << r.err;
    }
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
    // One error message, not a cascade or a progress log.
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(outDir)) << "output directory was created";
    EXPECT_FALSE(fs::exists(dir_ / "out")) << "output parent directory was created";
    EXPECT_FALSE(fs::exists(fs::current_path() / "out" / "bad")) << "default output directory was created";
}

INSTANTIATE_TEST_SUITE_P(ErrorClasses, BadInputCli, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

// `check` reports the same errors with the same exit code.
TEST(BadInputCliCheck, CheckSubcommandReportsTheSameError) {
    const fs::path dir = freshDir("bad_input_check");
    const std::string text = GAS_HEAD GAS_REGION "\n[numerics]\ncfll = 0.3\n";
    const fs::path file = dir / "bad.toml";
    std::ofstream(file, std::ios::binary) << text;
    const CliResult r = runCli(dir, "check " + quote(file.string()));
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find(fmt::format("{}:{}: key 'numerics.cfll'", file.string(), lineOf(text, "cfll"))), std::string::npos) << r.err;
    fs::remove_all(dir);
}

// An initial-state error names the [[material]] and, in its message, the [[region]] that set the
// particle up (the region's own density is the cause in this case).
TEST(BadInputCliCheck, AnInitialStateErrorAlsoNamesTheRegion) {
    const auto c = std::find_if(std::begin(kCases), std::end(kCases),
                                [](const BadCase& b) { return std::string(b.name) == "InitialRatesNotFinite"; });
    ASSERT_NE(c, std::end(kCases));
    const fs::path dir = freshDir("bad_input_state_region");
    const fs::path file = dir / "bad.toml";
    std::ofstream(file, std::ios::binary) << c->text;
    const CliResult r = runCli(dir, "check " + quote(file.string()));
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find(fmt::format("(the particle was set up by region[0], line {})", lineOf(c->text, "[[region]]"))),
              std::string::npos) << r.err;
    fs::remove_all(dir);
}

// A gas at 1.7e308 Pa beside rock: the rock's rates are as infinite as the gas's. `check` and `run`
// both blame the gas (a review's check named the rock, first in its storage order, and its run
// the gas).
TEST(BadInputCliCheck, AnInfiniteRateNamesTheMaterialThatCausedIt) {
    const fs::path dir = freshDir("bad_input_blame");
    const fs::path file = dir / "bad.toml";
    const std::string text = R"([case]
name = "gas_beside_rock"
dimension = 1
end_time = 5e-6

[[material]]
name = "rock"
file = "data/rocks/paper_rock.toml"

[[material]]
name = "gas"
type = "ideal_gas"
gamma = 3.0
rho0 = 2000.0

[[region]]
material = "gas"
spacing = 0.5e-3
pressure = 1.7e308
shape = { type = "segment", min = -0.02, max = 0.0 }

[[region]]
material = "rock"
spacing = 0.5e-3
shape = { type = "segment", min = 0.0, max = 0.04 }

[numerics]
continuity = "volume"
)";
    std::ofstream(file, std::ios::binary) << text;
    for (const std::string& command : {"check " + quote(file.string()),
                                       "run " + quote(file.string()) + " -o " + quote((dir / "out").string())}) {
        const CliResult r = runCli(dir, command);
        EXPECT_EQ(r.exitCode, 1) << command << ": " << r.err;
        EXPECT_NE(r.err.find(fmt::format("{}:{}: key 'material[1]': the initial rates are not finite", file.string(),
                                         lineOf(text, "name = \"gas\"") - 1)), std::string::npos) << command << ": " << r.err;
        EXPECT_NE(r.err.find("(material 'gas')"), std::string::npos) << command << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "out"));
    fs::remove_all(dir);
}

TEST(BadInputCliCheck, MissingCaseFile) {
    const fs::path dir = freshDir("bad_input_missing");
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {}", quote((dir / "nope.toml").string()), quote(outDir.string())));
    std::cout << "[MissingCaseFile] exit " << r.exitCode << ", stderr: " << r.err;
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find((dir / "nope.toml").string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(outDir));
    fs::remove_all(dir);
}

// Control: the same set-up with a valid case succeeds and writes its output directory.
TEST(BadInputCliControl, ValidCaseRunsAndWritesOutput) {
    const fs::path dir = freshDir("bad_input_control");
    const fs::path file = dir / "good.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION;
    const fs::path outDir = dir / "out" / "run";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --quiet --threads 2", quote(file.string()), quote(outDir.string())));
    EXPECT_EQ(r.exitCode, 0) << (r.exitCode == 124 ? "timed out; " : "") << r.err;
    EXPECT_TRUE(fs::is_directory(outDir));
    EXPECT_TRUE(fs::exists(outDir / "summary.json"));
    EXPECT_TRUE(fs::exists(outDir / "used_parameters.toml"));
    fs::remove_all(dir);
}

/// Writes `text` as DIR/FILE, then expects `check` and `run` on it to exit 0 and print the
/// warning "blastsph: warning: FILE" + `after` (line and key) on stderr, and the run to write its
/// summary (and `alsoOfTheRun`, given its output folder, to hold).
static void expectWarnedByCheckAndRun(const std::string& dirName, const std::string& fileName, const std::string& text,
                                      const std::string& after,
                                      const std::function<void(const fs::path&)>& alsoOfTheRun = {}) {
    const fs::path dir = freshDir(dirName);
    const fs::path file = dir / fileName;
    std::ofstream(file, std::ios::binary) << text;
    const std::string warning = "blastsph: warning: " + file.string() + after;
    const CliResult c = runCli(dir, "check " + quote(file.string()));
    EXPECT_EQ(c.exitCode, 0) << c.err;
    EXPECT_NE(c.err.find(warning), std::string::npos) << c.err;
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --quiet --threads 1", quote(file.string()), quote(outDir.string())));
    EXPECT_EQ(r.exitCode, 0) << r.err;
    EXPECT_NE(r.err.find(warning), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(outDir / "summary.json"));
    if (alsoOfTheRun) alsoOfTheRun(outDir);
    fs::remove_all(dir);
}

// A valid case with a warning (a joint in a case without rock) runs, and both `check` and `run`
// print the warning, naming file, line and key; it comes after the set-up, so a case that the
// set-up refuses prints its error alone (BadInputCli above counts one line).
TEST(BadInputCliControl, WarningsOfAValidCaseArePrintedByCheckAndRun) {
    const std::string text = GAS_HEAD GAS_REGION "\n[[joint]]\npoint = 0.5\nnormal = 1.0\n";
    expectWarnedByCheckAndRun("bad_input_warning", "joint.toml", text, fmt::format(":{}: key 'joint[0]'", lineOf(text, "[[joint]]")));
}

// A damaging rock that no region uses (a region commented out) used to stop `check` and `run`
// with the flaw assignment's internal message and no file, line or key. It is a warning now, and
// the run goes on without it.
TEST(BadInputCliControl, AMaterialNoRegionUsesIsAWarning) {
    const std::string text = GAS_HEAD GAS_REGION "\n[[material]]\nname = \"spare\"\nfile = \"data/rocks/paper_rock.toml\"\n";
    expectWarnedByCheckAndRun("bad_input_unused_material", "unused.toml", text,
                              fmt::format(":{}: key 'material[1]': no [[region]] uses material 'spare'",
                                          lineOf(text, "name = \"spare\"") - 1),
                              [](const fs::path& out) {
                                  // no rock in the run: no fragment analysis of it
                                  EXPECT_FALSE(fs::exists(out / "fragments")) << "a fragment analysis without rock";
                              });
}

// `check` gives the steps to end_time as a range, from the time step once the viscosity switch has
// relaxed to alpha* and from the initial one (alpha(0) = 1: about half as long); the run's count
// falls in it.
TEST(BadInputCliControl, CheckStepEstimateBracketsTheRun) {
    const fs::path dir = freshDir("check_steps");
    const fs::path file = dir / "gas.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION "\n[output]\nvtu = false\n";
    const CliResult c = runCli(dir, "check " + quote(file.string()));
    ASSERT_EQ(c.exitCode, 0) << c.err;
    const std::string all = c.out + c.err;
    const auto at = all.find("estimated steps to end_time");
    ASSERT_NE(at, std::string::npos) << all;
    double endTime = 0, lo = 0, hi = 0;
    ASSERT_EQ(std::sscanf(all.c_str() + at, "estimated steps to end_time %lf s: %lf to %lf", &endTime, &lo, &hi), 3)
        << all.substr(at, 120);
    EXPECT_GT(hi, 1.5 * lo);
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --quiet --threads 1", quote(file.string()), quote(outDir.string())));
    ASSERT_EQ(r.exitCode, 0) << r.err;
    std::ifstream in(outDir / "summary.json");
    const std::string summary((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto st = summary.find("\"steps\": ");
    ASSERT_NE(st, std::string::npos) << summary;
    const double steps = std::strtod(summary.c_str() + st + 9, nullptr);
    EXPECT_GE(steps, lo - 1) << all.substr(at, 120);
    EXPECT_LE(steps, hi + 1) << all.substr(at, 120);
    fs::remove_all(dir);
}

// An output directory that cannot be created (its parent is a regular file) is an error before
// the run starts: exit 1, a message naming the path, nothing written.
TEST(BadOutputDirectory, UncreatableDirectoryIsAnErrorBeforeTheRun) {
    const fs::path dir = freshDir("bad_output_file");
    const fs::path file = dir / "good.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION;
    std::ofstream(dir / "plainfile") << "not a directory\n";
    const fs::path outDir = dir / "plainfile" / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --quiet", quote(file.string()), quote(outDir.string())));
    std::cout << "[UncreatableDirectory] exit " << r.exitCode << ", stderr: " << r.err;
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find(outDir.string()), std::string::npos) << r.err;
    // the file in the way is named, not the system's "Not a directory"
    EXPECT_NE(r.err.find((dir / "plainfile").string() + ": exists and is not a directory (a parent of the output folder"),
              std::string::npos) << r.err;
    // -o naming the file itself
    const CliResult self = runCli(dir, fmt::format("run {} -o {} --quiet", quote(file.string()), quote((dir / "plainfile").string())));
    EXPECT_EQ(self.exitCode, 1) << self.err;
    EXPECT_NE(self.err.find((dir / "plainfile").string() + ": exists and is not a directory (the output folder, -o)"),
              std::string::npos) << self.err;
    const CliResult slash = runCli(dir, fmt::format("run {} -o {}/ --quiet", quote(file.string()), quote((dir / "plainfile").string())));
    EXPECT_EQ(slash.exitCode, 1) << slash.err;
    EXPECT_NE(slash.err.find("exists and is not a directory (the output folder, -o)"), std::string::npos) << slash.err;
    EXPECT_EQ(readFile(dir / "plainfile"), "not a directory\n");
    fs::remove_all(dir);
}

// Something standing where the run writes (a folder named summary.json, a file named snapshots,
// a folder named like a later snapshot):
// an error naming it before the run, where the run used to go to its end and then fail to write
// its summary.
TEST(BadOutputDirectory, AnObstacleInTheFolderIsAnErrorBeforeTheRun) {
    const fs::path dir = freshDir("bad_output_obstacle");
    const fs::path file = dir / "good.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION;
    const fs::path a = dir / "a", b = dir / "b", c = dir / "c";
    fs::create_directories(a / "summary.json");
    fs::create_directories(b);
    std::ofstream(b / "snapshots") << "mine\n";
    fs::create_directories(c / "snapshots" / "snap_0001.vtu");  // a later snapshot's name: found before the first
    for (const auto& [out, obstacle] :
         {std::pair{a, a / "summary.json"}, std::pair{b, b / "snapshots"}, std::pair{c, c / "snapshots" / "snap_0001.vtu"}}) {
        const CliResult r = runCli(dir, fmt::format("run {} -o {} --quiet", quote(file.string()), quote(out.string())));
        EXPECT_EQ(r.exitCode, 1) << r.err;
        EXPECT_NE(r.err.find("'" + obstacle.string() + "' is "), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(out / "used_parameters.toml")) << "the run started";
    }
    EXPECT_EQ(readFile(b / "snapshots"), "mine\n");
    fs::remove_all(dir);
}

// A disk that fills up during the run (simulated with a file-size limit, `ulimit -f`, and SIGXFSZ
// ignored so that write() fails with EFBIG as it would with ENOSPC): a clear error naming the file
// being written, exit 1, and no half-written file left behind (the temporary is removed; files
// finished before the limit stay complete).
TEST(BadOutputDirectory, FullDiskDuringTheRunIsAClearError) {
    const fs::path dir = freshDir("bad_output_full");
    const fs::path file = dir / "good.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION;
    const fs::path outDir = dir / "out";
    // 16 blocks (of 512 or 1024 bytes, depending on the shell): enough for used_parameters.toml
    // (about 1.4 kB), too little for the first snapshot.
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --quiet", quote(file.string()), quote(outDir.string())), 300,
                               "sh -c 'ulimit -f 16; trap \"\" XFSZ; exec \"$0\" \"$@\"'");
    std::cout << "[FullDisk] exit " << r.exitCode << ", stderr: " << r.err;
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find("cannot write file"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(outDir.string()), std::string::npos) << r.err;
    // no temporary or truncated file anywhere under the output directory
    for (const auto& e : fs::recursive_directory_iterator(outDir)) {
        if (!e.is_regular_file()) continue;
        const std::string name = e.path().filename().string();
        EXPECT_EQ(name.find(".tmp"), std::string::npos) << "temporary left behind: " << e.path();
        EXPECT_NE(e.path().extension(), ".vtu") << "a snapshot was written past the limit: " << e.path();
    }
    EXPECT_TRUE(fs::exists(outDir / "used_parameters.toml"));
    fs::remove_all(dir);
}

// A 1D air column with a tenfold pressure jump at its middle, for the blow-up tests.
#define PRESSURE_JUMP                                                      \
    GAS_HEAD "[[region]]\nmaterial = \"air\"\nspacing = 0.01\npressure = 1e5\n" \
             "shape = { type = \"segment\", min = 0.0, max = 0.5 }\n\n"         \
             "[[region]]\nmaterial = \"air\"\nspacing = 0.01\npressure = 1e4\n" \
             "shape = { type = \"segment\", min = 0.5, max = 1.0 }\n\n"

// A run that blows up (here: a pressure jump whose gas soon exceeds a runaway-velocity limit set
// to 1 m/s) stops with exit 3 and one message that names the particle, its material, its position
// and the time, and writes the last state for inspection, even with VTU snapshots off.
TEST(BlowUp, StopsNamingTheParticleAndWritesTheLastState) {
    const fs::path dir = freshDir("blow_up");
    const fs::path file = dir / "jump.toml";
    std::ofstream(file, std::ios::binary)
        << PRESSURE_JUMP "[numerics]\nmax_velocity = 1.0\n\n[output]\nvtu = false\n";
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --threads 1", quote(file.string()), quote(outDir.string())));
    std::cout << "[BlowUp] exit " << r.exitCode << ", stderr: " << r.err;
    EXPECT_EQ(r.exitCode, 3) << r.err;
    for (const char* part : {"blow-up at t = ", "particle ", "(material 'air')", "at x = (", "runaway velocity"})
        EXPECT_NE(r.err.find(part), std::string::npos) << "'" << part << "' missing from: " << r.err;
    EXPECT_TRUE(fs::exists(outDir / "snapshots" / "blowup_last_state.vtu"));
    EXPECT_FALSE(fs::exists(outDir / "snapshots" / "snap_0000.vtu"));  // snapshots stay off
    const std::string summary = readFile(outDir / "summary.json");
    EXPECT_NE(summary.find("\"blow-up\""), std::string::npos) << summary;
    fs::remove_all(dir);
}

// A runaway compression is a blow-up too (a 1D charge at h = 1.2 dx pairs particles to 1e10 kg/m^3
// while its time step crawls to the collapse): the same jump, with the compression limit set to
// 1.01 times the initial density, which its shock exceeds.
TEST(BlowUp, RunawayCompressionNamesTheParticle) {
    const fs::path dir = freshDir("compression");
    const fs::path file = dir / "jump.toml";
    std::ofstream(file, std::ios::binary)
        << PRESSURE_JUMP "[numerics]\nmax_density_ratio = 1.01\n\n[output]\nvtu = false\n";
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --threads 1", quote(file.string()), quote(outDir.string())));
    EXPECT_EQ(r.exitCode, 3) << r.err;
    for (const char* part : {"blow-up at t = ", "(material 'air')", "at x = (", "runaway compression", "max_density_ratio = 1.01"})
        EXPECT_NE(r.err.find(part), std::string::npos) << "'" << part << "' missing from: " << r.err;
    EXPECT_TRUE(fs::exists(outDir / "snapshots" / "blowup_last_state.vtu"));
    fs::remove_all(dir);
}

// A run that reaches numerics.max_steps stops with exit 3, like a blow-up, but is reported as what
// it is: the message names the limit (also with --quiet), summary.json says "max_steps", and the
// last state is snapshots/max_steps_last_state.vtu. A run whose initial time step needs more than
// ten times the limit is warned of it before it starts.
TEST(BlowUp, StepLimitIsReportedAsItself) {
    const fs::path dir = freshDir("step_limit");
    const fs::path file = dir / "limit.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION "\n[numerics]\nmax_steps = 10\n\n[output]\nvtu = false\n";
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {} --threads 1 --quiet", quote(file.string()), quote(outDir.string())));
    std::cout << "[StepLimit] exit " << r.exitCode << ", stderr: " << r.err;
    EXPECT_EQ(r.exitCode, 3) << r.err;
    EXPECT_NE(r.err.find("numerics.max_steps = 10 reached"), std::string::npos) << r.err;
    // foretold at the start: the initial time step needs far more than ten times the limit
    EXPECT_NE(r.err.find("more than ten times numerics.max_steps (10): it will stop there"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("max_steps_last_state.vtu"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(outDir / "snapshots" / "max_steps_last_state.vtu"));
    EXPECT_FALSE(fs::exists(outDir / "snapshots" / "blowup_last_state.vtu"));
    const std::string summary = readFile(outDir / "summary.json");
    EXPECT_NE(summary.find("\"status\": \"max_steps\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"steps\": 10,"), std::string::npos) << summary;
    fs::remove_all(dir);
}

// Usage errors (an unknown flag, a missing subcommand or argument, a malformed number) exit 2 with
// a message; --help exits 0.
TEST(BadInputCliUsage, UsageErrorsExitWithCode2) {
    const fs::path dir = freshDir("usage");
    const fs::path file = dir / "good.toml";
    std::ofstream(file, std::ios::binary) << GAS_HEAD GAS_REGION;
    const std::string f = quote(file.string());
    std::vector<std::string> usages = {"", "run", "run " + f + " --no-such-flag", "run " + f + " --threads two",
                                             "frobnicate " + f, "run " + f + " --checkpoint-every soon"};
    // --checkpoint-every takes simulated seconds or "<n>min", nothing else: a unit typo is not
    // read as a number of simulated seconds (a "10m" would otherwise never checkpoint); an empty
    // one is not "no checkpoints"
    for (const char* bad : {"10m", "5x", "0.05s", "-1", "0", "nan", "inf", "0min", "min", "1e-6 min", ""})
        usages.push_back("run " + f + " --checkpoint-every '" + bad + "'");
    for (const std::string& args : usages) {
        const CliResult r = runCli(dir, args + " -o " + quote((dir / "out").string()));
        std::cout << "[Usage '" << args << "'] exit " << r.exitCode << ", stderr: " << r.err;
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.err;
        EXPECT_FALSE(r.err.empty() && r.out.empty()) << args;
        EXPECT_FALSE(fs::exists(dir / "out")) << args;
    }
    // out-of-range and empty values, for run and for the other subcommands (no -o appended)
    for (const char* bad : {"--threads 0", "--threads -1", "--threads 100000", "--threads 2.5", "--threads 1e0",
                            "--threads two", "-o ''", "--restart ''"}) {
        const CliResult r = runCli(dir, "run " + f + " " + bad);
        std::cout << "[Usage 'run " << bad << "'] exit " << r.exitCode << ", stderr: " << r.err;
        EXPECT_EQ(r.exitCode, 2) << bad << ": " << r.err;
        if (std::string(bad).rfind("--threads", 0) == 0)  // one message for every bad count, naming it
            EXPECT_NE(r.err.find("expected a whole number of threads from 1 to 1024, got '" + std::string(bad).substr(10) + "'"),
                      std::string::npos) << r.err;
    }
    for (const std::string& args : {"exact " + f + " --time nan", "exact " + f + " --time -1", "exact " + f + " --time inf",
                                    "exact " + f + " --time 1e-4 -n 1", "fragments " + f + " x.vtu --threshold 2",
                                    "fragments " + f + " x.vtu --threshold nan", "fragments " + f + " x.vtu --threshold 0",
                                    std::string("run ''"), std::string("check ''"), std::string("exact '' --time 1e-4"),
                                    std::string("fragments '' x.vtu"), "fragments " + f + " ''",
                                    // a malformed option is a usage error even when the case cannot be read
                                    "run " + quote((dir / "missing.toml").string()) + " --checkpoint-every 10m"}) {
        const CliResult r = runCli(dir, args);
        std::cout << "[Usage '" << args << "'] exit " << r.exitCode << ", stderr: " << r.err;
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.err;
    }
    // a point count that is not a whole number is called that, not "out of range"
    for (const char* n : {"2.5", "1e3", "1", "ten"}) {
        const CliResult r = runCli(dir, "exact " + f + " --time 1e-4 -n " + n);
        EXPECT_EQ(r.exitCode, 2) << n << ": " << r.err;
        EXPECT_NE(r.err.find("--points: must be a whole number from 2 to 10000000"), std::string::npos) << n << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "out"));
    // an unknown subcommand is named (CLI11 alone says "A subcommand is required")
    const CliResult unknown = runCli(dir, "frobnicate " + f);
    EXPECT_EQ(unknown.exitCode, 2) << unknown.err;
    EXPECT_NE(unknown.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << unknown.err;
    // a misspelt option gets the nearest of its subcommand's options (CLI11 alone lists it as
    // unexpected, or, where a required option is missing, only says that); an unrelated word, or a
    // value of another option (-o --quite), gets no suggestion
    for (const auto& [args, hint] : std::vector<std::pair<std::string, std::string>>{
             {"run " + f + " --thread 2", "'--thread' is not an option of 'run': did you mean '--threads'?"},
             {"run " + f + " --quite", "did you mean '--quiet'?"},
             {"run " + f + " --checkpoint-evry=1e-6", "'--checkpoint-evry' is not an option of 'run': did you mean '--checkpoint-every'?"},
             {"fragments " + f + " x.vtu --treshold 0.5", "did you mean '--threshold'?"},
             {"exact " + f + " --tiem 1e-6", "did you mean '--time'?"},
             {"run " + f + " --frobnicate", ""},
             {"run " + f + " -o --quite --threads 0", ""}}) {
        const CliResult r = runCli(dir, args);
        EXPECT_EQ(r.exitCode, 2) << args << ": " << r.err;
        if (hint.empty()) EXPECT_EQ(r.err.find("did you mean"), std::string::npos) << args << ": " << r.err;
        else EXPECT_NE(r.err.find(hint), std::string::npos) << args << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir / "out"));
    EXPECT_EQ(runCli(dir, "--help").exitCode, 0);
    EXPECT_EQ(runCli(dir, "run --help").exitCode, 0);
    fs::remove_all(dir);
}

// `fragments` analyses a snapshot of the case it is given, and only a case with rock: a snapshot
// of another case (other particles) or a case without rock is an error (exit 1) that names the
// snapshot or the case, and nothing is written.
TEST(BadFragmentsInput, SnapshotOfAnotherCaseOrNoRock) {
    const fs::path dir = freshDir("bad_fragments");
    const fs::path gas = dir / "gas.toml";
    std::ofstream(gas, std::ios::binary) << GAS_HEAD GAS_REGION;
    const fs::path run = dir / "run";
    ASSERT_EQ(runCli(dir, fmt::format("run {} -o {} -q --threads 1", quote(gas.string()), quote(run.string()))).exitCode, 0);
    const fs::path snap = run / "snapshots" / "snap_0000.vtu";
    ASSERT_TRUE(fs::exists(snap));
    const fs::path rock = dir / "rock.toml";
    std::ofstream(rock, std::ios::binary)
        << "[case]\ndimension = 1\nend_time = 1e-6\n\n[[material]]\nname = \"granite\"\ntype = \"rock\"\nrho0 = 2261.0\n"
           "E = 17.83e9\nnu = 0.271\nsigma_c = 106e6\nsigma_t = 5e6\n\n[[region]]\nmaterial = \"granite\"\nspacing = 0.02\n"
           "shape = { type = \"segment\", min = 0.0, max = 1.0 }\n";
    const fs::path out = dir / "fragments";
    const CliResult other = runCli(dir, fmt::format("fragments {} {} -o {}", quote(rock.string()), quote(snap.string()), quote(out.string())));
    std::cout << "[FragmentsOtherCase] exit " << other.exitCode << ", stderr: " << other.err;
    EXPECT_EQ(other.exitCode, 1) << other.err;
    EXPECT_NE(other.err.find(snap.string()), std::string::npos) << other.err;
    EXPECT_NE(other.err.find("not a snapshot of this case"), std::string::npos) << other.err;
    const CliResult noRock = runCli(dir, fmt::format("fragments {} {} -o {}", quote(gas.string()), quote(snap.string()), quote(out.string())));
    std::cout << "[FragmentsNoRock] exit " << noRock.exitCode << ", stderr: " << noRock.err;
    EXPECT_EQ(noRock.exitCode, 1) << noRock.err;
    EXPECT_NE(noRock.err.find(gas.string()), std::string::npos) << noRock.err;
    EXPECT_NE(noRock.err.find("no rock"), std::string::npos) << noRock.err;
    EXPECT_FALSE(fs::exists(out));
    // a run's folder is the history of its snapshots, each of them checked: the other case's
    // snapshot is named; an -o that is a regular file is named, not the snapshot
    const CliResult folder = runCli(dir, fmt::format("fragments {} {} -o {}", quote(rock.string()), quote(run.string()), quote(out.string())));
    EXPECT_EQ(folder.exitCode, 1) << folder.err;
    EXPECT_NE(folder.err.find(snap.string() + ": "), std::string::npos) << folder.err;
    EXPECT_NE(folder.err.find("not a snapshot of this case"), std::string::npos) << folder.err;
    const CliResult empty = runCli(dir, fmt::format("fragments {} {} -o {}", quote(rock.string()), quote(dir.string()), quote(out.string())));
    EXPECT_EQ(empty.exitCode, 1) << empty.err;
    EXPECT_NE(empty.err.find(dir.string() + ": holds no snapshot"), std::string::npos) << empty.err;
    const fs::path plain = dir / "plainfile";
    std::ofstream(plain) << "keep\n";
    const CliResult file = runCli(dir, fmt::format("fragments {} {} -o {}", quote(rock.string()), quote(snap.string()), quote(plain.string())));
    EXPECT_EQ(file.exitCode, 1) << file.err;
    EXPECT_NE(file.err.find(plain.string() + ": exists and is not a directory"), std::string::npos) << file.err;
    EXPECT_EQ(file.err.find(snap.string()), std::string::npos) << file.err;
    EXPECT_EQ(readFile(plain), "keep\n");
    EXPECT_FALSE(fs::exists(out));
    // the history of the rock case's own run: every snapshot's analysis and the CSV, in the run's folder
    const fs::path rockRun = dir / "rock_run";
    ASSERT_EQ(runCli(dir, fmt::format("run {} -o {} -q --threads 1", quote(rock.string()), quote(rockRun.string()))).exitCode, 0);
    const CliResult history = runCli(dir, fmt::format("fragments {} {}", quote(rock.string()), quote(rockRun.string())));
    EXPECT_EQ(history.exitCode, 0) << history.err;
    EXPECT_TRUE(fs::exists(rockRun / "fragments_history.csv")) << history.out;
    EXPECT_TRUE(fs::exists(rockRun / "fragments_history" / "snap_0000" / "fragments.json")) << history.out;
    fs::remove_all(dir);
}

// More particles than the machine's memory holds (3D gas boxes of about 1e8 lattice points each,
// within the reader's per-region limit, as many as it takes): an error naming the region with the
// most particles and its spacing, with the count and the bytes, before any particle is made. The
// run is limited to 4 GB of address space, so that making them would fail (std::bad_alloc) rather
// than exhaust the machine.
TEST(BadInputCliMemory, MoreParticlesThanTheMachineHoldsIsAnErrorBeforeAnyIsMade) {
    const fs::path dir = freshDir("memory");
    const double memory = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
    const double perBox = 450.0 * 450 * 450 * static_cast<double>(blastsph::Particles<3>::bytesPerParticle());
    const int boxes = static_cast<int>(memory / perBox) + 2;  // two at least: the error names the larger
    std::string text = "[case]\nname = \"big\"\ndimension = 3\nend_time = 1e-3\n\n"
                       "[[material]]\nname = \"air\"\ntype = \"ideal_gas\"\ngamma = 1.4\nrho0 = 1.2\n";
    for (int k = 0; k < boxes; ++k)  // side 0.45 m at 1 mm: 450^3 points; the last one, the largest, 460^3
        text += fmt::format("\n[[region]]{}\nmaterial = \"air\"\nspacing = 1e-3\npressure = 1e5\n"
                            "shape = {{ type = \"box\", min = [{}, 0.0, 0.0], max = [{}, {}, {}] }}\n",
                            k + 1 == boxes ? "  # largest" : "", 0.5 * k, 0.5 * k + (k + 1 == boxes ? 0.46 : 0.45),
                            k + 1 == boxes ? 0.46 : 0.45, k + 1 == boxes ? 0.46 : 0.45);
    const fs::path file = dir / "big.toml";
    std::ofstream(file, std::ios::binary) << text;
    const fs::path outDir = dir / "out";
    const CliResult r = runCli(dir, fmt::format("run {} -o {}", quote(file.string()), quote(outDir.string())), 120,
                               "sh -c 'ulimit -v 4000000; exec \"$0\" \"$@\"'");
    std::cout << "[Memory, " << boxes << " boxes] exit " << r.exitCode << ", stderr: " << r.err;
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_NE(r.err.find(fmt::format("{}:{}: key 'region[{}].spacing'", file.string(), lineOf(text, "# largest"), boxes - 1)),
              std::string::npos) << r.err;
    EXPECT_NE(r.err.find(fmt::format("{} in this region", 460 * 460 * 460)), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("GB"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("bad_alloc"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(outDir));
    fs::remove_all(dir);
}
