// Reading bixel files through OpenImageIO.
//
// By default the image is the anti-aliased display (bixels::render) at scale 1, with the
// sample channels' names, under the file's model and render's default filter. Config
// hints: "bixel:scale" (int or float) renders enlarged; "bixel:model" ("area", "paper")
// and "bixel:filter" ("box", "tent") choose the display; "bixel:raw" 1 gives the stored
// samples plus bixel.code as UINT. The spec's "bixel:model" and "bixel:pointBits" are the
// file's. open() reads only the
// header (except for a scale other than 1, whose output size needs the image); the samples
// are loaded on the first read. read_native_scanline(s) may be called from several threads:
// the loaded image is immutable, and reads of fewer rows than a strip (single rows,
// ImageCache tiles) come from a strip of rendered rows cached under a mutex. Larger reads
// render straight into the caller's buffer, a strip at a time, never the whole image at once.
//
// An OpenEXR file that is not a valid bixel file (a wrong-typed code channel, say) opens
// with a 1 x 1 placeholder spec whose "bixel:error" attribute says why, and every read
// fails with that message: were open() to fail, OpenImageIO would quietly hand the file
// to its openexr reader instead. Only a file named .bxl gets the placeholder; for another
// name this reader is only OpenImageIO's fallback, and open() fails with the message.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <OpenImageIO/filesystem.h>  // IOProxy: imageio.h only declares it

#include "bixels/error.hpp"
#include "bixels/render.hpp"
#include "plugin.hpp"

namespace bixels::oiio {

namespace {

class BixelInput final : public OIIO::ImageInput {
public:
    ~BixelInput() override { close(); }
    const char* format_name() const override { return "bixel"; }
    int supports(OIIO::string_view feature) const override { return feature == "arbitrary_metadata"; }

    using OIIO::ImageInput::valid_file;
    bool valid_file(const std::string& filename) const override;
#if OIIO_VERSION >= OIIO_MAKE_VERSION(2, 5, 2)  // added to OpenImageIO in 2.5 (PR #3826)
    bool valid_file(OIIO::Filesystem::IOProxy* io) const override {
        return io && valid_file(io->filename());
    }
#endif

    bool open(const std::string& name, OIIO::ImageSpec& newspec) override {
        return open(name, newspec, OIIO::ImageSpec());
    }
    bool open(const std::string& name, OIIO::ImageSpec& newspec, const OIIO::ImageSpec& config) override;
    bool close() override;

    using OIIO::ImageInput::read_native_scanlines;
    bool read_native_scanline(int subimage, int miplevel, int y, int z, void* data) override;
    bool read_native_scanlines(int subimage, int miplevel, int ybegin, int yend, int z, void* data) override;

private:
    // The loaded samples, or null after reporting why they could not be loaded.
    const Image* image();
    // Rows [y0, y1) of the output, in native layout, into data.
    bool produce(const Image& img, int y0, int y1, void* data);
    // Rows of a cached strip: about 2^20 output pixels.
    int strip_rows() const { return std::max(1, (1 << 20) / m_spec.width); }

