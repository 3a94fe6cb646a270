// An exclusive lock on a run's output folder for the length of the run, so that two runs never
// write into one folder at once (each would clear, number and overwrite the other's files).
// POSIX flock(2) on DIR/.blastsph.lock: the lock goes with the process, so a killed run leaves
// no stale lock. While it holds the lock, a run keeps one line in the file naming its process,
// host and start time, which a refused run quotes; the line is removed when the lock is released
// (a killed run leaves it behind, but it is only ever read from a file whose lock is held).
#pragma once
#include <filesystem>
#include <string>

namespace blastsph {

class DirectoryLock {
public:
    /// Takes the lock on `dir` (which must exist). Throws std::runtime_error naming the folder
    /// and, where it is recorded, the holding process when another process holds it. Where the lock
    /// file cannot be made or the file system has no locks (some network or FUSE file systems), the
    /// run goes on unlocked: warning() says why.
    explicit DirectoryLock(const std::filesystem::path& dir);
    /// Empty when the lock is held; otherwise why it is not (for a warning).
    const std::string& warning() const { return warning_; }
    ~DirectoryLock();
    DirectoryLock(const DirectoryLock&) = delete;
    DirectoryLock& operator=(const DirectoryLock&) = delete;

    /// The lock file's name in the folder.
    static constexpr const char* kFileName = ".blastsph.lock";

private:
    int fd_ = -1;
    std::string warning_;
};

}  // namespace blastsph
