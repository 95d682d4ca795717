#include "bixels/output_size.hpp"

#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "bixels/error.hpp"

namespace bixels {

int scaled_size(int size, double scale, const std::string& operation, const std::string& axis) {
    const std::string name = operation + " scale" + (axis.empty() ? "" : " " + axis);
    if (!(scale > 0.0) || !std::isfinite(scale))
        throw Error(name + " must be positive and finite, got " + std::to_string(scale));
    const double n = std::floor(double(size) * scale + 0.5);
    if (n < 1)
        throw Error(name + " " + std::to_string(scale) + " leaves no output pixels for " + std::to_string(size) +
                    " samples" + (axis.empty() ? "" : " along " + axis));
    if (n > kMaxOutputSide)
        throw Error(name + " " + std::to_string(scale) + " gives an output too large to address (" +
                    std::to_string(n) + " along " + (axis.empty() ? "an axis" : axis) + ")");
    return int(n);
}

std::string bytes_text(double bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
    int u = 0;
    while (bytes >= 1024 && u < 5) bytes /= 1024, ++u;
    char text[32];
    std::snprintf(text, sizeof text, u ? "%.1f %s" : "%.0f %s", bytes, units[u]);
    return text;
}

double memory_limit_bytes() {
    double limit = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    rlimit as{};
    if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) limit = std::min(limit, double(as.rlim_cur));
    return limit > 0 ? limit : 1e300;  // unknown: no limit of our own
}

void check_fits_in_memory(double bytes, const std::string& what) {
    const double limit = memory_limit_bytes();
    if (bytes > limit)
        throw Error(what + " needs " + bytes_text(bytes) + ", more than the " + bytes_text(limit) + " of memory here");
}

void check_output_fits(int width, int height, int channels, const std::string& operation) {
    check_fits_in_memory(double(width) * double(height) * channels * sizeof(float),
                         operation + " output " + std::to_string(width) + " x " + std::to_string(height) + " x " +
                             std::to_string(channels));
}

void check_fits_on_disk(const std::string& path, double bytes, const std::string& what) {
    std::error_code ignored;  // the file (or link target) may not exist yet
    std::filesystem::path folder = std::filesystem::weakly_canonical(path, ignored).parent_path();
    if (folder.empty()) folder = ".";
    struct statvfs fs {};
    if (statvfs(folder.c_str(), &fs) != 0) return;  // the writer will say why it cannot write
    const double free_bytes = double(fs.f_bavail) * double(fs.f_frsize);
    if (bytes > free_bytes)
        throw FileError(path + ": " + what + " needs up to " + bytes_text(bytes) + ", and only " + bytes_text(free_bytes) +
                        " is free there");
}

}  // namespace bixels
