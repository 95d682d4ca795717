#include "detail/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace bixels {

std::optional<std::string> input_file_problem(const std::string& path, std::uint64_t* size) {
    struct stat st;
    if (::stat(path.c_str(), &st) != 0) return std::string(std::strerror(errno));
    if (S_ISREG(st.st_mode)) {
        if (size) *size = std::uint64_t(st.st_size);
        return std::nullopt;
    }
    return detail::not_a_regular_file(st.st_mode);
}

namespace detail {

std::string not_a_regular_file(unsigned mode) {
    if (S_ISDIR(mode)) return "it is a folder";
    const char* kind = S_ISFIFO(mode)  ? "a FIFO (named pipe)"
                       : S_ISSOCK(mode) ? "a socket"
                       : S_ISCHR(mode)  ? "a character device"
                       : S_ISBLK(mode)  ? "a block device"
                                        : nullptr;
    return kind ? std::string("it is ") + kind + ", not a regular file" : std::string("it is not a regular file");
}

}  // namespace detail

}  // namespace bixels
