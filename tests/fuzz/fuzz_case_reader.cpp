// libFuzzer target: readCase on arbitrary bytes written to a temporary .toml file (tools/fuzz.sh
// builds and runs it). blastsph::InputError (the message names file, line and key) is the expected
// outcome of bad input; any other exception, a crash, a sanitizer report, a timeout or an
// out-of-memory is a finding.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "core/Error.hpp"
#include "io/CaseSpec.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& scratchFile() {
    static const fs::path p = [] {
        const fs::path dir = fs::temp_directory_path() / ("blastsph_fuzz_case_" + std::to_string(::getpid()));
        fs::create_directories(dir);
        return dir / "case.toml";
    }();
    return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fs::path& file = scratchFile();
    std::remove(file.c_str());  // a fresh file: in-place truncation can force a slow flush
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
    try {
        (void)blastsph::readCase(file);
    } catch (const blastsph::InputError&) {
    } catch (const std::exception& e) {
        std::fprintf(stderr, "readCase threw a non-InputError: %s\n", e.what());
        std::abort();
    }
    return 0;
}
