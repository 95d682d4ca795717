#include "bixels/resize.hpp"

#include <cmath>
#include <string>

#include "bixels/coordinate_map.hpp"
#include "bixels/error.hpp"
#include "bixels/output_size.hpp"

namespace bixels {

namespace {

// The grid of new sample X at source (X + 0.5) / s - 0.5 on each axis.
Image resize_by(const Image& src, double scale_x, double scale_y, int width, int height,
                const ResampleOptions& options, ResizeReport* report) {
    const AffineMap forward = AffineMap::resize(scale_x, scale_y);
    const AffineMap inverse = forward.inverse();
    return warp_bixels(src, inverse, &forward, width, height, options, report);
}

}  // namespace

void resize_size(const Image& src, double scale_x, double scale_y, int& width, int& height) {
    const int w = scaled_size(src.width(), scale_x, "resize", "x");
    const int h = scaled_size(src.height(), scale_y, "resize", "y");
    if (w < 2 || h < 2)
        throw Error("resize by (" + std::to_string(scale_x) + ", " + std::to_string(scale_y) + ") turns " +
                    std::to_string(src.width()) + " x " + std::to_string(src.height()) + " samples into " +
                    std::to_string(w) + " x " + std::to_string(h) + "; a bixel image needs at least 2 x 2");
    width = w;
    height = h;
}

void resize(Image& dst, const Image& src, const ResampleOptions& options, ResizeReport* report) {
    dst = resize_to(src, dst.width(), dst.height(), options, report);
}

Image resize(const Image& src, double scale_x, double scale_y, const ResampleOptions& options, ResizeReport* report) {
    int width, height;
    resize_size(src, scale_x, scale_y, width, height);
    return resize_by(src, scale_x, scale_y, width, height, options, report);
}

Image resize_to(const Image& src, int width, int height, const ResampleOptions& options, ResizeReport* report) {
    if (width < 2 || height < 2)
        throw Error("resize needs an output of at least 2 x 2 samples, got " + std::to_string(width) + " x " +
                    std::to_string(height));
    if (src.width() < 2 || src.height() < 2)
        throw Error("resize needs a source of at least 2 x 2 samples, got " + std::to_string(src.width()) + " x " +
                    std::to_string(src.height()));
    return resize_by(src, double(width) / src.width(), double(height) / src.height(), width, height, options,
                     report);
}

}  // namespace bixels
