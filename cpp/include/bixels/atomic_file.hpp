// The one way outputs are written, so that a failure never leaves half a file nor loses
// the old one: bixel files (write), and through Python the pixel, SVG and PNG files.
//
// The data goes to a temporary beside the destination, ".NAME.tmp-XXXXXXXX" with a random
// suffix, created with O_CREAT | O_EXCL | O_NOFOLLOW, so a file or link planted at that
// name is never opened nor followed. commit() syncs it and renames it over the
// destination; a temporary not committed is removed when the AtomicFile goes.
//
// The destination:
// - a new file gets the usual mode, 0666 & ~umask;
// - an existing one must be a regular file this user may write, as open(2) judges it
//   (so root may replace a read-only file, as cp does); it keeps its permission bits, and
//   its owner and group when this user may give them (root);
// - a folder, device, FIFO or socket is refused, never replaced;
// - a symbolic link is followed: the file it points to is replaced and the link stays a
//   link, as OpenImageIO and most tools write through links; a link to nothing is refused
//   (as cp refuses to write through a dangling link).
#pragma once

#include <string>

#include "bixels/error.hpp"

namespace bixels {

class AtomicFile {
public:
    // Checks the destination and creates the temporary. Throws FileError
    // "cannot write <what> '<path>': <reason>".
    explicit AtomicFile(const std::string& path, const std::string& what = "file");
    // Removes the temporary unless committed.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // The temporary, open for writing (-1 once committed), and its name.
    int fd() const { return fd_; }
    const std::string& temporary() const { return temporary_; }

    // Syncs and closes the temporary and renames it over the destination. Throws FileError
    // (and leaves the destination as it was) when any step fails, or when the temporary's
    // name no longer leads to the file written.
    void commit();

    // The error naming the destination: "cannot write <what> '<path>': <problem>".
    FileError error(const std::string& problem) const;

private:
    std::string path_, what_;
    std::string target_;  // the file replaced: path_, or where its link leads
    std::string temporary_;
    int fd_ = -1;
    bool committed_ = false;
};

}  // namespace bixels
