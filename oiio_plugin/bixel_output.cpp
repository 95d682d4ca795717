// Writing bixel files through OpenImageIO, with the bixels writer (OpenImageIO's own
// openexr writer would drop the bixel:* attributes).
//
// A spec with a bixel.code channel is stored as bixels (with the model its "bixel:model"
// attribute names, else Paper, as a file without it reads). Without one the spec's pixels are made into
// bixels on close() (bixels::make), so that reading the file back displays the pixels:
// with no boundaries, or with those of an attribute "bixel:boundaries" naming an SVG file,
// as `bixels make PIXELS [--boundaries SVG]` does, or saying "detect": boundaries detected
// from the pixels (detect_boundaries), as `bixels make PIXELS` does. The SVG is read and
// rasterised in open() (so that a missing or bad SVG fails before any pixel is written). The attributes
// "bixel:model" and "bixel:filter" choose make's model and filter, with the library's
// defaults (MakeOptions), and "bixel:pointBits" (an int, 3 to 7) the point bits: of the
// code channel's codes (3 when not given, as in files), or of the rasterised boundaries
// (the library's default when not given); pixels without boundaries keep the paper's 3.
// None of these attributes is stored but the model and the point bits. Samples are stored
// HALF when every sample channel asks for HALF, else FLOAT (lossless for 8- and 16-bit
// input). The code channel arrives in OpenImageIO's usual way (UINT, or normalized like any
// integer channel) and must hold codes of those point bits (0-255 for 3). The data
// window's origin is not stored: bixel files start at (0, 0).
// The rows are gathered in memory and the file is written, atomically, on close().
#include <algorithm>
#include <cstring>
#include <memory>
#include <optional>

#include "bixels/detect.hpp"
#include "bixels/error.hpp"
#include "bixels/make.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"
#include "plugin.hpp"

namespace bixels::oiio {

namespace {

constexpr const char* kBoundariesAttribute = "bixel:boundaries";
constexpr const char* kFilterAttribute = "bixel:filter";

// The spec's bixel:pointBits, checked (OpenImageIO's getters would take `fallback` for a
// float or a string without a word).
int point_bits_of(const OIIO::ImageSpec& spec, int fallback) {
    const OIIO::ParamValue* p = spec.find_attribute(kPointBitsAttribute);
    if (!p) return fallback;
    if (p->type() != OIIO::TypeInt) throw Error(std::string(kPointBitsAttribute) + " must be an int");
    const int point_bits = p->get_int();
    CodeGrid::check_point_bits(point_bits, kPointBitsAttribute);
    return point_bits;
}

// The codes for a width x height image from the SVG file at svg_path, as `bixels make -b` has them.
CodeGrid codes_from_svg(const std::string& svg_path, int width, int height, int point_bits) {
#ifdef BIXELS_HAS_SVG_READER
    const std::vector<Polyline> lines = read_svg(svg_path, width, height);
    try {
        RasterizeOptions options;
        options.point_bits = point_bits;
        return rasterize(lines, width, height, options).codes;
    } catch (const Error& e) {  // name the drawing, as the reader's own messages do
        throw Error(svg_path + ": " + e.what());
    }
#else
    (void)svg_path, (void)width, (void)height, (void)point_bits;
    throw Error(std::string("this bixel plugin was built without the SVG reader (SVG++ and libxml2), so it "
                            "cannot take ") + kBoundariesAttribute);
#endif
}

class BixelOutput final : public OIIO::ImageOutput {
public:
    ~BixelOutput() override { close(); }
    const char* format_name() const override { return "bixel"; }
    int supports(OIIO::string_view feature) const override {
        return feature == "arbitrary_metadata" || feature == "channelformats" || feature == "alpha" ||
               feature == "nchannels" || feature == "origin";
    }

    using OIIO::ImageOutput::open;  // the multi-subimage and wstring forms stay visible
    bool open(const std::string& name, const OIIO::ImageSpec& spec, OpenMode mode = Create) override;
    bool close() override;

