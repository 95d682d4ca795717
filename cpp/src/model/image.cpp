#include "bixels/image.hpp"

#include <limits>
#include <utility>

#include "bixels/error.hpp"
#include "bixels/output_size.hpp"
#include "bixels/tile.hpp"

namespace bixels {

namespace {

void check_size(int width, int height, int channels) {
    if (width < 1 || height < 1)
        throw Error("bixel image size " + std::to_string(width) + " x " + std::to_string(height) +
                    " is empty");
    if (channels < 1) throw Error("bixel image needs at least one channel");
    const double floats = double(width) * double(height) * double(channels);
    check_fits_in_memory(floats * sizeof(float) + 2.0 * double(width) * double(height),
                         "bixel image " + std::to_string(width) + " x " + std::to_string(height) + " x " +
                             std::to_string(channels));
}

}  // namespace

Image::Image(int width, int height, int channels, int point_bits) {
    check_size(width, height, channels);
    width_ = width;
    height_ = height;
    channels_ = channels;
    samples_.assign(sample_count() * std::size_t(channels), 0.0f);
    codes_ = CodeGrid(width, height, point_bits);
    channel_names_ = default_channel_names(channels);
}

Image::Image(int width, int height, int channels, std::vector<float> samples, CodeGrid codes) {
    check_size(width, height, channels);
    width_ = width;
    height_ = height;
    channels_ = channels;
    if (samples.size() != sample_count() * std::size_t(channels))
        throw Error("bixel image samples hold " + std::to_string(samples.size()) +
                    " values, expected " + std::to_string(sample_count() * channels));
    if (codes.width() != width || codes.height() != height)
        throw Error("bixel image codes are " + std::to_string(codes.width()) + " x " +
                    std::to_string(codes.height()) + ", expected " + std::to_string(width) + " x " +
                    std::to_string(height));
    samples_ = std::move(samples);
    codes_ = std::move(codes);
    channel_names_ = default_channel_names(channels);
}

Image::Image(int width, int height, int channels, std::vector<float> samples, std::vector<std::uint8_t> codes)
    : Image(width, height, channels, std::move(samples),
            codes.empty() ? CodeGrid(width, height) : CodeGrid(width, height, std::move(codes))) {}

bool Image::has_boundaries() const {
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x)
            if (!h_intact(x, y) || !v_intact(x, y)) return true;
    return false;
}

void Image::set_channel_names(std::vector<std::string> names) {
    if (int(names.size()) != channels_)
        throw Error("bixel image has " + std::to_string(channels_) + " channels but " +
                    std::to_string(names.size()) + " channel names were given");
    channel_names_ = std::move(names);
}

std::vector<std::string> Image::default_channel_names(int channels) {
    switch (channels) {
        case 1: return {"Y"};
        case 2: return {"Y", "A"};
        case 3: return {"R", "G", "B"};
        case 4: return {"R", "G", "B", "A"};
        default: {
            std::vector<std::string> names;
            for (int c = 0; c < channels; ++c) names.push_back("c" + std::to_string(c));
            return names;
        }
    }
}

Code Image::canonical_code(int x, int y) const {
    const bool v = v_intact(x, y), h = h_intact(x, y);
    // The point bits belong to tile (x, y): keep them only where that tile exists and has a
    // cut side.
    const bool has_point = x + 1 < width_ && y + 1 < height_ && tile_has_cut(codes(), x, y);
    const Code c = code(x, y);
    return Code::make(v, h, has_point ? c.i() : 0, has_point ? c.j() : 0, c.point_bits);
}

void Image::canonicalize_codes() {
    // In place, so that views of the codes stay valid: a canonical code changes only what no
    // reader reads (outer V and H, point bits of tiles without a cut side), so the codes
    // not yet rewritten give the same canonical form.
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) codes_.set_code(x, y, canonical_code(x, y));
}

}  // namespace bixels