    std::string path_;
    std::string refused_;  // why an OpenEXR file is not a bixel file; empty when it is
    bool raw_ = false;
    RenderOptions render_;
    std::mutex mutex_;
    std::unique_ptr<const Image> image_;
    // A strip of rendered rows [strip_y0_, strip_y1_) for small reads.
    int strip_y0_ = 0, strip_y1_ = 0;
    std::vector<float> strip_;
};

// A numeric config hint, given as an int ("--iconfig bixel:scale 4") or a float ("2.5").
double number_hint(const OIIO::ImageSpec& config, const char* name, double fallback) {
    const OIIO::ParamValue* p = config.find_attribute(name);
    if (!p) return fallback;
    if (p->type() == OIIO::TypeInt) return p->get_int();
    if (p->type() == OIIO::TypeFloat) return p->get_float();
    if (p->type() == OIIO::TypeDesc::DOUBLE) return p->get<double>();
    throw Error(std::string("config hint ") + name + " must be a number, got " + p->get_string());
}

// The hint bixel:raw: absent, or the int 0 (rendered) or 1 (raw); anything else is refused,
// not read as a truth value.
bool raw_hint(const OIIO::ImageSpec& config) {
    const OIIO::ParamValue* p = config.find_attribute("bixel:raw");
    if (!p) return false;
    if (p->type() == OIIO::TypeInt && (p->get_int() == 0 || p->get_int() == 1)) return p->get_int() == 1;
    throw Error("config hint bixel:raw must be 0 (rendered) or 1 (raw samples), got " +
                std::string(p->type().c_str()) + " " + p->get_string());
}

// Whether the file's name ends in .bxl (in any case): OpenImageIO picks this reader for it.
bool named_bxl(const std::string& name) {
    std::string ext = OIIO::Filesystem::extension(name, false);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return ext == "bxl";
}

bool BixelInput::valid_file(const std::string& filename) const {
    try {
        return read_info(filename).has_codes;
    } catch (const std::exception&) {
        return false;
    }
}

bool BixelInput::open(const std::string& name, OIIO::ImageSpec& newspec, const OIIO::ImageSpec& config) {
    close();
    try {
        const FileInfo info = read_info(name);
        path_ = name;
        raw_ = raw_hint(config);
        render_ = RenderOptions();
        render_.scale = number_hint(config, "bixel:scale", render_.scale);
        render_.threads = plugin_threads(threads());
        if (const std::string model = config.get_string_attribute(kModelAttribute); !model.empty())
            render_.model = parse_model(model, kModelAttribute);
        render_.filter = parse_filter(config.get_string_attribute("bixel:filter", filter_name(render_.filter)),
                                      "bixel:filter");
        int width = info.width, height = info.height;
        if (!raw_ && render_.scale != 1.0) {
            image_ = std::make_unique<const Image>(read(name, nullptr, ReadOptions{render_.threads}));
            render_size(*image_, render_.scale, width, height);
        }
        const int C = int(info.channel_names.size());
        OIIO::ImageSpec spec(width, height, C + (raw_ ? 1 : 0), OIIO::TypeFloat);
        spec.channelnames = info.channel_names;
        if (raw_) {
            spec.channelnames.push_back(kCodeChannel);
            spec.channelformats.assign(std::size_t(C), OIIO::TypeFloat);
            spec.channelformats.push_back(OIIO::TypeUInt32);
        }
        const auto alpha = std::find(info.channel_names.begin(), info.channel_names.end(), "A");
        spec.alpha_channel = alpha == info.channel_names.end() ? -1 : int(alpha - info.channel_names.begin());
        spec.attribute("compression", info.compression);
        add_metadata(spec, info.metadata);
        spec.attribute(kVersionAttribute, info.version);
        spec.attribute(kModelAttribute, model_name(info.model));
        spec.attribute(kPointBitsAttribute, info.point_bits);
        spec.attribute("bixel:raw", raw_ ? 1 : 0);
        if (!raw_) spec.attribute("bixel:scale", float(render_.scale));
        m_spec = spec;
        newspec = m_spec;
        return true;
    } catch (const FileError& e) {
        // The placeholder only where OpenImageIO chose this reader by the .bxl name. Reached as
        // a fallback (an .exr that OpenImageIO's openexr reader could not open), it would be
        // taken as a success and the failure then reported as "unknown error".
        if (!is_openexr_file(name) || !named_bxl(name)) {
            errorfmt("{}", e.what());
            close();
            return false;
        }
        refused_ = e.what();
        m_spec = OIIO::ImageSpec(1, 1, 1, OIIO::TypeFloat);
        m_spec.attribute("bixel:error", refused_);
        newspec = m_spec;
        return true;
    } catch (const std::exception& e) {
        errorfmt("{}", e.what());
        close();
        return false;
    }
}

bool BixelInput::close() {
    std::lock_guard<std::mutex> lock(mutex_);
    refused_.clear();
    image_.reset();
    strip_.clear();
    strip_y0_ = strip_y1_ = 0;
    return true;
}

const Image* BixelInput::image() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!refused_.empty()) {
        errorfmt("{}", refused_);
        return nullptr;
    }
    if (!image_) {
        try {
            image_ = std::make_unique<const Image>(read(path_, nullptr, ReadOptions{render_.threads}));
        } catch (const std::exception& e) {
            errorfmt("{}", e.what());
            return nullptr;
        }
    }
    return image_.get();
}

