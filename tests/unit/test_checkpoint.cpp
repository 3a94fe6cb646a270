// Checkpoint files (io/Checkpoint.hpp): bitwise round trip in 1D/2D/3D, and refusal of every
// class of corrupt file with a message that names the file and the problem.
#include "io/Checkpoint.hpp"
#include "sim/Outputs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <unistd.h>

using namespace blastsph;
namespace fs = std::filesystem;

namespace {

// Header offsets (see the layout in Checkpoint.hpp).
constexpr std::size_t kOffVersion = 8, kOffDim = 12, kOffSize = 16, kOffFieldCount = 32,
                      kOffFirstName = 36, kPrefix = 24;

class TempDir {
public:
    TempDir() {
        path_ = fs::temp_directory_path() /
                ("blastsph_test_checkpoint_" + std::to_string(::getpid()));
        fs::create_directories(path_);
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    fs::path operator/(const std::string& name) const { return path_ / name; }

private:
    fs::path path_;
};

std::string readBytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
void writeBytes(const fs::path& p, const std::string& s) {
    // Remove first: truncating an existing file in place can force a slow flush (ext4 auto_da_alloc).
    std::error_code ec;
    fs::remove(p, ec);
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
}

template <class T>
void put(std::string& s, std::size_t off, T v) {
    std::memcpy(s.data() + off, &v, sizeof v);
}
template <class T>
T get(const std::string& s, std::size_t off) {
    T v;
    std::memcpy(&v, s.data() + off, sizeof v);
    return v;
}
/// Rewrites the recorded size and the checksum so that only the deliberate change is "wrong".
void fixup(std::string& s) {
    if (s.size() < kPrefix + 8) return;
    put<std::uint64_t>(s, kOffSize, s.size());
    put<std::uint64_t>(s, s.size() - 8, checkpointHash64(s.data(), s.size() - 8));
}

double randomBits(std::mt19937_64& rng) {
    const std::uint64_t b = rng();
    double d;
    std::memcpy(&d, &b, 8);
    return d;  // any pattern: NaNs with payloads, infinities, denormals, -0
}

template <int D>
Particles<D> randomParticles(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    Particles<D> P;
    P.resize(n);
    P.forEachArray([&](auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        for (auto& el : a) {
            if constexpr (std::is_same_v<T, double>) {
                el = randomBits(rng);
            } else if constexpr (std::is_arithmetic_v<T>) {
                el = static_cast<T>(rng());
            } else {
                for (Eigen::Index k = 0; k < el.size(); ++k) el.data()[k] = randomBits(rng);
            }
        }
    });
    return P;
}

/// Raw bytes of every array, one string per array.
template <int D>
std::vector<std::string> arrayBytes(Particles<D>& P) {
    std::vector<std::string> out;
    P.forEachArray([&](auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        std::string s;
        if constexpr (std::is_arithmetic_v<T>) {
            s.assign(reinterpret_cast<const char*>(a.data()), a.size() * sizeof(T));
        } else {
            for (const auto& el : a)
                s.append(reinterpret_cast<const char*>(el.data()), sizeof(double) * el.size());
        }
        out.push_back(std::move(s));
    });
    return out;
}

std::vector<FlawTable> sampleFlaws() {
    std::vector<FlawTable> f;
    f.emplace_back();                                                 // empty (fluid material)
    f.push_back(FlawTable::assign(50, 2.0e-3, Weibull{1e30, 9}, 42));  // a real assignment
    f.emplace_back(std::vector<std::size_t>{0}, std::vector<double>{});  // zero particles
    f.emplace_back(std::vector<std::size_t>{0, 0, 2, 3},
                   std::vector<double>{1e-4, 2e-4, -std::numeric_limits<double>::infinity()});
    return f;
}

CheckpointState sampleState(std::size_t csvChars = 100000) {
    CheckpointState s;
    s.time = 1.234567890123e-5;
    s.dt = std::nextafter(3e-9, 1.0);
    s.steps = 123456789012L;
    s.numbers = {{"next_snapshot", 7},
                 {"nan", std::numeric_limits<double>::quiet_NaN()},
                 {"", -0.0},
                 {"next_snapshot", std::numeric_limits<double>::infinity()}};  // duplicates kept
    std::string bin("a\0b\xff", 4);
    s.texts = {{"pvd", "<DataSet timestep=\"0\" file=\"snap_0000.vtu\"/>\n"},
               {"gauges.csv", std::string(csvChars, 'x') + "\n1,2,3\n"},
               {"binary", bin},
               {"empty", ""}};
    return s;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expectFlawsEqual(const std::vector<FlawTable>& a, const std::vector<FlawTable>& b) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k) {
        EXPECT_EQ(a[k].offsets(), b[k].offsets()) << "table " << k;
        ASSERT_EQ(a[k].strains().size(), b[k].strains().size()) << "table " << k;
        if (!a[k].strains().empty()) {
            EXPECT_EQ(0, std::memcmp(a[k].strains().data(), b[k].strains().data(),
                                     a[k].strains().size() * sizeof(double)))
                << "table " << k;
        }
    }
}

void expectStateEqual(const CheckpointState& a, const CheckpointState& b) {
    EXPECT_TRUE(sameBits(a.time, b.time));
    EXPECT_TRUE(sameBits(a.dt, b.dt));
    EXPECT_EQ(a.steps, b.steps);
    ASSERT_EQ(a.numbers.size(), b.numbers.size());
    for (std::size_t k = 0; k < a.numbers.size(); ++k) {
        EXPECT_EQ(a.numbers[k].first, b.numbers[k].first);
        EXPECT_TRUE(sameBits(a.numbers[k].second, b.numbers[k].second)) << a.numbers[k].first;
    }
    EXPECT_EQ(a.texts, b.texts);
}

template <int D>
void roundTrip(std::size_t n, const TempDir& dir) {
    const fs::path file = dir / ("rt" + std::to_string(D) + "_" + std::to_string(n) + ".ckpt");
    Particles<D> P = randomParticles<D>(n, 1000 + D + n);
    const auto flaws = sampleFlaws();
    const auto state = sampleState();
    writeCheckpoint<D>(file, P, flaws, state);
    EXPECT_EQ(checkpointDimension(file), D);

    Particles<D> Q = randomParticles<D>(3, 7);  // overwritten, not appended to
    std::vector<FlawTable> qf(2);
    CheckpointState qs;
    qs.numbers = {{"stale", 1}};
    readCheckpoint<D>(file, Q, qf, qs);

    EXPECT_EQ(Q.size(), n);
    const auto a = arrayBytes(P), b = arrayBytes(Q);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        EXPECT_TRUE(a[k] == b[k]) << "field " << checkpointFieldNames()[k] << " differs (D=" << D << ")";
    expectFlawsEqual(flaws, qf);
    expectStateEqual(state, qs);

    // Writing what was read gives the identical file.
    const fs::path again = dir / ("rt_again" + std::to_string(D) + ".ckpt");
    writeCheckpoint<D>(again, Q, qf, qs);
    EXPECT_TRUE(readBytes(file) == readBytes(again));
}

/// Reads `bytes` as a 2D checkpoint and returns the error message ("" if it was accepted).
std::string readError(const fs::path& file, const std::string& bytes) {
    writeBytes(file, bytes);
    Particles<2> P;
    std::vector<FlawTable> f;
    CheckpointState s;
    try {
        readCheckpoint<2>(file, P, f, s);
    } catch (const CheckpointError& e) {
        EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
        EXPECT_EQ(e.file(), file);
        return e.problem();
    }
    return "";
}

class CheckpointCorruption : public ::testing::Test {
protected:
    void SetUp() override {
        good_ = dir_ / "good.ckpt";
        writeCheckpoint<2>(good_, randomParticles<2>(20, 5), sampleFlaws(), sampleState(500));
        bytes_ = readBytes(good_);
        ASSERT_GT(bytes_.size(), 1000u);
        bad_ = dir_ / "bad.ckpt";
    }
    TempDir dir_;
    fs::path good_, bad_;
    std::string bytes_;
};

}  // namespace

