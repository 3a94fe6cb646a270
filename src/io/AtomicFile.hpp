// Atomic file output: a file is written to a temporary in the same directory, flushed to disk
// (fsync) and renamed over the target, so readers (ParaView, a restart) never see a half-written
// file. Used by all output writers (VTK XML files, see Vtu.hpp). Several small files (the gauges)
// can share one flush to disk.
#pragma once
#include <filesystem>
#include <string_view>
#include <vector>

namespace blastsph {

/// Writes `content` to `path` atomically: writes `path` + ".tmp.<pid>", fsyncs it, renames it over
/// `path`. Throws std::runtime_error naming the path (and strerror) on any failure; no temporary is
/// left behind on failure. The parent directory must exist.
void writeFileAtomically(const std::filesystem::path& path, std::string_view content);

/// One file of writeFilesAtomically: its content is the parts, one after the other.
struct AtomicWrite {
    std::filesystem::path path;
    std::vector<std::string_view> parts;
};

/// Writes each file as writeFileAtomically does (each ends with its old or its new content, never a
/// mix), with one flush to disk for all of them (syncfs) and one per folder for the renames,
/// instead of two per file: a hundred gauges cost two flushes, not two hundred. All temporaries are
/// written before any is renamed; a failure then removes them all and throws naming the file.
void writeFilesAtomically(const std::vector<AtomicWrite>& files);

/// Checks that `dir` can be created and written: creates it (and parents) if missing, writes and
/// removes a probe file. Throws std::runtime_error naming the directory otherwise.
void ensureWritableDirectory(const std::filesystem::path& dir);

}  // namespace blastsph
