// The bixel image: W x H samples of C float channels, each with one code (spec section 2).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bixels/code.hpp"
#include "bixels/code_grid.hpp"
#include "bixels/display_model.hpp"

namespace bixels {

class Image {
public:
    Image() = default;
    // Samples zero, no boundaries, codes with p point bits. Channel names default by
    // count: Y; Y,A; R,G,B; R,G,B,A; otherwise c0, c1, ...
    Image(int width, int height, int channels, int point_bits = Code::kPaperPointBits);
    // Takes ownership of row-major (y, x, c) samples and the codes; sizes are checked.
    Image(int width, int height, int channels, std::vector<float> samples, CodeGrid codes);
    // The paper's code bytes (p = 3), row-major (y, x); empty: no boundaries.
    Image(int width, int height, int channels, std::vector<float> samples, std::vector<std::uint8_t> codes);

    int width() const { return width_; }
    int height() const { return height_; }
    int channels() const { return channels_; }
    std::size_t sample_count() const { return std::size_t(width_) * std::size_t(height_); }

    float* samples() { return samples_.data(); }
    const float* samples() const { return samples_.data(); }
    // The codes and their point bits (spec section 2a), which all the boundary topology reads
    // (code_grid.hpp).
    CodeGrid& codes() { return codes_; }
    const CodeGrid& codes() const { return codes_; }
    int point_bits() const { return codes_.point_bits(); }

    const float* sample(int x, int y) const {
        return samples_.data() + (std::size_t(y) * width_ + x) * channels_;
    }
    float* sample(int x, int y) {
        return samples_.data() + (std::size_t(y) * width_ + x) * channels_;
    }
    Code code(int x, int y) const { return codes_.code(x, y); }
    void set_code(int x, int y, Code c) { codes_.set_code(x, y, c); }

    bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }

    // Is the sample edge (x,y)-(x+1,y), or (x,y)-(x,y+1), intact? As CodeGrid says.
    bool h_intact(int x, int y) const { return codes_.h_intact(x, y); }
    bool v_intact(int x, int y) const { return codes_.v_intact(x, y); }

    // The display model the samples were made for (spec sections 6 and 8): render and
    // warp show the image with it unless told otherwise. New images: Area.
    DisplayModel model() const { return model_; }
    void set_model(DisplayModel model) { model_ = model; }

    // True when some sample edge is cut.
    bool has_boundaries() const;

    const std::vector<std::string>& channel_names() const { return channel_names_; }
    void set_channel_names(std::vector<std::string> names);
    static std::vector<std::string> default_channel_names(int channels);

    // Writers' form of a code (spec section 2): V of the last row and H of the last column
    // set, point bits zero where they carry no meaning. Evaluation reads it the same.
    Code canonical_code(int x, int y) const;
    // Rewrites every code in the writers' form.
    void canonicalize_codes();

private:
    int width_ = 0, height_ = 0, channels_ = 0;
    std::vector<float> samples_;
    CodeGrid codes_;
    std::vector<std::string> channel_names_;
    DisplayModel model_ = DisplayModel::Area;
};

}  // namespace bixels
