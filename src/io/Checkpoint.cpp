// Binary checkpoint files (layout in Checkpoint.hpp).
#include "io/Checkpoint.hpp"

#include <bit>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <string_view>
#include <type_traits>

#include "io/AtomicFile.hpp"

namespace blastsph {

// The raw-bytes layout below is little-endian; a big-endian port would need byte swapping here.
static_assert(std::endian::native == std::endian::little, "checkpoint I/O assumes a little-endian host");
static_assert(sizeof(double) == 8 && std::numeric_limits<double>::is_iec559);

namespace {

constexpr char kMagic[8] = {'B', 'L', 'A', 'S', 'T', 'S', 'P', 'H'};
constexpr std::size_t kPrefixSize = 24;  // magic, version, dimension, file size
constexpr std::size_t kChecksumSize = 8;

// ---------------------------------------------------------------------------------------------
// Field table: one entry per array of Particles<D>::forEachArray, in the same order. The kind is
// checked against the visited array's element type at run time (checkFieldTable), so adding,
// removing or reordering arrays in Particles.hpp without updating this table is caught by the
// first checkpoint read/write (and by test_checkpoint).

enum class Kind { I64, I32, F64, U8, Vec, Tensor, Mat3 };

struct FieldInfo {
    const char* name;
    Kind kind;
};

constexpr FieldInfo kFields[] = {
    // identity and constants
    {"id", Kind::I64},
    {"material", Kind::I32},
    {"mass", Kind::F64},
    {"rho0", Kind::F64},
    {"h0", Kind::F64},
    {"spacing", Kind::F64},
    {"burnTime", Kind::F64},
    {"burnInterval", Kind::F64},
    {"flawSlot", Kind::I32},
    {"flawStrength", Kind::F64},
    {"body", Kind::I32},
    // evolved state
    {"x", Kind::Vec},
    {"v", Kind::Vec},
    {"rho", Kind::F64},
    {"e", Kind::F64},
    {"alpha", Kind::F64},
    {"S", Kind::Mat3},
    {"damage", Kind::F64},
    {"damageRoot", Kind::F64},
    {"plasticStrain", Kind::F64},
    {"peakSpeed", Kind::F64},
    // leapfrog half-step copies
    {"vHalf", Kind::Vec},
    {"rhoHalf", Kind::F64},
    {"eHalf", Kind::F64},
    {"alphaHalf", Kind::F64},
    {"damageRootHalf", Kind::F64},
    {"SHalf", Kind::Mat3},
    // derived state
    {"h", Kind::F64},
    {"p", Kind::F64},
    {"c", Kind::F64},
    {"burnFraction", Kind::F64},
    {"sigmaOverRho2", Kind::Tensor},
    {"artificialStress", Kind::Tensor},
    {"stress", Kind::Mat3},
    {"interfaceSigmaOverRho2", Kind::Tensor},
    {"touchesRock", Kind::U8},
    // time derivatives
    {"dvdt", Kind::Vec},
    {"xsph", Kind::Vec},
    {"drhodt", Kind::F64},
    {"dedt", Kind::F64},
    {"dalphadt", Kind::F64},
    {"ddamageRootdt", Kind::F64},
    {"divv", Kind::F64},
    {"gradv", Kind::Tensor},
    {"dSdt", Kind::Mat3},
};
constexpr std::size_t kNumFields = std::size(kFields);
constexpr std::size_t fieldIndex(std::string_view name) {
    for (std::size_t i = 0; i < kNumFields; ++i)
        if (name == kFields[i].name) return i;
    return kNumFields;
}
constexpr std::size_t kFieldX = fieldIndex("x");  // Particles::size() is x.size()
static_assert(kFieldX < kNumFields);

template <class T>
struct IsEigen : std::false_type {};
template <int R, int C, int O, int MR, int MC>
struct IsEigen<Eigen::Matrix<double, R, C, O, MR, MC>> : std::true_type {};

template <int D, class T>
bool kindMatches(Kind k) {
    switch (k) {
        case Kind::I64: return std::is_same_v<T, std::int64_t>;
        case Kind::I32: return std::is_same_v<T, int>;
        case Kind::F64: return std::is_same_v<T, double>;
        case Kind::U8: return std::is_same_v<T, std::uint8_t>;
        case Kind::Vec: return std::is_same_v<T, typename Dim<D>::Vec>;
        case Kind::Tensor: return std::is_same_v<T, typename Dim<D>::Tensor>;
        case Kind::Mat3: return std::is_same_v<T, Mat3>;
    }
    return false;
}

/// Bytes of one element as stored in the file.
template <class T>
constexpr std::size_t elementSize() {
    if constexpr (std::is_arithmetic_v<T>) {
        return sizeof(T);
    } else {
        static_assert(IsEigen<T>::value, "checkpoint: unsupported Particles array element type");
        static_assert(T::SizeAtCompileTime > 0);
        static_assert(sizeof(T) == sizeof(double) * T::SizeAtCompileTime, "Eigen matrix with padding");
        return sizeof(double) * T::SizeAtCompileTime;
    }
}

/// Verifies, once per dimension, that kFields matches forEachArray (count and element types).
template <int D>
void checkFieldTable() {
    static const bool ok = [] {
        Particles<D> P;
        std::size_t i = 0;
        bool good = true;
        P.forEachArray([&](auto& a) {
            using T = typename std::decay_t<decltype(a)>::value_type;
            if (i < kNumFields && !kindMatches<D, T>(kFields[i].kind)) good = false;
            ++i;
        });
        if (i != kNumFields || !good)
            throw std::logic_error("checkpoint field table in Checkpoint.cpp is out of date with "
                                   "Particles<" + std::to_string(D) + ">::forEachArray (" +
                                   std::to_string(i) + " arrays, " + std::to_string(kNumFields) +
                                   " names" + (good ? "" : ", element type mismatch") + ")");
        return true;
    }();
    (void)ok;
}

// ---------------------------------------------------------------------------------------------
// XXH64 (Yann Collet's xxHash, 64-bit variant, seed 0), written from the published algorithm.

constexpr std::uint64_t P1 = 0x9E3779B185EBCA87ULL;
constexpr std::uint64_t P2 = 0xC2B2AE3D27D4EB4FULL;
constexpr std::uint64_t P3 = 0x165667B19E3779F9ULL;
constexpr std::uint64_t P4 = 0x85EBCA77C2B2AE63ULL;
constexpr std::uint64_t P5 = 0x27D4EB2F165667C5ULL;

inline std::uint64_t load64(const unsigned char* p) {
    std::uint64_t v;
    std::memcpy(&v, p, 8);
    return v;
}
inline std::uint32_t load32(const unsigned char* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}
inline std::uint64_t xxRound(std::uint64_t acc, std::uint64_t in) {
    acc += in * P2;
    acc = std::rotl(acc, 31);
    return acc * P1;
}
inline std::uint64_t xxMerge(std::uint64_t acc, std::uint64_t v) {
    acc ^= xxRound(0, v);
    return acc * P1 + P4;
}

// ---------------------------------------------------------------------------------------------
// Serialisation.

class Writer {
public:
    explicit Writer(std::size_t reserve) { buf_.reserve(reserve); }
    void bytes(const void* p, std::size_t n) {
        if (n > 0) buf_.append(static_cast<const char*>(p), n);  // p may be null when n == 0
    }
    template <class T>
    void pod(T v) {
        static_assert(std::is_arithmetic_v<T>);
        bytes(&v, sizeof v);
    }
    void u32(std::uint32_t v) { pod(v); }
    void u64(std::uint64_t v) { pod(v); }
    void i64(std::int64_t v) { pod(v); }
    void f64(double v) { pod(v); }
    void str32(std::string_view s) {
        u32(static_cast<std::uint32_t>(s.size()));
        bytes(s.data(), s.size());
    }
    void str(std::string_view s) {
        u64(s.size());
        bytes(s.data(), s.size());
    }
    std::string& buffer() { return buf_; }

private:
    std::string buf_;
};

class Reader {
public:
    Reader(const std::filesystem::path& file, const unsigned char* p, std::size_t n)
        : file_(file), p_(p), left_(n) {}

