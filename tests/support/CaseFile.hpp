// Test files left behind by none: a test's case file, written to its temporary folder
// (::testing::TempDir()), is read once and removed, and an output folder there is removed when
// the scope that uses it ends, also when the test fails or the reader throws.
#pragma once
#include <filesystem>
#include <string>
#include <system_error>
#include <utility>

#include "io/CaseSpec.hpp"

namespace blastsph::test {

/// Removes `path` (a file or a folder with its contents) when it goes out of scope.
struct RemovedAtScopeEnd {
    explicit RemovedAtScopeEnd(std::filesystem::path p) : path(std::move(p)) {}
    RemovedAtScopeEnd(const RemovedAtScopeEnd&) = delete;
    RemovedAtScopeEnd& operator=(const RemovedAtScopeEnd&) = delete;
    ~RemovedAtScopeEnd() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    std::filesystem::path path;
};

inline CaseSpec readCaseAndRemove(const std::filesystem::path& file) {
    const RemovedAtScopeEnd removed{file};
    return readCase(file);
}

}  // namespace blastsph::test