TEST(Checkpoint, FieldTableMatchesParticles) {
    const auto& names = checkpointFieldNames();
    std::size_t visits = 0;
    Particles<3> P;
    P.forEachArray([&](auto&) { ++visits; });
    EXPECT_EQ(names.size(), visits);
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << "names unique";
    EXPECT_EQ(names.front(), "id");
    EXPECT_EQ(names.back(), "dSdt");
}

TEST(Checkpoint, HashIsXXH64) {
    // Reference values from libxxhash 0.8.1 (XXH64, seed 0).
    EXPECT_EQ(checkpointHash64("", 0), 0xEF46DB3751D8E999ULL);
    EXPECT_EQ(checkpointHash64("abc", 3), 0x44BC2CF5AD770999ULL);
    const std::string s = "The quick brown fox jumps over the lazy dog, 0123456789";  // > 32 bytes
    // `printf '%s' "$s" | xxhsum -H64` (xxhsum 0.8.1, Debian's xxhash package)
    EXPECT_EQ(checkpointHash64(s.data(), s.size()), 0xBFF9F5E02DA6C67CULL);
    EXPECT_NE(checkpointHash64(s.data(), s.size()), checkpointHash64(s.data(), s.size() - 1));
    // 1000 bytes (i * 31 + 7) mod 256: many 32-byte stripes and a tail; the same tool
    std::string pattern(1000, '\0');
    for (std::size_t i = 0; i < pattern.size(); ++i) pattern[i] = static_cast<char>((i * 31 + 7) % 256);
    EXPECT_EQ(checkpointHash64(pattern.data(), pattern.size()), 0x99594F4828043D35ULL);
}

