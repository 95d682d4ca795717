// Which pixels a local two-colour fit (two_colour_fit.hpp) may use: a pixel near a
// boundary other than the one fitted is mixed with a third colour, and two flat colours do
// not explain it. Refinement and detection's judges of corners ask the same question.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "bixels/polyline.hpp"

namespace bixels::refinement {

inline constexpr double kForeign = 0.75;  // px: a pixel whose centre is this near another boundary is mixed

// The distance from p to the segment a-b. (By sqrt, not std::hypot: this runs for every
// pixel near every chain, and hypot's guard against overflow cost a tenth of refinement's
// time.)
inline double segment_distance(Point p, Point a, Point b) {
    const double abx = b.x - a.x, aby = b.y - a.y, apx = p.x - a.x, apy = p.y - a.y;
    const double len2 = abx * abx + aby * aby;
    const double s = len2 > 0 ? std::clamp((apx * abx + apy * aby) / len2, 0.0, 1.0) : 0.0;
    const double ox = apx - s * abx, oy = apy - s * aby;
    return std::sqrt(ox * ox + oy * oy);
}

// Segments of polylines bucketed by the unit cells they come within kForeign of, for the
// question "is another boundary near this pixel". Cells reach `margin` px past the image,
// for points fitted there.
class SegmentGrid {
public:
    SegmentGrid(const std::vector<Polyline>& lines, int width, int height, double margin);

    // True when a segment other than those `own` accepts (line, segment index, ends)
    // passes within kForeign of p.
    template <class Own>
    bool foreign_near(Point p, const Own& own) const {
        const int cx = int(std::floor(p.x)) - x0_, cy = int(std::floor(p.y)) - y0_;
        if (cx < 0 || cy < 0 || cx >= w_ || cy >= h_) return false;
        const std::size_t cell = std::size_t(cy) * std::size_t(w_) + std::size_t(cx);
        for (int k = start_[cell]; k < start_[cell + 1]; ++k) {
            const Segment& s = segments_[std::size_t(ids_[std::size_t(k)])];
            if (segment_distance(p, s.a, s.b) < kForeign && !own(s.line, s.index, s.a, s.b)) return true;
        }
        return false;
    }

private:
    struct Segment {
        int line, index;
        Point a, b;
    };
    int x0_, y0_, w_, h_;
    std::vector<Segment> segments_;
    std::vector<int> start_, ids_;
};

}  // namespace bixels::refinement