bool BixelInput::produce(const Image& img, int y0, int y1, void* data) {
    const int W = m_spec.width, C = img.channels();
    try {
        if (!raw_) {
            // A strip at a time, so that the renderer's working memory stays bounded.
            for (int y = y0; y < y1; y += strip_rows())
                render(static_cast<float*>(data) + std::size_t(y - y0) * std::size_t(W) * std::size_t(C), img,
                       render_, RenderRoi{0, y, W, std::min(y1, y + strip_rows())});
            return true;
        }
        // Raw: C floats and one uint32 code per pixel, as the spec's channel formats say.
        auto* out = static_cast<unsigned char*>(data);
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x) {
                std::memcpy(out, img.sample(x, y), sizeof(float) * std::size_t(C));
                const std::uint32_t code = img.code(x, y).bits;
                std::memcpy(out + sizeof(float) * std::size_t(C), &code, sizeof code);
                out += sizeof(float) * std::size_t(C) + sizeof code;
            }
        return true;
    } catch (const std::exception& e) {
        errorfmt("{}", e.what());
        return false;
    }
}

bool BixelInput::read_native_scanlines(int subimage, int miplevel, int ybegin, int yend, int z, void* data) {
    if (subimage != 0 || miplevel != 0 || ybegin < 0 || yend > m_spec.height || ybegin > yend) {
        errorfmt("no scanlines [{}, {}) of subimage {}, MIP level {}: the image has rows [0, {}) of one level",
                 ybegin, yend, subimage, miplevel, m_spec.height);
        return false;
    }
    if (!raw_ && yend - ybegin < strip_rows()) {
        // Few rows (an ImageCache tile, say): from the cached strip, not a render of their own.
        const std::size_t row_bytes = m_spec.scanline_bytes(true);
        for (int y = ybegin; y < yend; ++y)
            if (!read_native_scanline(subimage, miplevel, y, z,
                                      static_cast<unsigned char*>(data) + row_bytes * std::size_t(y - ybegin)))
                return false;
        return true;
    }
    const Image* img = image();
    return img && produce(*img, ybegin, yend, data);
}

bool BixelInput::read_native_scanline(int subimage, int miplevel, int y, int /*z*/, void* data) {
    if (subimage != 0 || miplevel != 0 || y < 0 || y >= m_spec.height) {
        errorfmt("no scanline {} of subimage {}, MIP level {}: the image has rows [0, {}) of one level", y,
                 subimage, miplevel, m_spec.height);
        return false;
    }
    const Image* img = image();
    if (!img) return false;
    if (raw_) return produce(*img, y, y + 1, data);
    const std::size_t row = std::size_t(m_spec.width) * std::size_t(img->channels());
    std::lock_guard<std::mutex> lock(mutex_);
    if (y < strip_y0_ || y >= strip_y1_) {
        const int rows = strip_rows();
        const int y0 = y - y % rows, y1 = std::min(m_spec.height, y0 + rows);
        try {
            strip_.resize(row * std::size_t(y1 - y0));
        } catch (const std::exception& e) {  // nothing may be thrown into OpenImageIO
            errorfmt("cannot hold a strip of {} rows: {}", y1 - y0, e.what());
            return false;
        }
        strip_y0_ = strip_y1_ = 0;
        if (!produce(*img, y0, y1, strip_.data())) return false;
        strip_y0_ = y0;
        strip_y1_ = y1;
    }
    std::memcpy(data, strip_.data() + row * std::size_t(y - strip_y0_), row * sizeof(float));
    return true;
}

}  // namespace

OIIO::ImageInput* create_input() { return new BixelInput; }

}  // namespace bixels::oiio
