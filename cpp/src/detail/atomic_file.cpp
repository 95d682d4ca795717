#include "bixels/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>

#include "detail/input_file.hpp"

namespace bixels {

namespace {

std::string folder_of(const std::string& path) {
    const std::size_t slash = path.rfind('/');
    return slash == std::string::npos ? "" : path.substr(0, slash + 1);
}

}  // namespace

FileError AtomicFile::error(const std::string& problem) const {
    return FileError("cannot write " + what_ + " '" + path_ + "': " + problem);
}

AtomicFile::AtomicFile(const std::string& path, const std::string& what) : path_(path), what_(what), target_(path) {
    struct stat st;
    bool exists = true;
    if (::lstat(path.c_str(), &st) != 0) {
        // A missing folder is reported below, where the temporary cannot be created.
        if (errno != ENOENT) throw error(std::strerror(errno));
        exists = false;
    } else {
        const bool link = S_ISLNK(st.st_mode);
        if (link && ::stat(path.c_str(), &st) != 0)
            throw error(errno == ENOENT ? "it is a symbolic link to a missing file" : std::strerror(errno));
        if (!S_ISREG(st.st_mode)) throw error(detail::not_a_regular_file(st.st_mode));
        if (link) {
            char* resolved = ::realpath(path.c_str(), nullptr);
            if (!resolved) throw error(std::strerror(errno));
            target_ = resolved;
            std::free(resolved);
        }
        // As the file's own open(2) would judge it, with this process's effective ids.
        if (::faccessat(AT_FDCWD, target_.c_str(), W_OK, AT_EACCESS) != 0)
            throw error(errno == EACCES ? "it is read-only for this user" : std::strerror(errno));
    }

    const std::string dir = folder_of(target_);
    const std::string base = target_.substr(dir.size());
    // Never more open than the file replaced, even for a moment (the umask may narrow it).
    const mode_t mode = exists ? (st.st_mode & 0777) : 0666;
    std::random_device rd;
    for (int attempt = 0; attempt < 100 && fd_ < 0; ++attempt) {
        char suffix[16];
        std::snprintf(suffix, sizeof suffix, "%08x", unsigned(rd()));
        temporary_ = dir + "." + base + ".tmp-" + suffix;
        fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
        if (fd_ < 0 && errno != EEXIST)
            throw error("cannot create a file in folder '" + (dir.empty() ? "." : dir) + "': " + std::strerror(errno));
    }
    if (fd_ < 0) throw error("cannot find a free temporary file name");
    if (exists) {
        // The owner and group only where this user may give them; the mode always.
        if ((st.st_uid != ::geteuid() || st.st_gid != ::getegid()) && ::fchown(fd_, st.st_uid, st.st_gid) != 0) {
        }
        if (::fchmod(fd_, st.st_mode & 0777) != 0) {
            const int e = errno;
            ::close(fd_);
            ::unlink(temporary_.c_str());
            throw error(std::strerror(e));
        }
    }
}

AtomicFile::~AtomicFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(temporary_.c_str());
}

void AtomicFile::commit() {
    if (committed_ || fd_ < 0) throw error("the file was committed already");
    if (::fsync(fd_) != 0) throw error(std::strerror(errno));
    // A writer that reopened the temporary by name must have written this file.
    struct stat ours, named;
    if (::fstat(fd_, &ours) != 0) throw error(std::strerror(errno));
    if (::lstat(temporary_.c_str(), &named) != 0 || named.st_dev != ours.st_dev || named.st_ino != ours.st_ino)
        throw error("its temporary file '" + temporary_ + "' was replaced while being written");
    const int closed = ::close(fd_);
    fd_ = -1;
    if (closed != 0) throw error(std::strerror(errno));
    if (::rename(temporary_.c_str(), target_.c_str()) != 0) throw error(std::strerror(errno));
    committed_ = true;
    // The rename itself lasts once the folder is synced; a folder that cannot be is no failure.
    const std::string dir = folder_of(target_);
    const int dfd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        if (::fsync(dfd) != 0) {
        }
        ::close(dfd);
    }
}

}  // namespace bixels