    [[noreturn]] void fail(const std::string& problem) const { throw CheckpointError(file_, problem); }

    std::size_t left() const { return left_; }

    const unsigned char* take(std::size_t n, const char* what) {
        if (n > left_)
            fail(std::string("corrupt: ") + what + " needs " + std::to_string(n) + " bytes, only " +
                 std::to_string(left_) + " remain");
        const unsigned char* p = p_;
        p_ += n;
        left_ -= n;
        return p;
    }
    template <class T>
    T pod(const char* what) {
        T v;
        std::memcpy(&v, take(sizeof v, what), sizeof v);
        return v;
    }
    std::uint32_t u32(const char* what) { return pod<std::uint32_t>(what); }
    std::uint64_t u64(const char* what) { return pod<std::uint64_t>(what); }
    std::int64_t i64(const char* what) { return pod<std::int64_t>(what); }
    double f64(const char* what) { return pod<double>(what); }

    /// A count of items of at least minItemBytes each: bounded by the remaining bytes.
    std::uint64_t count(const char* what, std::size_t minItemBytes) {
        const std::uint64_t n = u64(what);
        if (minItemBytes > 0 && n > left_ / minItemBytes)
            fail(std::string("corrupt: absurd ") + what + " " + std::to_string(n) + " (only " +
                 std::to_string(left_) + " bytes remain)");
        return n;
    }
    std::string str(const char* what) {
        const std::uint64_t n = count(what, 1);
        const unsigned char* p = take(n, what);
        return std::string(reinterpret_cast<const char*>(p), n);
    }

private:
    const std::filesystem::path& file_;
    const unsigned char* p_;
    std::size_t left_;
};

template <class T>
void writeArray(Writer& w, const std::vector<T>& a) {
    if constexpr (std::is_arithmetic_v<T>) {
        w.bytes(a.data(), a.size() * sizeof(T));
    } else {
        for (const T& m : a) w.bytes(m.data(), elementSize<T>());
    }
}

template <class T>
void readArray(Reader& r, std::vector<T>& a, std::size_t n, const char* name) {
    const unsigned char* p = r.take(n * elementSize<T>(), name);  // n bounded by the caller
    a.resize(n);
    if constexpr (std::is_arithmetic_v<T>) {
        if (n > 0) std::memcpy(a.data(), p, n * sizeof(T));
    } else {
        for (std::size_t i = 0; i < n; ++i) std::memcpy(a[i].data(), p + i * elementSize<T>(), elementSize<T>());
    }
}

std::string readWholeFile(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw CheckpointError(file, "file not found");
    if (!std::filesystem::is_regular_file(file, ec)) throw CheckpointError(file, "not a regular file");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw CheckpointError(file, std::string("cannot open: ") + std::strerror(errno));
    std::string data;
    const auto size = std::filesystem::file_size(file, ec);
    if (!ec) data.reserve(size);
    char chunk[1 << 16];
    while (in) {
        in.read(chunk, sizeof chunk);
        data.append(chunk, static_cast<std::size_t>(in.gcount()));
    }
    if (in.bad()) throw CheckpointError(file, "read error");
    return data;
}

/// Checks magic, version and dimension (against expectDim unless it is 0) from the first bytes,
/// and the recorded total size against the actual size. Returns the recorded dimension.
int checkPrefix(const std::filesystem::path& file, const unsigned char* p, std::size_t avail,
                std::uint64_t actualSize, int expectDim) {
    if (std::memcmp(p, kMagic, std::min<std::size_t>(avail, sizeof kMagic)) != 0)
        throw CheckpointError(file, "bad magic (not a blastsph checkpoint file)");
    if (avail < kPrefixSize)
        throw CheckpointError(file, "truncated: file has " + std::to_string(actualSize) +
                                        " bytes, shorter than the " + std::to_string(kPrefixSize) +
                                        "-byte header");
    const std::uint32_t version = load32(p + 8);
    if (version != kCheckpointVersion)
        throw CheckpointError(file, "unsupported format version " + std::to_string(version) +
                                        " (this build reads version " +
                                        std::to_string(kCheckpointVersion) + ")");
    const std::uint32_t dim = load32(p + 12);
    if (dim < 1 || dim > 3) throw CheckpointError(file, "invalid dimension " + std::to_string(dim));
    if (expectDim != 0 && static_cast<int>(dim) != expectDim)
        throw CheckpointError(file, "dimension mismatch: file is " + std::to_string(dim) +
                                        "D, expected " + std::to_string(expectDim) + "D");
    const std::uint64_t declared = load64(p + 16);
    if (actualSize < declared)
        throw CheckpointError(file, "truncated: file has " + std::to_string(actualSize) +
                                        " bytes, header says " + std::to_string(declared));
    if (actualSize > declared)
        throw CheckpointError(file, "size mismatch: file has " + std::to_string(actualSize) +
                                        " bytes, header says " + std::to_string(declared) +
                                        " (trailing data or corrupt header)");
    if (declared < kPrefixSize + kChecksumSize)
        throw CheckpointError(file, "corrupt: absurd file size " + std::to_string(declared) + " in header");
    return static_cast<int>(dim);
}

}  // namespace

CheckpointError::CheckpointError(const std::filesystem::path& file, const std::string& problem)
    : std::runtime_error("checkpoint '" + file.string() + "': " + problem), file_(file), problem_(problem) {}

const std::vector<std::string>& checkpointFieldNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const auto& f : kFields) n.emplace_back(f.name);
        return n;
    }();
    return names;
}

