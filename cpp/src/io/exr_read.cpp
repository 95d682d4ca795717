// Reading bixel files: the header, and the chunk offset table against the file's size, are
// checked on their own before OpenEXR sets up the pixel reader, so that absurd sizes are
// refused before anything is allocated.
#include <algorithm>
#include <cmath>
#include <new>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <tuple>
#include <utility>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfPartType.h>
#include <OpenEXR/ImfStdIO.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTileDescriptionAttribute.h>
#include <OpenEXR/ImfVersion.h>

#include "bixels/exr_io.hpp"
#include "bixels/output_size.hpp"
#include "detail/input_file.hpp"
#include "io/exr_layout.hpp"

namespace bixels {

namespace {

using exr_layout::read_error;

// R, G, B, Y, A first within each layer (the part of a name before its last dot), as
// OpenImageIO orders them; EXR itself stores channels sorted by name.
bool display_order(const std::string& a, const std::string& b) {
    auto key = [](const std::string& n) {
        const std::size_t dot = n.rfind('.');
        const std::string layer = dot == std::string::npos ? "" : n.substr(0, dot);
        const std::string base = dot == std::string::npos ? n : n.substr(dot + 1);
        static const char* const first[] = {"R", "G", "B", "Y", "A"};
        int rank = 5;
        for (int r = 0; r < 5; ++r)
            if (base == first[r]) rank = r;
        return std::make_tuple(layer, rank, n);
    };
    return key(a) < key(b);
}

std::string type_name(Imf::PixelType t) {
    switch (t) {
        case Imf::UINT: return "UINT";
        case Imf::HALF: return "HALF";
        case Imf::FLOAT: return "FLOAT";
        default: return "unknown";
    }
}

// The open stream positioned after the header, and what the header says.
struct Opened {
    std::unique_ptr<Imf::StdIFStream> stream;
    Imf::Header header;
    FileInfo info;
};

// In a catch block: OpenEXR's exceptions as "its <part> is truncated or corrupt"; our own
// file errors and running out of memory (not a corrupt file) as they are.
[[noreturn]] void rethrow_as_corrupt(const std::string& path, const char* part) {
    try {
        throw;
    } catch (const FileError&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& e) {
        throw read_error(path, std::string("its ") + part + " is truncated or corrupt (" + e.what() + ")");
    }
}

// Where a file's parts are laid out, from walking its headers before OpenEXR reads them.
struct Layout {
    std::uint64_t file_size = 0;
    std::uint64_t tables_at = 0;  // the first chunk offset table (part 0's): after the headers
    bool multipart = false;
};

std::uint32_t little_endian_u32(const unsigned char* b) {
    return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}

// The bytes OpenEXR reads for an attribute of a fixed-size type (0: a type of any size).
// It reads those whatever the size field says.
std::uint64_t fixed_attribute_size(const std::string& type) {
    static const std::pair<const char*, std::uint64_t> sizes[] = {
        {"int", 4},          {"float", 4},           {"double", 8},      {"rational", 8},
        {"v2i", 8},          {"v2f", 8},             {"v2d", 16},        {"v3i", 12},
        {"v3f", 12},         {"v3d", 24},            {"box2i", 16},      {"box2f", 16},
        {"m33f", 36},        {"m33d", 72},           {"m44f", 64},       {"m44d", 128},
        {"compression", 1},  {"lineOrder", 1},       {"envmap", 1},      {"deepImageState", 1},
        {"tiledesc", 9},     {"chromaticities", 32}, {"timecode", 8},    {"keycode", 28}};
    for (const auto& [name, size] : sizes)
        if (type == name) return size;
    return 0;
}

// The headers' attributes, walked before OpenEXR reads them: OpenEXR allocates what an
// attribute's size field claims (a few hundred bytes can claim gigabytes), so a size
// beyond the end of the file is refused first. Returns where the headers end, and in
// `parts` how many there are.
std::uint64_t check_attribute_sizes(const std::string& path, std::istream& in, std::uint64_t file_size,
                                    bool multipart, int& parts) {
    parts = 0;
    in.seekg(8);  // magic number and version field
    auto text = [&](const char* what) {
        std::string s;
        for (char c; in.get(c) && c != '\0';)
            if (s.size() < 256) s += c;  // OpenEXR's longest names are 255 bytes
        if (!in) throw read_error(path, std::string("its header is truncated (in an attribute ") + what + ")");
        return s;
    };
    // One header, or a multi-part file's headers up to the empty one that ends them.
    for (bool empty = false; !empty;) {
        empty = true;
        for (;;) {
            const std::string name = text("name");
            if (name.empty()) break;  // the end of the header
            empty = false;
            const std::string type = text("type");
            unsigned char b[4];
            if (!in.read(reinterpret_cast<char*>(b), 4))
                throw read_error(path, "its header is truncated (attribute " + name + ")");
            const std::uint64_t size = little_endian_u32(b);
            const std::uint64_t at = std::uint64_t(in.tellg());
            if (size > 0x7fffffffu || size > file_size - std::min(at, file_size))
                throw read_error(path, "its header attribute " + name + " (" + type + ") claims " +
                                           std::to_string(size) + " bytes, more than the file holds");
            // Where a fixed-size type's size field says otherwise, OpenEXR reads on from
            // elsewhere than this walk does (a few hundred bytes claimed 1.9 GB so).
            if (const std::uint64_t fixed = fixed_attribute_size(type); fixed && size != fixed)
                throw read_error(path, "its header attribute " + name + " (" + type + ") claims " +
                                           std::to_string(size) + " bytes, not the " + std::to_string(fixed) +
                                           " its type holds");
            // OpenEXR reads a channel list by its entries (names up to an empty one, each
            // with 16 bytes of type and sampling), not by its size: where the two disagree,
            // it reads on from elsewhere than this walk does, and past what was checked.
            if (type == "chlist") {
                for (;;) {
                    const std::string channel = text("channel name");
                    if (channel.empty()) break;
                    in.seekg(16, std::ios::cur);
                }
                if (!in || std::uint64_t(in.tellg()) != at + size)
                    throw read_error(path, "its header attribute " + name +
                                               " (chlist) does not end where its size says it does");
                continue;
            }
            in.seekg(std::streamoff(size), std::ios::cur);
        }
        parts += !empty;
        if (!multipart) break;
    }
    return std::uint64_t(in.tellg());
}

Layout check_openable(const std::string& path) {
    Layout layout;
    if (const auto problem = detail::input_file_problem(path, &layout.file_size)) throw read_error(path, *problem);
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw read_error(path, std::strerror(errno));
    char magic[4] = {};
    probe.read(magic, 4);
    if (probe.gcount() < 4)
        throw read_error(path, "not an OpenEXR file (" + std::to_string(probe.gcount()) + " bytes long)");
    if (!Imf::isImfMagic(magic)) throw read_error(path, "not an OpenEXR file");
    unsigned char version[4] = {};
    probe.read(reinterpret_cast<char*>(version), 4);
    layout.multipart = Imf::isMultiPart(int(little_endian_u32(version)));
    int parts = 0;
    layout.tables_at = check_attribute_sizes(path, probe, layout.file_size, layout.multipart, parts);
    // A bixel file is one image; reading the first of several would silently drop the others.
    if (parts > 1)
        throw read_error(path, "it is a multi-part OpenEXR file (" + std::to_string(parts) +
                                   " parts); bixel files have one part: extract the one you want first "
                                   "(for example oiiotool in.exr --subimage NAME -o part.exr)");
    return layout;
}

// Scan lines per chunk of a scanline file (OpenEXR's compressors' block heights).
int lines_per_chunk(Imf::Compression c) {
    switch (c) {
        case Imf::NO_COMPRESSION:
        case Imf::RLE_COMPRESSION:
        case Imf::ZIPS_COMPRESSION: return 1;
        case Imf::ZIP_COMPRESSION:
        case Imf::PXR24_COMPRESSION: return 16;
        case Imf::PIZ_COMPRESSION:
        case Imf::B44_COMPRESSION:
        case Imf::B44A_COMPRESSION:
        case Imf::DWAA_COMPRESSION: return 32;
        default: return 256;  // DWAB; for others the fewest chunks, refusing the least
    }
}

// The number of a tiled image's levels along a size, and a level's size (OpenEXR's rules).
int level_count(std::uint64_t size, Imf::LevelRoundingMode mode) {
    int log = 0;
    bool exact = true;
    for (; size > 1; size >>= 1, ++log) exact = exact && !(size & 1);
    return log + (mode == Imf::ROUND_UP && !exact) + 1;
}
std::uint64_t level_size(std::uint64_t size, int level, Imf::LevelRoundingMode mode) {
    const std::uint64_t b = std::uint64_t(1) << level;
    std::uint64_t n = size / b;
    if (mode == Imf::ROUND_UP && n * b < size) ++n;
    return std::max<std::uint64_t>(n, 1);
}

// The chunks of part 0's offset table: blocks of scan lines, or tiles over all its levels
// (level 0's first); `read` gets those that hold what is read, the scan lines or level 0.
std::uint64_t chunk_count(const Imf::Header& header, bool tiled, std::uint64_t w, std::uint64_t h,
                          std::uint64_t& read) {
    if (!tiled) {
        const std::uint64_t lines = std::uint64_t(lines_per_chunk(header.compression()));
        return read = (h + lines - 1) / lines;
    }
    const Imf::TileDescription& td = header.tileDescription();
    const std::uint64_t tx = std::max(1u, td.xSize), ty = std::max(1u, td.ySize);
    auto tiles = [&](int lx, int ly) {
        return (level_size(w, lx, td.roundingMode) + tx - 1) / tx * ((level_size(h, ly, td.roundingMode) + ty - 1) / ty);
    };
    read = tiles(0, 0);
    std::uint64_t total = 0;
    if (td.mode == Imf::MIPMAP_LEVELS) {
        for (int l = 0, n = level_count(std::max(w, h), td.roundingMode); l < n; ++l) total += tiles(l, l);
    } else if (td.mode == Imf::RIPMAP_LEVELS) {
        for (int lx = 0, nx = level_count(w, td.roundingMode); lx < nx; ++lx)
            for (int ly = 0, ny = level_count(h, td.roundingMode); ly < ny; ++ly) total += tiles(lx, ly);
    } else {
        total = read;
    }
    return total;
}

// The chunk offset table against the file, before any pixel buffer is allocated: a header
// of a few hundred bytes can claim gigabytes of samples, which OpenEXR only finds missing
// once they are being read. Each chunk read needs at least its own header (its position
// and the size of its data), so those chunks and the table must fit in the file, and their
// offsets must point inside it. (The other levels of a tiled file may be absent, as some
// writers leave them, offsets zero: level 0 is all that is read.)
// The most a codec expands its data, generously: zlib's limit (about 1032) for the
// zip family, 64 for RLE's two-byte runs of 128, fixed blocks for B44; PIZ and DWA, whose
// stages compound, are given wide margins.
double max_expansion(Imf::Compression c) {
    switch (c) {
        case Imf::NO_COMPRESSION: return 1;
        case Imf::RLE_COMPRESSION: return 64;
        case Imf::ZIPS_COMPRESSION:
        case Imf::ZIP_COMPRESSION: return 1100;
        case Imf::PXR24_COMPRESSION: return 1500;
        case Imf::B44_COMPRESSION:
        case Imf::B44A_COMPRESSION: return 16;
        case Imf::PIZ_COMPRESSION: return 1e5;
        default: return 1e6;
    }
}

void check_chunk_offsets(const std::string& path, const Imf::Header& header, bool tiled, const Layout& layout,
                         const FileInfo& info) {
    // OpenEXR refuses it too, but only once the pixels are read, after the image they are
    // read into was allocated (a 475-byte file claimed 4.5 GiB).
    if (tiled && !header.hasTileDescription())
        throw read_error(path, "its header is truncated or corrupt (a tiled image with no tile description)");
    std::uint64_t chunks = 0;
    const std::uint64_t entries =
        chunk_count(header, tiled, std::uint64_t(info.width), std::uint64_t(info.height), chunks);
    // y and data size, or tile x, y, level x, y and data size; a multi-part file's chunks
    // start with their part number.
    const std::uint64_t chunk_header = (tiled ? 20 : 8) + (layout.multipart ? 4 : 0);
    const std::uint64_t table_end = layout.tables_at + 8 * entries;
    const auto corrupt = [&](const std::string& why) {
        return read_error(path, "its pixel data is truncated or corrupt (" + why + ")");
    };
    if (double(table_end) + double(chunks) * double(chunk_header) > double(layout.file_size))
        throw corrupt("its header's " + std::to_string(info.width) + " x " + std::to_string(info.height) +
                      " samples take " + std::to_string(chunks) + (tiled ? " tiles" : " blocks of scan lines") +
                      ", at least " + std::to_string(table_end + chunks * chunk_header) +
                      " bytes with their offsets, and the file holds " + std::to_string(layout.file_size));
    std::ifstream in(path, std::ios::binary);
    in.seekg(std::streamoff(layout.tables_at));
    unsigned char b[8 * 512];
    for (std::uint64_t k = 0; k < chunks;) {
        const std::uint64_t n = std::min<std::uint64_t>(chunks - k, 512);
        if (!in.read(reinterpret_cast<char*>(b), std::streamsize(8 * n)))
            throw corrupt("its chunk offset table cannot be read");
        for (std::uint64_t m = 0; m < n; ++m, ++k) {
            const std::uint64_t offset =
                std::uint64_t(little_endian_u32(b + 8 * m)) | std::uint64_t(little_endian_u32(b + 8 * m + 4)) << 32;
            if (offset < table_end || offset > layout.file_size - chunk_header)
                throw corrupt("chunk " + std::to_string(k) + " of " + std::to_string(chunks) +
                              " is said to start at byte " + std::to_string(offset) + ", outside the " +
                              std::to_string(layout.file_size) + "-byte file's pixel data");
        }
    }
    // No codec expands its data more than max_expansion times, so a file much smaller than
    // its pixels at that rate cannot hold them (an 822-byte file claiming 3 GB of floats).
    double bytes_per_pixel = 0;
    for (auto c = header.channels().begin(); c != header.channels().end(); ++c)
        bytes_per_pixel += c.channel().type == Imf::HALF ? 2 : 4;
    const double pixel_bytes = double(info.width) * double(info.height) * bytes_per_pixel;
    const double data_bytes = double(layout.file_size - std::min(layout.file_size, table_end));
    if (pixel_bytes > (data_bytes + 1) * max_expansion(header.compression()))
        throw corrupt("its header's " + std::to_string(info.width) + " x " + std::to_string(info.height) +
                      " samples take " + bytes_text(pixel_bytes) + ", more than its " +
                      std::to_string(std::uint64_t(data_bytes)) + " bytes of pixel data can hold under " +
                      exr_layout::compression_name(header.compression()) + " compression");
}

Metadata read_metadata(const Imf::Header& header) {
    Metadata out;
    for (auto it = header.begin(); it != header.end(); ++it) {
        const std::string name = it.name();
        if (reserved_attribute(name)) continue;
        const Imf::Attribute& a = it.attribute();
        if (auto* i = dynamic_cast<const Imf::IntAttribute*>(&a)) out.emplace_back(name, i->value());
        else if (auto* f = dynamic_cast<const Imf::FloatAttribute*>(&a)) out.emplace_back(name, f->value());
        else if (auto* d = dynamic_cast<const Imf::DoubleAttribute*>(&a)) out.emplace_back(name, d->value());
        else if (auto* s = dynamic_cast<const Imf::StringAttribute*>(&a)) out.emplace_back(name, s->value());
    }
    return out;
}

int int_attribute(const std::string& path, const Imf::Header& header, const char* name) {
    const Imf::Attribute* a = header.findTypedAttribute<Imf::IntAttribute>(name);
    if (!a && header.find(name) != header.end())
        throw read_error(path, std::string("attribute ") + name + " is not an int");
    return a ? static_cast<const Imf::IntAttribute*>(a)->value() : 0;
}

// The one check of bixel:version, for read_info and read alike: absent (0, a plain EXR) or an
// int 1..kFileVersion.
int file_version(const std::string& path, const Imf::Header& header) {
    const int version = int_attribute(path, header, kVersionAttribute);
    if (header.find(kVersionAttribute) == header.end()) return 0;
    if (version > kFileVersion)
        throw read_error(path, std::string(kVersionAttribute) + " " + std::to_string(version) +
                                   " is newer than this reader (" + std::to_string(kFileVersion) + ")");
    if (version < 1)
        throw read_error(path, std::string(kVersionAttribute) + " " + std::to_string(version) +
                                   " is not a version; versions are 1 to " + std::to_string(kFileVersion));
    return version;
}

FileInfo check_header(const std::string& path, const Imf::Header& header) {
    FileInfo info;
    if (header.hasType() && Imf::isDeepData(header.type()))
        throw read_error(path, "it holds deep data, which bixel images cannot");

    const Imath::Box2i dw = header.dataWindow();
    if (dw.min.x != 0 || dw.min.y != 0)
        throw read_error(path, "its data window starts at (" + std::to_string(dw.min.x) + ", " +
                                   std::to_string(dw.min.y) +
                                   "), not (0, 0); move it with `oiiotool in.exr --origin +0+0 -o out.exr`");
    const long long w = (long long)dw.max.x - dw.min.x + 1, h = (long long)dw.max.y - dw.min.y + 1;
    if (w < 1 || h < 1) throw read_error(path, "its data window is empty");

    int channels = 0;
    for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
        const std::string name = it.name();
        const Imf::Channel& ch = it.channel();
        if (ch.xSampling != 1 || ch.ySampling != 1)
            throw read_error(path, "channel " + name + " is sub-sampled (" + std::to_string(ch.xSampling) +
                                       " x " + std::to_string(ch.ySampling) + "); bixel channels hold every sample");
        if (name == kCodeChannel) {
            if (ch.type != Imf::UINT)
                throw read_error(path, std::string("channel ") + kCodeChannel + " is " + type_name(ch.type) +
                                           "; it must be UINT");
            info.has_codes = true;
            continue;
        }
        if (ch.type != Imf::HALF && ch.type != Imf::FLOAT)
            throw read_error(path, "channel " + name + " is " + type_name(ch.type) +
                                       "; bixel samples are HALF or FLOAT");
        info.channel_names.push_back(name);
        ++channels;
    }
    if (channels == 0) throw read_error(path, "it has no sample channels");
    const double samples = double(w) * double(h);
    if (samples > double(kMaxFileSamples) || samples * channels > double(kMaxFileValues))
        throw read_error(path, std::to_string(w) + " x " + std::to_string(h) + " samples of " +
                                   std::to_string(channels) + " channels is more than this reader accepts (" +
                                   std::to_string(kMaxFileSamples) + " samples, " +
                                   std::to_string(kMaxFileValues) + " values)");
    if (header.hasTileDescription()) {
        // OpenEXR allocates one offset per tile and a buffer per tile: bound both.
        const Imf::TileDescription& td = header.tileDescription();
        const double tiles =
            std::ceil(double(w) / std::max(1u, td.xSize)) * std::ceil(double(h) / std::max(1u, td.ySize));
        if (td.xSize < 1 || td.ySize < 1 || double(td.xSize) * td.ySize > double(kMaxFileSamples) ||
            tiles > double(kMaxFileSamples) / 16)
            throw read_error(path, "its tiles of " + std::to_string(td.xSize) + " x " + std::to_string(td.ySize) +
                                       " samples are more than this reader accepts");
    }
    info.width = int(w);
    info.height = int(h);
    std::sort(info.channel_names.begin(), info.channel_names.end(), display_order);
    for (const auto& n : info.channel_names)
        info.channel_types.push_back(header.channels().findChannel(n)->type == Imf::HALF ? SampleType::Half
                                                                                       : SampleType::Float);

