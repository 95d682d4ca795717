// Internal to resampling: the regions of a bixel image taken globally, as connected
// components of samples over intact sample edges. A tile region holds at least one tile
// corner, and all the corners it holds are joined along intact tile sides, so the region
// of any point is the component of its region's first corner.
#pragma once

#include <vector>

#include "bixels/image.hpp"

namespace bixels::resample {

class SourceRegions {
public:
    // Requires an image of at least 2 x 2 samples.
    explicit SourceRegions(const Image& img);

    int count() const { return count_; }
    // The component of sample (x, y), 0 .. count() - 1.
    int of_sample(int x, int y) const { return label_[std::size_t(y) * width_ + x]; }
    // The component holding the point (px, py), clamped to the image; -1 for NaN.
    int at(const Image& img, double px, double py) const;

private:
    int width_ = 0, count_ = 0;
    std::vector<int> label_;
};

}  // namespace bixels::resample