std::uint64_t checkpointHash64(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    const unsigned char* const end = p + size;
    std::uint64_t h;
    if (size >= 32) {
        std::uint64_t v1 = P1 + P2, v2 = P2, v3 = 0, v4 = 0 - P1;
        const unsigned char* const limit = end - 32;
        do {
            v1 = xxRound(v1, load64(p));
            v2 = xxRound(v2, load64(p + 8));
            v3 = xxRound(v3, load64(p + 16));
            v4 = xxRound(v4, load64(p + 24));
            p += 32;
        } while (p <= limit);
        h = std::rotl(v1, 1) + std::rotl(v2, 7) + std::rotl(v3, 12) + std::rotl(v4, 18);
        h = xxMerge(h, v1);
        h = xxMerge(h, v2);
        h = xxMerge(h, v3);
        h = xxMerge(h, v4);
    } else {
        h = P5;
    }
    h += static_cast<std::uint64_t>(size);
    while (end - p >= 8) {
        h ^= xxRound(0, load64(p));
        h = std::rotl(h, 27) * P1 + P4;
        p += 8;
    }
    if (end - p >= 4) {
        h ^= static_cast<std::uint64_t>(load32(p)) * P1;
        h = std::rotl(h, 23) * P2 + P3;
        p += 4;
    }
    while (p < end) {
        h ^= static_cast<std::uint64_t>(*p) * P5;
        h = std::rotl(h, 11) * P1;
        ++p;
    }
    h ^= h >> 33;
    h *= P2;
    h ^= h >> 29;
    h *= P3;
    h ^= h >> 32;
    return h;
}