TEST(Checkpoint, RoundTripIsBitwise) {
    TempDir dir;
    for (std::size_t n : {0u, 1u, 37u}) {
        roundTrip<1>(n, dir);
        roundTrip<2>(n, dir);
        roundTrip<3>(n, dir);
    }
}

TEST(Checkpoint, RoundTripKeepsDroppedSolidArraysEmpty) {
    // A gas-only run frees the solid arrays (Particles::dropSolidArrays): each field's own element
    // count is stored, so empty arrays stay empty and the others keep their size.
    TempDir dir;
    const fs::path file = dir / "gas.ckpt";
    Particles<2> P = randomParticles<2>(11, 21);
    P.dropSolidArrays();
    writeCheckpoint<2>(file, P, {}, sampleState(10));
    Particles<2> Q = randomParticles<2>(5, 2);
    std::vector<FlawTable> f;
    CheckpointState s;
    readCheckpoint<2>(file, Q, f, s);
    EXPECT_EQ(Q.size(), 11u);
    EXPECT_TRUE(Q.S.empty());
    EXPECT_TRUE(Q.touchesRock.empty());
    EXPECT_EQ(Q.rho.size(), 11u);
    EXPECT_TRUE(arrayBytes(P) == arrayBytes(Q));
}

TEST(Checkpoint, RoundTripEmptyStateAndNoFlaws) {
    TempDir dir;
    const fs::path file = dir / "empty.ckpt";
    Particles<2> P;
    writeCheckpoint<2>(file, P, {}, CheckpointState{});
    Particles<2> Q = randomParticles<2>(4, 1);
    std::vector<FlawTable> f = sampleFlaws();
    CheckpointState s = sampleState();
    readCheckpoint<2>(file, Q, f, s);
    EXPECT_EQ(Q.size(), 0u);
    Q.forEachArray([](auto& a) { EXPECT_TRUE(a.empty()); });
    EXPECT_TRUE(f.empty());
    EXPECT_EQ(s.time, 0.0);
    EXPECT_EQ(s.steps, 0);
    EXPECT_TRUE(s.numbers.empty());
    EXPECT_TRUE(s.texts.empty());
}

TEST(Checkpoint, MissingFileIsRefused) {
    TempDir dir;
    Particles<1> P;
    std::vector<FlawTable> f;
    CheckpointState s;
    EXPECT_THROW(readCheckpoint<1>(dir / "nope.ckpt", P, f, s), CheckpointError);
    EXPECT_THROW(checkpointDimension(dir / "nope.ckpt"), CheckpointError);
}

TEST_F(CheckpointCorruption, FailedReadLeavesOutputsUntouched) {
    std::string b = bytes_;
    b[b.size() / 2] ^= 0x01;
    writeBytes(bad_, b);
    Particles<2> P = randomParticles<2>(3, 9);
    const auto before = arrayBytes(P);
    std::vector<FlawTable> f(1);
    CheckpointState s;
    s.time = 5;
    EXPECT_THROW(readCheckpoint<2>(bad_, P, f, s), CheckpointError);
    EXPECT_TRUE(arrayBytes(P) == before);
    EXPECT_EQ(f.size(), 1u);
    EXPECT_EQ(s.time, 5);
}

TEST_F(CheckpointCorruption, TruncationIsDetected) {
    // Every size below 64 bytes, then ~200 points spread over the rest, and size - 1.
    std::vector<std::size_t> cuts;
    for (std::size_t k = 0; k < 64; ++k) cuts.push_back(k);
    for (std::size_t k = 0; k < 200; ++k) cuts.push_back(64 + k * (bytes_.size() - 65) / 200);
    cuts.push_back(bytes_.size() - 1);
    for (std::size_t cut : cuts) {
        const std::string msg = readError(bad_, bytes_.substr(0, cut));
        EXPECT_NE(msg.find("truncated"), std::string::npos) << "cut at " << cut << ": " << msg;
        EXPECT_THROW(checkpointDimension(bad_), CheckpointError) << "cut at " << cut;
    }
}

