// libFuzzer target: readCheckpoint<2> on arbitrary bytes (tools/fuzz.sh builds and runs it).
// Each input is read twice: as given, and with its recorded size and checksum repaired, so that
// the fuzzer also reaches the structural parser behind the checksum. The only acceptable
// outcomes are success or blastsph::CheckpointError (the documented contract); any other
// exception, a crash or a sanitizer report is a finding.
// With BLASTSPH_FUZZ_SEED_DIR set, LLVMFuzzerInitialize writes a few valid checkpoints there to
// seed the corpus.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "io/Checkpoint.hpp"

namespace fs = std::filesystem;
using namespace blastsph;

namespace {

fs::path scratchFile() {
    static const fs::path p =
        fs::temp_directory_path() / ("blastsph_fuzz_checkpoint_" + std::to_string(::getpid()) + ".ckpt");
    return p;
}

void writeRaw(const fs::path& p, const std::uint8_t* data, std::size_t size) {
    std::remove(p.c_str());  // a fresh file: in-place truncation can force a slow flush
    std::FILE* f = std::fopen(p.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
}

void tryRead(const std::uint8_t* data, std::size_t size) {
    const fs::path file = scratchFile();
    writeRaw(file, data, size);
    Particles<2> P;
    std::vector<FlawTable> flaws;
    CheckpointState state;
    try {
        readCheckpoint<2>(file, P, flaws, state);
    } catch (const CheckpointError&) {
    } catch (const std::exception& e) {
        std::fprintf(stderr, "readCheckpoint threw a non-CheckpointError: %s\n", e.what());
        std::abort();
    }
    try {
        (void)checkpointDimension(file);
    } catch (const CheckpointError&) {
    } catch (const std::exception& e) {
        std::fprintf(stderr, "checkpointDimension threw a non-CheckpointError: %s\n", e.what());
        std::abort();
    }
}

template <int D>
void writeSeed(const fs::path& dir, const std::string& name, std::size_t n, bool withState) {
    Particles<D> P;
    P.resize(n);
    double k = 0.5;
    P.forEachArray([&](auto& a) {
        using T = typename std::decay_t<decltype(a)>::value_type;
        for (auto& el : a) {
            if constexpr (std::is_arithmetic_v<T>) el = static_cast<T>(k);
            else el.setConstant(k);
            k += 1.0;
        }
    });
    std::vector<FlawTable> flaws;
    CheckpointState s;
    if (withState) {
        flaws.emplace_back();
        flaws.emplace_back(std::vector<std::size_t>{0, 1, 3}, std::vector<double>{1e-4, 2e-4, 3e-4});
        s.time = 1e-5;
        s.dt = 1e-8;
        s.steps = 1000;
        s.numbers = {{"next_snapshot", 3}};
        s.texts = {{"pvd", "<DataSet timestep=\"0\" file=\"a.vtu\"/>"}, {"gauges.csv", "t,p\n0,1\n"}};
    }
    writeCheckpoint<D>(dir / name, P, flaws, s);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    if (const char* dir = std::getenv("BLASTSPH_FUZZ_SEED_DIR")) {
        fs::create_directories(dir);
        writeSeed<2>(dir, "seed_2d_empty.ckpt", 0, false);
        writeSeed<2>(dir, "seed_2d_n1.ckpt", 1, true);
        writeSeed<2>(dir, "seed_2d_n2.ckpt", 2, true);
        writeSeed<1>(dir, "seed_1d_n1.ckpt", 1, true);
        writeSeed<3>(dir, "seed_3d_n1.ckpt", 1, false);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    tryRead(data, size);
    // The same bytes with a consistent size field and checksum (layout in Checkpoint.hpp).
    constexpr std::size_t kSizeOffset = 16, kMin = 32;
    if (size >= kMin) {
        std::vector<std::uint8_t> fixed(data, data + size);
        const std::uint64_t total = size;
        std::memcpy(fixed.data() + kSizeOffset, &total, 8);
        const std::uint64_t h = checkpointHash64(fixed.data(), size - 8);
        std::memcpy(fixed.data() + size - 8, &h, 8);
        tryRead(fixed.data(), fixed.size());
    }
    return 0;
}
