// Writing bixel files: OpenEXR writes into the temporary of an AtomicFile (the rules for
// the destination are there) through a stream that records any failed write (OpenEXR's
// OutputFile destructor swallows errors of its last writes); commit() renames it into place.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <cerrno>
#include <new>
#include <cstring>
#include <set>
#include <stdexcept>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfDoubleAttribute.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <Imath/half.h>

#include "bixels/atomic_file.hpp"
#include "bixels/exr_io.hpp"
#include "io/exr_layout.hpp"

namespace bixels {

namespace {

// An OpenEXR output stream on a file descriptor that remembers the first failure.
class FdOStream : public Imf::OStream {
public:
    FdOStream(int fd, const std::string& name) : Imf::OStream(name.c_str()), fd_(fd) {}

    void write(const char c[], int n) override {
        while (n > 0) {
            const ssize_t k = ::pwrite(fd_, c, std::size_t(n), off_t(pos_));
            if (k < 0 && errno == EINTR) continue;
            if (k <= 0) {
                error_ = k < 0 ? errno : ENOSPC;
                throw std::runtime_error(std::strerror(error_));
            }
            c += k;
            n -= int(k);
            pos_ += std::uint64_t(k);
        }
    }
    std::uint64_t tellp() override { return pos_; }
    void seekp(std::uint64_t pos) override { pos_ = pos; }
    int error() const { return error_; }

private:
    int fd_;
    std::uint64_t pos_ = 0;
    int error_ = 0;
};

// HALF holds at most 65504: a larger finite sample would be stored as inf.
constexpr float kHalfMax = 65504.0f;

void check_half_range(const Image& img) {
    const int W = img.width(), H = img.height(), C = img.channels();
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float* s = img.sample(x, y);
            for (int c = 0; c < C; ++c)
                if (std::isfinite(s[c]) && std::abs(s[c]) > kHalfMax) {
                    std::ostringstream value;
                    value << s[c];
                    throw Error("sample (" + std::to_string(x) + ", " + std::to_string(y) + ") of channel " +
                                img.channel_names()[std::size_t(c)] + " is " + value.str() +
                                ", beyond HALF's range (65504); store FLOAT samples instead (half=False; "
                                "oiiotool -d float)");
                }
        }
}

void check_options(const Image& img, const WriteOptions& options) {
    if (img.width() < 1 || img.height() < 1) throw Error("cannot write an empty bixel image");
    if (img.sample_count() > kMaxFileSamples || img.sample_count() * img.channels() > kMaxFileValues)
        throw Error("bixel image is larger than bixel files hold (" + std::to_string(kMaxFileSamples) +
                    " samples, " + std::to_string(kMaxFileValues) + " values)");
    std::set<std::string> seen;
    for (const auto& n : img.channel_names()) {
        if (n.empty()) throw Error("cannot write a channel with an empty name");
        if (n == kCodeChannel) throw Error(std::string("a sample channel cannot be named ") + kCodeChannel);
        // OpenEXR keeps names as C strings: a NUL would cut the name short without a word.
        if (n.find('\0') != std::string::npos)
            throw Error("channel name '" + n + "' holds a NUL character, which OpenEXR names cannot");
        if (!seen.insert(n).second) throw Error("channel name '" + n + "' is given twice");
    }
    for (const auto& [name, value] : options.metadata) {
        if (name.empty() || reserved_attribute(name))
            throw Error("attribute name '" + name + "' is reserved for the file layout");
        if (name.find('\0') != std::string::npos)
            throw Error("attribute name '" + name + "' holds a NUL character, which OpenEXR names cannot");
    }
    if (options.half) check_half_range(img);
}

Imf::Header make_header(const Image& img, const WriteOptions& options) {
    Imf::Header header(img.width(), img.height());
    header.compression() = exr_layout::compression_from_name(options.compression);
    for (const auto& n : img.channel_names())
        header.channels().insert(n, Imf::Channel(options.half ? Imf::HALF : Imf::FLOAT));
    header.channels().insert(kCodeChannel, Imf::Channel(Imf::UINT));
    header.insert(kVersionAttribute, Imf::IntAttribute(kFileVersion));
    header.insert(kPointBitsAttribute, Imf::IntAttribute(img.point_bits()));
    header.insert(kModelAttribute, Imf::StringAttribute(model_name(img.model())));
    for (const auto& [name, value] : options.metadata) {
        if (auto* i = std::get_if<int>(&value)) header.insert(name, Imf::IntAttribute(*i));
        else if (auto* f = std::get_if<float>(&value)) header.insert(name, Imf::FloatAttribute(*f));
        else if (auto* d = std::get_if<double>(&value)) header.insert(name, Imf::DoubleAttribute(*d));
        else header.insert(name, Imf::StringAttribute(std::get<std::string>(value)));
    }
    return header;
}

// Canonical codes of rows [y0, y1) as UINT.
std::vector<std::uint32_t> canonical_codes(const Image& img, int y0, int y1) {
    std::vector<std::uint32_t> codes;
    codes.reserve(std::size_t(img.width()) * (y1 - y0));
    for (int y = y0; y < y1; ++y)
        for (int x = 0; x < img.width(); ++x) codes.push_back(img.canonical_code(x, y).bits);
    return codes;
}

void write_pixels(Imf::OStream& os, const Image& img, const Imf::Header& header, bool half, int threads) {
    const int W = img.width(), H = img.height(), C = img.channels();
    Imf::OutputFile out(os, header, exr_layout::exr_threads(threads));
    const std::size_t pixel_stride = sizeof(float) * std::size_t(C);
    const int rows = std::max(1, (1 << 20) / W);
    std::vector<Imath::half> halves;
    for (int y0 = 0; y0 < H; y0 += rows) {
        const int y1 = std::min(H, y0 + rows);
        const Imath::Box2i strip(Imath::V2i(0, y0), Imath::V2i(W - 1, y1 - 1));
        Imf::FrameBuffer fb;
        // OpenEXR converts no types on output: HALF channels are written from a half copy.
        if (half) {
            const float* first = img.sample(0, y0);
            halves.assign(first, first + std::size_t(W) * std::size_t(y1 - y0) * std::size_t(C));
        }
        for (int c = 0; c < C; ++c) {
            const std::string& name = img.channel_names()[std::size_t(c)];
            if (half)
                fb.insert(name, Imf::Slice::Make(Imf::HALF, halves.data() + c, strip, sizeof(Imath::half) * C,
                                                 sizeof(Imath::half) * C * std::size_t(W)));
            else
                fb.insert(name, Imf::Slice::Make(Imf::FLOAT, img.sample(0, y0) + c, strip, pixel_stride,
                                                 pixel_stride * std::size_t(W)));
        }
        const std::vector<std::uint32_t> codes = canonical_codes(img, y0, y1);
        fb.insert(kCodeChannel, Imf::Slice::Make(Imf::UINT, codes.data(), strip));
        out.setFrameBuffer(fb);
        out.writePixels(y1 - y0);
    }
}

}  // namespace

void write(const std::string& path, const Image& img, const WriteOptions& options) {
    check_options(img, options);
    const Imf::Header header = make_header(img, options);
    AtomicFile file(path, "bixel file");
    FdOStream os(file.fd(), file.temporary());
    try {
        write_pixels(os, img, header, options.half, options.threads);
    } catch (const std::bad_alloc&) {  // out of memory, not a write error
        throw;
    } catch (const std::exception& e) {
        throw file.error(os.error() ? std::strerror(os.error()) : e.what());
    }
    if (os.error()) throw file.error(std::strerror(os.error()));
    file.commit();
}

}  // namespace bixels
