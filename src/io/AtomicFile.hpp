// Atomic file output: a file is written to a temporary in the same directory, flushed to disk
// (fsync) and renamed over the target, so readers (ParaView, a restart) never see a half-written
// file. Used by all output writers (VTK XML files, see Vtu.hpp).
#pragma once
#include <filesystem>
#include <string_view>

namespace blastsph {

/// Writes `content` to `path` atomically: writes `path` + ".tmp.<pid>", fsyncs it, renames it over
/// `path`. Throws std::runtime_error naming the path (and strerror) on any failure; no temporary is
/// left behind on failure. The parent directory must exist.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// Checks that `dir` can be created and written: creates it (and parents) if missing, writes and
/// removes a probe file. Throws std::runtime_error naming the directory otherwise.
void ensureWritableDirectory(const std::filesystem::path& dir);

}  // namespace blastsph