    info.version = file_version(path, header);
    if (header.find(kPointBitsAttribute) != header.end()) {
        info.point_bits = int_attribute(path, header, kPointBitsAttribute);
        try {
            CodeGrid::check_point_bits(info.point_bits, kPointBitsAttribute);
        } catch (const Error& e) {
            throw read_error(path, e.what());
        }
    }
    if (const auto* model = header.findTypedAttribute<Imf::StringAttribute>(kModelAttribute)) {
        try {
            info.model = parse_model(model->value(), kModelAttribute);
        } catch (const Error& e) {
            throw read_error(path, e.what());
        }
    } else if (header.find(kModelAttribute) != header.end()) {
        throw read_error(path, std::string("attribute ") + kModelAttribute + " is not a string");
    }
    info.compression = exr_layout::compression_name(header.compression());
    info.metadata = read_metadata(header);
    return info;
}

Opened open_checked(const std::string& path) {
    const Layout layout = check_openable(path);
    Opened o;
    int version = 0;
    try {
        o.stream = std::make_unique<Imf::StdIFStream>(path.c_str());
        char magic[4];
        o.stream->read(magic, 4);
        o.stream->read(reinterpret_cast<char*>(&version), 4);  // little-endian, like the file
        if (!Imf::supportsFlags(Imf::getFlags(version)))
            throw read_error(path, "it uses OpenEXR features this reader does not know (version field " +
                                       std::to_string(version) + ")");
        o.header.readFrom(*o.stream, version);
    } catch (...) {
        rethrow_as_corrupt(path, "header");
    }
    o.info = check_header(path, o.header);
    // As OpenEXR tells: a single-part file by its version field, a part by its type.
    const bool tiled = layout.multipart ? o.header.hasType() && o.header.type() == Imf::TILEDIMAGE
                                        : Imf::isTiled(version);
    check_chunk_offsets(path, o.header, tiled, layout, o.info);
    return o;
}

// Rows read at once: bounds the temporary UINT code buffer to about 4 MiB.
int strip_rows(int width) { return std::max(1, (1 << 20) / width); }

}  // namespace

