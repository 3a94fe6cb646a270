// Exclusive lock on an output folder (see DirectoryLock.hpp): flock(2), POSIX.
#include "io/DirectoryLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace blastsph {

// The line a holder writes: "pid N on host H since YYYY-MM-DDTHH:MM:SSZ".
static std::string holderLine() {
    char host[256] = "unknown";
    if (::gethostname(host, sizeof host) != 0) std::strcpy(host, "unknown");
    host[sizeof host - 1] = '\0';
    char when[32] = "";
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    if (::gmtime_r(&now, &utc)) std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return "pid " + std::to_string(::getpid()) + " on host " + host + " since " + when;
}

// The first line of what the holder recorded (empty if it has not written yet, or wrote nothing).
static std::string readHolder(const std::filesystem::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return "";
    char buf[400];
    const ssize_t n = ::read(fd, buf, sizeof buf - 1);
    ::close(fd);
    if (n <= 0) return "";
    std::string s(buf, static_cast<std::size_t>(n));
    s = s.substr(0, s.find('\n'));
    for (char& ch : s)
        if (static_cast<unsigned char>(ch) < 0x20) ch = '?';  // printable only, in an error message
    return s;
}

DirectoryLock::DirectoryLock(const std::filesystem::path& dir) {
    const std::filesystem::path file = dir / kFileName;
    // O_NOFOLLOW: a symbolic link in its place is refused (ELOOP), not followed to a file it would empty
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0) {
        warning_ = "cannot create the lock file '" + file.string() + "' (" + std::strerror(errno) +
                   "): the run goes on without a lock on its folder";
        return;
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        ::close(fd_);
        fd_ = -1;
        if (err == EWOULDBLOCK) {
            const std::string holder = readHolder(file);
            throw std::runtime_error("another blastsph run" + (holder.empty() ? "" : " (" + holder + ")") +
                                     " is writing to '" + dir.string() + "' (it holds " + file.string() +
                                     "): wait for it to finish, or give another -o");
        }
        warning_ = "cannot lock '" + file.string() + "' (" + std::strerror(err) +
                   "): the run goes on without a lock on its folder";
        return;
    }
    // Who holds it, for a run that is refused. Best effort: the lock works without the line.
    const std::string line = holderLine() + "\n";
    if (::ftruncate(fd_, 0) == 0) {
        [[maybe_unused]] const ssize_t written = ::pwrite(fd_, line.data(), line.size(), 0);
    }
}

DirectoryLock::~DirectoryLock() {
    if (fd_ < 0) return;
    [[maybe_unused]] const int truncated = ::ftruncate(fd_, 0);  // the holder's line goes with it
    ::close(fd_);  // releases the lock
}

}  // namespace blastsph
