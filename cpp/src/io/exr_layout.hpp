// Shared by the bixel file reader and writer: the names the layout gives OpenEXR's
// compressions, the thread count given to OpenEXR, and the form of file error messages.
#pragma once

#include <string>

#include <OpenEXR/ImfCompression.h>

#include "bixels/error.hpp"

namespace bixels::exr_layout {

// The name for an OpenEXR compression ("zip", ...); throws bixels::Error for an unknown name.
Imf::Compression compression_from_name(const std::string& name);
std::string compression_name(Imf::Compression c);

// The thread count to give an OpenEXR file for the caller's setting (0: all cores, 1
// inside a parallel_for), with OpenEXR's global pool grown to hold that many, as
// OpenImageIO's exr_threads does.
int exr_threads(int threads);

inline FileError read_error(const std::string& path, const std::string& problem) {
    return FileError("cannot read bixel file '" + path + "': " + problem);
}

}  // namespace bixels::exr_layout
