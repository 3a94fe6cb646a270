// Atomic file output (see AtomicFile.hpp): temporary file + fsync + rename (POSIX); for several
// files one syncfs (Linux) before the renames.
#include "io/AtomicFile.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <system_error>
#include <unistd.h>

namespace blastsph {
namespace {

[[noreturn]] void fail(const std::string& what, const std::filesystem::path& path, int err) {
    throw std::runtime_error(what + " '" + path.string() + "': " + std::strerror(err));
}

// Writes all of `content` to fd; returns 0 or the errno of the failure.
int writeAll(int fd, std::string_view content) {
    const char* p = content.data();
    std::size_t left = content.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            return errno;
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    return 0;
}

// The temporary that `path` is written to before the rename.
std::filesystem::path temporaryOf(const std::filesystem::path& path) {
    std::filesystem::path tmp = path;
    tmp += ".tmp." + std::to_string(::getpid());
    return tmp;
}

// Writes the parts, one after the other, to the temporary of `path` and closes it, flushed to disk
// first when `flush`; returns the temporary. On failure removes it and throws naming the temporary
// (cannot create) or `path`.
std::filesystem::path writeTemporary(const std::filesystem::path& path, const std::vector<std::string_view>& parts,
                                     bool flush) {
    const std::filesystem::path tmp = temporaryOf(path);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail("cannot create file", tmp, errno);

    int err = 0;
    for (std::size_t i = 0; i < parts.size() && err == 0; ++i) err = writeAll(fd, parts[i]);
    const char* what = "cannot write file";
    if (err == 0 && flush && ::fsync(fd) != 0) {
        err = errno;
        what = "cannot flush file";
    }
    if (::close(fd) != 0 && err == 0) {
        err = errno;
        what = "cannot close file";
    }
    if (err != 0) {
        ::unlink(tmp.c_str());
        fail(what, path, err);
    }
    return tmp;
}

// Renames the temporary of `path` onto it; removes the temporary and throws naming `path` on failure.
void renameOnto(const std::filesystem::path& tmp, const std::filesystem::path& path) {
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        fail("cannot rename temporary file onto", path, err);
    }
}

std::filesystem::path folderOf(const std::filesystem::path& path) {
    return path.has_parent_path() ? path.parent_path() : ".";
}

// Makes the renames in `folder` durable; failure here does not affect the files' content.
void syncFolder(const std::filesystem::path& folder) {
    const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        ::fsync(dfd);
        ::close(dfd);
    }
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path, std::string_view content) {
    renameOnto(writeTemporary(path, {content}, true), path);
    syncFolder(folderOf(path));
}

void writeFilesAtomically(const std::vector<AtomicWrite>& files) {
    std::vector<std::filesystem::path> tmps, folders;
    auto removeTemporaries = [&](std::size_t from) {
        for (std::size_t i = from; i < tmps.size(); ++i) ::unlink(tmps[i].c_str());
    };
    try {
        for (const auto& f : files) {
            tmps.push_back(temporaryOf(f.path));
            writeTemporary(f.path, f.parts, false);
            const std::filesystem::path folder = folderOf(f.path);
            if (std::find(folders.begin(), folders.end(), folder) == folders.end()) folders.push_back(folder);
        }
    } catch (...) {
        removeTemporaries(0);
        throw;
    }
    // one flush to disk (of the file system holding it) per folder, before any file is replaced
    for (std::size_t k = 0; k < folders.size(); ++k) {
        const int dfd = ::open(folders[k].c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
        const int err = dfd < 0 ? errno : ::syncfs(dfd) != 0 ? errno : 0;
        if (dfd >= 0) ::close(dfd);
        if (err != 0) {
            removeTemporaries(0);
            fail("cannot flush the files in", folders[k], err);
        }
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
        try {
            renameOnto(tmps[i], files[i].path);
        } catch (...) {
            removeTemporaries(i + 1);
            throw;
        }
    }
    for (const auto& folder : folders) syncFolder(folder);
}

void ensureWritableDirectory(const std::filesystem::path& dir) {
    std::error_code ec;
    if (std::filesystem::is_symlink(dir, ec) && !std::filesystem::exists(dir, ec)) {
        // exists() fails with ELOOP on a loop of links, and is false on a dangling one
        const bool loop = ec == std::errc::too_many_symbolic_link_levels;
        throw std::runtime_error("output directory '" + dir.string() + "' is a symbolic link to '" +
                                 std::filesystem::read_symlink(dir, ec).string() +
                                 (loop ? "', a loop of symbolic links" : "', which does not exist"));
    }
    // The path, or the first of its parents that exists, must be a directory: named, not the
    // system's "Not a directory" (a trailing separator names the same folder)
    const std::filesystem::path self = dir.has_filename() ? dir : dir.parent_path();
    for (std::filesystem::path p = self; !p.empty(); p = p.parent_path()) {
        if (!std::filesystem::exists(p, ec)) {
            if (p == p.parent_path()) break;
            continue;
        }
        if (!std::filesystem::is_directory(p, ec))
            throw std::runtime_error(p.string() + ": exists and is not a directory (" +
                                     (p == self ? "the output folder, -o" : "a parent of the output folder '" + dir.string() + "'") +
                                     "): give another -o");
        break;
    }
    std::filesystem::create_directories(dir, ec);
    if (ec)
        throw std::runtime_error("cannot create output directory '" + dir.string() +
                                 "': " + ec.message());
    if (!std::filesystem::is_directory(dir, ec))
        throw std::runtime_error("output path '" + dir.string() + "' is not a directory");

    const std::filesystem::path probe = dir / (".blastsph_write_probe." + std::to_string(::getpid()));
    const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail("output directory is not writable:", dir, errno);
    int err = writeAll(fd, "probe\n");
    if (::close(fd) != 0 && err == 0) err = errno;
    ::unlink(probe.c_str());
    if (err != 0) fail("output directory is not writable:", dir, err);
}

}  // namespace blastsph