TEST_F(CheckpointCorruption, FlippedBytesFailTheChecksum) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < 300; ++trial) {
        std::string b = bytes_;
        // Anywhere after the fixed header, the checksum itself included.
        const std::size_t pos = kPrefix + rng() % (b.size() - kPrefix);
        b[pos] = static_cast<char>(b[pos] ^ (1u << (rng() % 8)));
        const std::string msg = readError(bad_, b);
        EXPECT_NE(msg.find("checksum mismatch"), std::string::npos) << "byte " << pos << ": " << msg;
    }
}

TEST_F(CheckpointCorruption, WrongMagic) {
    for (std::size_t pos = 0; pos < 8; ++pos) {
        std::string b = bytes_;
        b[pos] = 'x';
        EXPECT_NE(readError(bad_, b).find("bad magic"), std::string::npos);
        try {
            checkpointDimension(bad_);
            ADD_FAILURE() << "accepted bad magic";
        } catch (const CheckpointError& e) {
            EXPECT_NE(e.problem().find("bad magic"), std::string::npos);
        }
    }
    EXPECT_NE(readError(bad_, "hello").find("bad magic"), std::string::npos);
    EXPECT_NE(readError(bad_, "# a toml file\nname = \"x\"\n").find("bad magic"), std::string::npos);
}

TEST_F(CheckpointCorruption, WrongVersion) {
    for (std::uint32_t v : {0u, kCheckpointVersion - 1, kCheckpointVersion + 1, 0x01000000u}) {
        std::string b = bytes_;
        put<std::uint32_t>(b, kOffVersion, v);
        fixup(b);
        const std::string msg = readError(bad_, b);
        EXPECT_NE(msg.find("unsupported format version " + std::to_string(v)), std::string::npos) << msg;
        EXPECT_THROW(checkpointDimension(bad_), CheckpointError);
    }
}

TEST_F(CheckpointCorruption, WrongDimension) {
    // A 2D file read as 1D or 3D.
    Particles<1> P1;
    Particles<3> P3;
    std::vector<FlawTable> f;
    CheckpointState s;
    try {
        readCheckpoint<3>(good_, P3, f, s);
        ADD_FAILURE() << "3D reader accepted a 2D file";
    } catch (const CheckpointError& e) {
        EXPECT_NE(e.problem().find("dimension mismatch: file is 2D, expected 3D"), std::string::npos)
            << e.problem();
    }
    EXPECT_THROW(readCheckpoint<1>(good_, P1, f, s), CheckpointError);
    EXPECT_EQ(checkpointDimension(good_), 2);

    // A recorded dimension that is not 1, 2 or 3, or differs from the reader's.
    for (std::uint32_t d : {0u, 1u, 3u, 4u, 1000u}) {
        std::string b = bytes_;
        put<std::uint32_t>(b, kOffDim, d);
        fixup(b);
        const std::string msg = readError(bad_, b);
        EXPECT_TRUE(msg.find("dimension mismatch") != std::string::npos ||
                    msg.find("invalid dimension") != std::string::npos)
            << d << ": " << msg;
    }
}

TEST_F(CheckpointCorruption, FieldListMismatch) {
    {  // field count
        std::string b = bytes_;
        put<std::uint32_t>(b, kOffFieldCount, get<std::uint32_t>(b, kOffFieldCount) - 1);
        fixup(b);
        const std::string msg = readError(bad_, b);
        EXPECT_NE(msg.find("field list mismatch"), std::string::npos) << msg;
        EXPECT_NE(msg.find("fields"), std::string::npos) << msg;
    }
    {  // first field's name "id" -> "iX"
        std::string b = bytes_;
        ASSERT_EQ(get<std::uint32_t>(b, kOffFirstName), 2u);
        ASSERT_EQ(b.substr(kOffFirstName + 4, 2), "id");
        b[kOffFirstName + 5] = 'X';
        fixup(b);
        const std::string msg = readError(bad_, b);
        EXPECT_NE(msg.find("field list mismatch"), std::string::npos) << msg;
        EXPECT_NE(msg.find("'iX'"), std::string::npos) << msg;
    }
    {  // first field's element size
        std::string b = bytes_;
        const std::size_t off = kOffFirstName + 4 + 2;
        ASSERT_EQ(get<std::uint32_t>(b, off), 8u);
        put<std::uint32_t>(b, off, 4);
        fixup(b);
        const std::string msg = readError(bad_, b);
        EXPECT_NE(msg.find("field list mismatch"), std::string::npos) << msg;
        EXPECT_NE(msg.find("element size"), std::string::npos) << msg;
    }
}