template <int D>
void writeCheckpoint(const std::filesystem::path& file, const Particles<D>& particles,
                     const std::vector<FlawTable>& flaws, const CheckpointState& state) {
    checkFieldTable<D>();
    // forEachArray is non-const; the lambdas below only read.
    auto& P = const_cast<Particles<D>&>(particles);

    std::size_t dataBytes = 0;
    P.forEachArray([&](auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        dataBytes += a.size() * elementSize<T>();
    });
    std::size_t extraBytes = 64;
    for (const auto& [k, v] : state.numbers) extraBytes += 16 + k.size();
    for (const auto& [k, v] : state.texts) extraBytes += 16 + k.size() + v.size();
    for (const auto& t : flaws) extraBytes += 16 + 8 * (t.offsets().size() + t.strains().size());

    Writer w(kPrefixSize + 16 + kNumFields * 48 + dataBytes + extraBytes);
    w.bytes(kMagic, sizeof kMagic);
    w.u32(kCheckpointVersion);
    w.u32(static_cast<std::uint32_t>(D));
    w.u64(0);  // total size, patched below
    w.u64(P.size());
    w.u32(static_cast<std::uint32_t>(kNumFields));
    std::size_t i = 0;
    P.forEachArray([&](auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        w.str32(kFields[i++].name);
        w.u32(static_cast<std::uint32_t>(elementSize<T>()));
        w.u64(a.size());
    });
    P.forEachArray([&](auto& a) { writeArray(w, a); });

    w.f64(state.time);
    w.f64(state.dt);
    w.i64(static_cast<std::int64_t>(state.steps));
    w.u64(state.numbers.size());
    for (const auto& [k, v] : state.numbers) {
        w.str(k);
        w.f64(v);
    }
    w.u64(state.texts.size());
    for (const auto& [k, v] : state.texts) {
        w.str(k);
        w.str(v);
    }

    w.u64(flaws.size());
    for (const auto& t : flaws) {
        w.u64(t.offsets().size());
        for (std::size_t o : t.offsets()) w.u64(o);
        w.u64(t.strains().size());
        w.bytes(t.strains().data(), t.strains().size() * sizeof(double));
    }

    std::string& buf = w.buffer();
    const std::uint64_t total = buf.size() + kChecksumSize;
    std::memcpy(buf.data() + 16, &total, 8);
    w.u64(checkpointHash64(buf.data(), buf.size()));
    writeFileAtomically(file, buf);
}

