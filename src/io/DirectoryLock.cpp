// Exclusive lock on an output folder (see DirectoryLock.hpp): flock(2), POSIX.
#include "io/DirectoryLock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace blastsph {

DirectoryLock::DirectoryLock(const std::filesystem::path& dir) {
    const std::filesystem::path file = dir / kFileName;
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) {
        warning_ = "cannot create the lock file '" + file.string() + "' (" + std::strerror(errno) +
                   "): the run goes on without a lock on its folder";
        return;
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int err = errno;
        ::close(fd_);
        fd_ = -1;
        if (err == EWOULDBLOCK)
            throw std::runtime_error("another blastsph run is writing to '" + dir.string() + "' (it holds " +
                                     file.string() + "): wait for it to finish, or give another -o");
        warning_ = "cannot lock '" + file.string() + "' (" + std::strerror(err) +
                   "): the run goes on without a lock on its folder";
    }
}

DirectoryLock::~DirectoryLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace blastsph