TEST_F(CheckpointCorruption, AbsurdCountsAreBoundedByTheFileSize) {
    // First field's element count set to huge values (with a valid checksum): refused without
    // allocating.
    const std::size_t off = kOffFirstName + 4 + 2 + 4;
    for (std::uint64_t n : {std::uint64_t(1) << 40, std::uint64_t(1) << 61,
                            std::numeric_limits<std::uint64_t>::max()}) {
        std::string b = bytes_;
        put<std::uint64_t>(b, off, n);
        fixup(b);
        const std::string msg = readError(bad_, b);
        EXPECT_NE(msg.find("absurd"), std::string::npos) << msg;
    }
    {  // particle count
        std::string b = bytes_;
        put<std::uint64_t>(b, kPrefix, std::uint64_t(1) << 50);
        fixup(b);
        EXPECT_NE(readError(bad_, b).find("corrupt"), std::string::npos);
    }
    {  // a recorded file size that is absurdly large is "truncated", not an allocation
        std::string b = bytes_;
        put<std::uint64_t>(b, kOffSize, std::numeric_limits<std::uint64_t>::max());
        EXPECT_NE(readError(bad_, b).find("truncated"), std::string::npos);
    }
    {  // trailing garbage
        std::string b = bytes_ + "xyz";
        EXPECT_NE(readError(bad_, b).find("size mismatch"), std::string::npos);
    }
}

TEST_F(CheckpointCorruption, GarbageNeverCrashes) {
    // Random byte strings, random strings behind a valid header, and mutated valid files whose
    // size and checksum are repaired (so the structural parser sees them): every read either
    // succeeds or throws CheckpointError.
    std::mt19937_64 rng(11);
    int accepted = 0, refused = 0;
    auto attempt = [&](const std::string& b) {
        writeBytes(bad_, b);
        Particles<2> P;
        std::vector<FlawTable> f;
        CheckpointState s;
        try {
            readCheckpoint<2>(bad_, P, f, s);
            ++accepted;
        } catch (const CheckpointError&) {
            ++refused;
        } catch (const std::exception& e) {
            ADD_FAILURE() << "unexpected exception type: " << e.what();
        }
        try {
            (void)checkpointDimension(bad_);
        } catch (const CheckpointError&) {
        }
    };
    for (int trial = 0; trial < 1500; ++trial) {  // pure garbage
        std::string b(rng() % 300, '\0');
        for (auto& ch : b) ch = static_cast<char>(rng());
        attempt(b);
    }
    for (int trial = 0; trial < 1500; ++trial) {  // valid prefix, garbage body, valid checksum
        std::string b = bytes_.substr(0, kPrefix + rng() % 64);
        const std::size_t extra = rng() % 400;
        for (std::size_t k = 0; k < extra; ++k) b.push_back(static_cast<char>(rng()));
        fixup(b);
        attempt(b);
    }
    for (int trial = 0; trial < 1500; ++trial) {  // mutated valid file, repaired checksum
        std::string b = bytes_;
        const int edits = 1 + static_cast<int>(rng() % 4);
        for (int k = 0; k < edits; ++k) {
            const std::size_t pos = kPrefix + rng() % (b.size() - kPrefix - 8);
            switch (rng() % 4) {
                case 0: b[pos] = static_cast<char>(rng()); break;
                case 1: b[pos] = static_cast<char>(0xff); break;
                case 2: b.erase(pos, 1 + rng() % 16); break;
                default: b.insert(pos, std::string(1 + rng() % 16, static_cast<char>(rng()))); break;
            }
            if (b.size() < kPrefix + 16) break;
        }
        fixup(b);
        attempt(b);
    }
    EXPECT_EQ(accepted + refused, 4500);
    EXPECT_GT(refused, 3000);
}

// Gauge rows of a checkpoint written before the gauges recorded sxz and syz (15 columns) continue
// as 17-column rows with those two "nan" (not recorded); current rows are left as they are.
TEST(GaugeRows, OldRowsGetEmptyShearColumns) {
    const std::string old = "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14\n1e-6,1,2,3,4,5,6,7,8,9,10,11,12,13,0.5\n";
    EXPECT_EQ(gaugeRowsWithShear(old),
              "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,nan,nan\n1e-6,1,2,3,4,5,6,7,8,9,10,11,12,13,0.5,nan,nan\n");
    const std::string current = "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16\n";
    EXPECT_EQ(gaugeRowsWithShear(current), current);
    EXPECT_EQ(gaugeRowsWithShear(""), "");
    std::string header(kGaugeHeader);
    EXPECT_EQ(std::count(header.begin(), header.end(), ','), 16);
}
