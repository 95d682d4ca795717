// Bixel files (spec section 8): single-part scanline OpenEXR files holding the sample
// channels (HALF or FLOAT) plus a UINT channel `bixel.code` with the codes, and the
// attributes bixel:version (1), bixel:pointBits (the codes' point bits, 3 to 7; 3 when
// absent) and bixel:model (the display model the samples were made for; a file without it
// reads as the model Paper).
//
// Every failure throws bixels::FileError whose message names the file and the problem:
// a missing or unreadable file, one that is not a regular file (a folder, FIFO or device:
// refused before it is opened), one that is not OpenEXR, truncated or corrupt data (a
// header implying more chunks than the file can hold, or chunk offsets outside it, are
// refused from the header and offset table, before the pixels are allocated), a
// bixel:pointBits outside 3 to 7, a bixel.code channel that is not UINT, is sub-sampled or
// holds values with bits above those bixel:pointBits allows (over 255 for 3), sample
// channels that are not HALF or FLOAT, a data window that does not start at (0, 0)
// (refused rather than shifted, so that sample coordinates always mean what the file
// says; `oiiotool in.exr --origin +0+0 -o out.exr` moves it), and dimensions over the
// limits below (refused from the header, before anything is allocated).
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "bixels/image.hpp"

namespace bixels {

inline constexpr const char* kCodeChannel = "bixel.code";
inline constexpr const char* kVersionAttribute = "bixel:version";
inline constexpr const char* kPointBitsAttribute = "bixel:pointBits";
inline constexpr const char* kModelAttribute = "bixel:model";  // string: model_name()
inline constexpr int kFileVersion = 1;

// Files larger than this are refused: at most 2^28 samples (16384 x 16384) and 2^30
// sample values (4 GiB of floats).
inline constexpr std::size_t kMaxFileSamples = std::size_t(1) << 28;
inline constexpr std::size_t kMaxFileValues = std::size_t(1) << 30;

enum class SampleType { Half, Float };

// Header attributes other than the layout's own, passed through reading and writing.
// Attributes of other types (vectors, matrices, chromaticities, ...) are not carried.
using AttributeValue = std::variant<int, float, double, std::string>;
using Metadata = std::vector<std::pair<std::string, AttributeValue>>;

// What the header says, without reading the pixel data.
struct FileInfo {
    int width = 0, height = 0;
    std::vector<std::string> channel_names;  // sample channels: R, G, B, A, Y first per layer
    std::vector<SampleType> channel_types;
    bool has_codes = false;  // false for a plain EXR: read() gives no boundaries
    int version = 0;         // bixel:version, 0 when absent
    int point_bits = Code::kPaperPointBits;  // bixel:pointBits (spec section 2a), 3 when absent
    DisplayModel model = DisplayModel::Paper;  // bixel:model; Paper when absent (version 1)
    std::string compression; // one of compression_names()
    Metadata metadata;
};

// Reads and checks the header only.
FileInfo read_info(const std::string& path);

// True when the file starts with OpenEXR's magic number (whether or not it is a valid
// bixel file); false for missing and unreadable files. Never throws.
bool is_openexr_file(const std::string& path);

struct ReadOptions {
    int threads = 0;  // OpenEXR's decompression threads: 0 all cores, as parallel_for
};

// Reads the whole file; a file without bixel.code gives codes without boundaries. The
// image's model is the file's.
// Codes are kept as stored. When `info` is given it receives the header as read_info.
Image read(const std::string& path, FileInfo* info = nullptr, const ReadOptions& options = {});

struct WriteOptions {
    bool half = false;  // store samples as HALF (rounded to nearest; finite samples over 65504 are refused)
    // none, rle, zips, zip, piz: lossless. pxr24 rounds FLOAT samples to 24 bits; b44,
    // b44a lose precision of HALF samples; dwaa, dwab are lossy for HALF and FLOAT colour
    // channels. The code channel is exact in all of them.
    std::string compression = "zip";
    Metadata metadata;  // names must not be reserved_attribute() names
    int threads = 0;    // OpenEXR's compression threads: 0 all cores, as parallel_for
};

// Writes the image with canonicalized codes (Image::canonicalize_codes) and its model. The file is
// written to a temporary file in the same folder and renamed into place (AtomicFile, whose
// rules the destination must meet), so a failed write leaves no partial file and keeps any
// old one. Throws bixels::Error for bad
// options (unknown compression, reserved attribute names, channel names that are empty,
// repeated, `bixel.code` or holding a NUL, finite samples beyond HALF's range when half),
// bixels::FileError when the file cannot be written.
void write(const std::string& path, const Image& img, const WriteOptions& options = {});

// Compression names understood by write(), in OpenEXR's order.
const std::vector<std::string>& compression_names();

// Attributes the layout sets itself: OpenEXR's required ones and every bixel:* name.
bool reserved_attribute(const std::string& name);

}  // namespace bixels