    using OIIO::ImageOutput::write_scanline;
    bool write_scanline(int y, int z, OIIO::TypeDesc format, const void* data,
                        OIIO::stride_t xstride = OIIO::AutoStride) override;

private:
    std::string path_;
    int code_channel_ = -1;  // index of bixel.code in the spec, -1 without one
    WriteOptions options_;
    // Codes rasterised from bixel:boundaries, for the samples made on close().
    std::optional<CodeGrid> boundary_codes_;
    bool detect_ = false;  // bixel:boundaries "detect": boundaries detected from the pixels on close()
    MakeOptions make_options_;  // for pixels without a code channel
    std::unique_ptr<Image> image_;
    std::vector<unsigned char> scratch_;
};

bool BixelOutput::open(const std::string& name, const OIIO::ImageSpec& spec, OpenMode mode) {
    close();
    if (mode != Create) {
        errorfmt("bixel files hold one image; cannot append subimages or MIP levels to {}", name);
        return false;
    }
    if (spec.width < 1 || spec.height < 1 || spec.depth != 1 || spec.nchannels < 1) {
        errorfmt("cannot write {}: a bixel image is 2D with at least one pixel and one channel", name);
        return false;
    }
    try {
        std::vector<std::string> names;
        bool all_half = true;
        code_channel_ = -1;
        for (int c = 0; c < spec.nchannels; ++c) {
            if (spec.channel_name(c) == kCodeChannel) {
                code_channel_ = c;
                continue;
            }
            names.emplace_back(spec.channel_name(c));
            all_half = all_half && spec.channelformat(c) == OIIO::TypeHalf;
        }
        if (names.empty()) {
            errorfmt("cannot write {}: there is no sample channel besides {}", name, kCodeChannel);
            return false;
        }
        if (std::size_t(spec.width) * std::size_t(spec.height) > kMaxFileSamples ||
            std::size_t(spec.width) * std::size_t(spec.height) * names.size() > kMaxFileValues) {
            errorfmt("cannot write {}: {} x {} x {} is larger than bixel files hold", name, spec.width,
                     spec.height, names.size());
            return false;
        }
        options_ = WriteOptions();
        options_.half = all_half;
        const std::string compression = spec.get_string_attribute("compression", WriteOptions{}.compression);
        options_.compression = compression.substr(0, compression.find(':'));  // drop a ":level"
        if (options_.compression.empty()) options_.compression = WriteOptions{}.compression;
        options_.metadata = metadata_of(spec);  // bixel:* attributes are the layout's, not copied

        make_options_ = MakeOptions();
        make_options_.threads = options_.threads = plugin_threads(threads());
        // Samples with codes and no bixel:model come from a version 1 source: Paper (spec
        // section 8). Pixels are made under the library's default model.
        const DisplayModel fallback = code_channel_ >= 0 ? DisplayModel::Paper : make_options_.model;
        make_options_.model = parse_model(spec.get_string_attribute(kModelAttribute, model_name(fallback)),
                                          kModelAttribute);
        if (code_channel_ < 0)
            make_options_.filter = parse_filter(
                spec.get_string_attribute(kFilterAttribute, filter_name(make_options_.filter)), kFilterAttribute);
        // Codes written as they are keep the point bits a raw read gave them (3 where none
        // is said, as in files); boundaries are rasterised as the library's default; pixels
        // without boundaries need no finer grid than the paper's.
        const std::string svg = spec.get_string_attribute(kBoundariesAttribute);
        const int point_bits = code_channel_ >= 0 ? point_bits_of(spec, Code::kPaperPointBits)
                               : !svg.empty()     ? point_bits_of(spec, RasterizeOptions{}.point_bits)
                                                  : Code::kPaperPointBits;
        boundary_codes_.reset();
        detect_ = false;
        if (!svg.empty()) {
            if (code_channel_ >= 0) {
                errorfmt("cannot write {}: the image has a {} channel and {} too; give the boundaries one way",
                         name, kCodeChannel, kBoundariesAttribute);
                return false;
            }
            if (svg == kDetectBoundaries)
                detect_ = true;  // from the pixels, once they are all written
            else
                boundary_codes_ = codes_from_svg(svg, spec.width, spec.height, point_bits);
        }

        auto img = std::make_unique<Image>(spec.width, spec.height, int(names.size()), point_bits);
        img->set_channel_names(names);
        img->set_model(make_options_.model);
        // Native layout: a float per sample channel and a uint32 code, 4 bytes each.
        m_spec = spec;
        m_spec.set_format(OIIO::TypeFloat);
        if (code_channel_ >= 0) {
            m_spec.channelformats.assign(std::size_t(spec.nchannels), OIIO::TypeFloat);
            m_spec.channelformats[std::size_t(code_channel_)] = OIIO::TypeUInt32;
        }
        image_ = std::move(img);
        path_ = name;
        return true;
    } catch (const std::exception& e) {
        errorfmt("cannot write {}: {}", name, e.what());
        return false;
    }
}

bool BixelOutput::write_scanline(int y, int z, OIIO::TypeDesc format, const void* data, OIIO::stride_t xstride) {
    if (!image_) {
        errorfmt("write_scanline called without an open bixel file");
        return false;
    }
    const int row = y - m_spec.y;
    if (z != m_spec.z || row < 0 || row >= m_spec.height) {
        errorfmt("scanline {} is outside the image", y);
        return false;
    }
    const auto* native = static_cast<const unsigned char*>(
        to_native_scanline(format, data, xstride, scratch_, 0, y, z));
    const int N = m_spec.nchannels;
    for (int x = 0; x < m_spec.width; ++x) {
        float* sample = image_->sample(x, row);
        for (int c = 0; c < N; ++c) {
            const unsigned char* v = native + (std::size_t(x) * N + c) * 4;
            if (c != code_channel_) {
                std::memcpy(sample++, v, sizeof(float));
                continue;
            }
            std::uint32_t code;
            std::memcpy(&code, v, sizeof code);
            const int p = image_->point_bits();
            if (code >= Code::value_limit(p)) {
                errorfmt("cannot write {}: {} holds {} at column {}, row {}; with {} {} codes are 0-{}", path_,
                         kCodeChannel, code, x, row, kPointBitsAttribute, p, Code::value_limit(p) - 1);
                image_.reset();  // nothing is written for a refused image
                return false;
            }
            image_->set_code(x, row, Code(std::uint16_t(code), p));
        }
    }
    return true;
}

bool BixelOutput::close() {
    if (!image_) return true;
    bool ok = true;
    try {
        if (code_channel_ >= 0) {
            write(path_, *image_, options_);
        } else {
            if (detect_) {
                RasterizeOptions raster_options;
                raster_options.point_bits = image_->point_bits();
                raster_options.threads = make_options_.threads;
                boundary_codes_ = rasterize_detected(*image_, raster_options).codes;
            }
            if (boundary_codes_) image_->codes() = std::move(*boundary_codes_);
            write(path_, make(*image_, make_options_), options_);
        }
    } catch (const std::exception& e) {
        errorfmt("{}", e.what());
        ok = false;
    }
    image_.reset();
    boundary_codes_.reset();
    return ok;
}

}  // namespace

OIIO::ImageOutput* create_output() { return new BixelOutput; }

}  // namespace bixels::oiio
