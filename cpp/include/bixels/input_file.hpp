// The one check of an input file before a reader (EXR, SVG, the Python pixel readers) opens
// it: only regular files are read. A FIFO, socket or device could block the open, or never
// end (/dev/zero), and a folder has no bytes to read.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace bixels {

// What keeps `path` from being read as an input file, found without opening it: the
// system's reason when it cannot be looked up ("No such file or directory"), else what it
// is when not a regular file ("it is a folder", "it is a FIFO (named pipe), not a regular
// file", ...). Null when it can be read, with *size its size in bytes.
std::optional<std::string> input_file_problem(const std::string& path, std::uint64_t* size = nullptr);

}  // namespace bixels