FileInfo read_info(const std::string& path) { return open_checked(path).info; }

bool is_openexr_file(const std::string& path) {
    if (detail::input_file_problem(path)) return false;  // opening a FIFO could block
    std::ifstream f(path, std::ios::binary);
    char magic[4] = {};
    return f.read(magic, 4) && Imf::isImfMagic(magic);
}

Image read(const std::string& path, FileInfo* info_out, const ReadOptions& options) {
    Opened o = open_checked(path);
    const FileInfo& info = o.info;
    const int W = info.width, H = info.height, C = int(info.channel_names.size());
    Image img(W, H, C, info.point_bits);
    img.set_channel_names(info.channel_names);
    img.set_model(info.model);
    try {
        o.stream->seekg(0);
        Imf::InputFile file(*o.stream, exr_layout::exr_threads(options.threads));
        const std::size_t pixel_stride = sizeof(float) * std::size_t(C);
        std::vector<std::uint32_t> codes;
        const int rows = strip_rows(W);
        for (int y0 = 0; y0 < H; y0 += rows) {
            const int y1 = std::min(H, y0 + rows);
            const Imath::Box2i strip(Imath::V2i(0, y0), Imath::V2i(W - 1, y1 - 1));
            Imf::FrameBuffer fb;
            for (int c = 0; c < C; ++c)
                fb.insert(info.channel_names[std::size_t(c)],
                          Imf::Slice::Make(Imf::FLOAT, img.sample(0, y0) + c, strip, pixel_stride,
                                           pixel_stride * std::size_t(W)));
            if (info.has_codes) {
                codes.assign(std::size_t(W) * std::size_t(y1 - y0), 0);
                fb.insert(kCodeChannel, Imf::Slice::Make(Imf::UINT, codes.data(), strip));
            }
            file.setFrameBuffer(fb);
            file.readPixels(y0, y1 - 1);
            const std::uint32_t limit = Code::value_limit(info.point_bits);
            for (std::size_t k = 0; k < codes.size(); ++k) {
                const int x = int(k % std::size_t(W)), y = y0 + int(k / std::size_t(W));
                if (codes[k] >= limit)
                    throw read_error(path, std::string(kCodeChannel) + " holds " + std::to_string(codes[k]) +
                                               " at column " + std::to_string(x) + ", row " + std::to_string(y) +
                                               "; with " + kPointBitsAttribute + " " +
                                               std::to_string(info.point_bits) + " codes are 0-" +
                                               std::to_string(limit - 1));
                img.set_code(x, y, Code(std::uint16_t(codes[k]), info.point_bits));
            }
        }
    } catch (...) {
        rethrow_as_corrupt(path, "pixel data");
    }
    if (info_out) *info_out = o.info;
    return img;
}

}  // namespace bixels