template <int D>
void readCheckpoint(const std::filesystem::path& file, Particles<D>& particles,
                    std::vector<FlawTable>& flaws, CheckpointState& state) {
    checkFieldTable<D>();
    const std::string data = readWholeFile(file);
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    checkPrefix(file, bytes, data.size(), data.size(), D);

    const std::size_t body = data.size() - kChecksumSize;
    const std::uint64_t stored = load64(bytes + body);
    const std::uint64_t actual = checkpointHash64(bytes, body);
    if (stored != actual)
        throw CheckpointError(file, "checksum mismatch (file is corrupt)");

    Reader r(file, bytes + kPrefixSize, body - kPrefixSize);
    const std::uint64_t n = r.u64("particle count");
    const std::uint32_t nFields = r.u32("field count");
    if (nFields != kNumFields)
        r.fail("field list mismatch: file has " + std::to_string(nFields) + " fields, this build has " +
               std::to_string(kNumFields));

    // Field table, checked against this build's before any data is read.
    std::vector<std::uint64_t> counts(kNumFields);
    std::uint64_t dataBytes = 0;
    {
        std::size_t i = 0;
        Particles<D> probe;
        probe.forEachArray([&](auto& a) {
            using T = typename std::decay_t<decltype(a)>::value_type;
            const std::uint32_t len = r.u32("field name length");
            const unsigned char* nm = r.take(len, "field name");
            const std::string_view name(reinterpret_cast<const char*>(nm), len);
            const std::uint32_t esize = r.u32("field element size");
            const std::uint64_t cnt = r.u64("field element count");
            if (name != kFields[i].name)
                r.fail("field list mismatch: field " + std::to_string(i) + " is '" + std::string(name) +
                       "', expected '" + kFields[i].name + "'");
            if (esize != elementSize<T>())
                r.fail("field list mismatch: field '" + std::string(name) + "' has element size " +
                       std::to_string(esize) + ", expected " + std::to_string(elementSize<T>()));
            if (cnt > r.left() / esize)
                r.fail("corrupt: absurd element count " + std::to_string(cnt) + " of field '" +
                       std::string(name) + "'");
            counts[i++] = cnt;
            dataBytes += cnt * esize;
        });
        if (dataBytes > r.left())
            r.fail("corrupt: field data needs " + std::to_string(dataBytes) + " bytes, only " +
                   std::to_string(r.left()) + " remain");
        if (counts[kFieldX] != n)
            r.fail("corrupt: particle count " + std::to_string(n) + " differs from the size of 'x'");
    }

    Particles<D> P;
    {
        std::size_t i = 0;
        P.forEachArray([&](auto& a) {
            readArray(r, a, counts[i], kFields[i].name);
            ++i;
        });
    }

    CheckpointState S;
    S.time = r.f64("time");
    S.dt = r.f64("dt");
    S.steps = static_cast<long>(r.i64("steps"));
    const std::uint64_t nNumbers = r.count("number of numeric entries", 16);
    S.numbers.reserve(nNumbers);
    for (std::uint64_t k = 0; k < nNumbers; ++k) {
        std::string key = r.str("numeric key");
        S.numbers.emplace_back(std::move(key), r.f64("numeric value"));
    }
    const std::uint64_t nTexts = r.count("number of text entries", 16);
    S.texts.reserve(nTexts);
    for (std::uint64_t k = 0; k < nTexts; ++k) {
        std::string key = r.str("text key");
        S.texts.emplace_back(std::move(key), r.str("text value"));
    }

    std::vector<FlawTable> F;
    const std::uint64_t nTables = r.count("number of flaw tables", 16);
    F.reserve(nTables);
    for (std::uint64_t k = 0; k < nTables; ++k) {
        const std::uint64_t nOff = r.count("flaw-table offset count", 8);
        std::vector<std::size_t> offsets(nOff);
        for (auto& o : offsets) o = r.u64("flaw-table offset");
        const std::uint64_t nStrain = r.count("flaw-table strain count", 8);
        std::vector<double> strains(nStrain);
        if (nStrain > 0) std::memcpy(strains.data(), r.take(nStrain * 8, "flaw-table strains"), nStrain * 8);
        if (nOff == 0 && nStrain == 0) {
            F.emplace_back();  // default-constructed (empty) table
            continue;
        }
        // Validate the offsets here: FlawTable's constructor checks sortedness of each
        // particle's range before it has seen that every offset lies within the strains.
        if (nOff == 0 || offsets.front() != 0 || offsets.back() != nStrain)
            r.fail("corrupt flaw table " + std::to_string(k) + ": offsets must start at 0 and end at " +
                   std::to_string(nStrain));
        for (std::size_t j = 0; j + 1 < offsets.size(); ++j)
            if (offsets[j + 1] < offsets[j])
                r.fail("corrupt flaw table " + std::to_string(k) + ": offsets decrease");
        try {
            F.emplace_back(std::move(offsets), std::move(strains));
        } catch (const std::invalid_argument& e) {
            r.fail("corrupt flaw table " + std::to_string(k) + ": " + e.what());
        }
    }
    if (r.left() != 0)
        r.fail("corrupt: " + std::to_string(r.left()) + " unexpected bytes before the checksum");

    particles = std::move(P);
    flaws = std::move(F);
    state = std::move(S);
}

int checkpointDimension(const std::filesystem::path& file) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) throw CheckpointError(file, "file not found");
    if (!std::filesystem::is_regular_file(file, ec)) throw CheckpointError(file, "not a regular file");
    const auto size = std::filesystem::file_size(file, ec);
    if (ec) throw CheckpointError(file, "cannot determine size: " + ec.message());
    std::ifstream in(file, std::ios::binary);
    if (!in) throw CheckpointError(file, std::string("cannot open: ") + std::strerror(errno));
    unsigned char prefix[kPrefixSize] = {};
    in.read(reinterpret_cast<char*>(prefix), kPrefixSize);
    return checkPrefix(file, prefix, static_cast<std::size_t>(in.gcount()), size, 0);
}

#define BLASTSPH_INSTANTIATE_CHECKPOINT(D)                                                          \
    template void writeCheckpoint<D>(const std::filesystem::path&, const Particles<D>&,            \
                                     const std::vector<FlawTable>&, const CheckpointState&);       \
    template void readCheckpoint<D>(const std::filesystem::path&, Particles<D>&,                   \
                                    std::vector<FlawTable>&, CheckpointState&);
BLASTSPH_INSTANTIATE_CHECKPOINT(1)
BLASTSPH_INSTANTIATE_CHECKPOINT(2)
BLASTSPH_INSTANTIATE_CHECKPOINT(3)
#undef BLASTSPH_INSTANTIATE_CHECKPOINT

}  // namespace blastsph
