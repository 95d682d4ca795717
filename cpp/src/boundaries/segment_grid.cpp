#include "boundaries/segment_grid.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace bixels::refinement {

SegmentGrid::SegmentGrid(const std::vector<Polyline>& lines, int width, int height, double margin)
    : x0_(-int(margin) - 2), y0_(-int(margin) - 2), w_(width + 2 * (int(margin) + 2)),
      h_(height + 2 * (int(margin) + 2)) {
    std::vector<std::pair<int, int>> entries;  // (cell, segment)
    for (int l = 0; l < int(lines.size()); ++l)
        for (int s = 0; s + 1 < int(lines[std::size_t(l)].size()); ++s) {
            const Point a = lines[std::size_t(l)][std::size_t(s)], b = lines[std::size_t(l)][std::size_t(s) + 1];
            // Cells clamped in floating point first: points may lie far off the image.
            const auto cell = [](double v, int origin, int size) {
                return int(std::floor(std::clamp(v - origin, -1.0, double(size))));
            };
            const int cx0 = std::max(0, cell(std::min(a.x, b.x) - kForeign, x0_, w_));
            const int cx1 = std::min(w_ - 1, cell(std::max(a.x, b.x) + kForeign, x0_, w_));
            const int cy0 = std::max(0, cell(std::min(a.y, b.y) - kForeign, y0_, h_));
            const int cy1 = std::min(h_ - 1, cell(std::max(a.y, b.y) + kForeign, y0_, h_));
            for (int cy = cy0; cy <= cy1; ++cy)
                for (int cx = cx0; cx <= cx1; ++cx) entries.emplace_back(cy * w_ + cx, int(segments_.size()));
            segments_.push_back({l, s, a, b});
        }
    start_.assign(std::size_t(w_) * std::size_t(h_) + 1, 0);
    for (const auto& e : entries) ++start_[std::size_t(e.first) + 1];
    for (std::size_t k = 1; k < start_.size(); ++k) start_[k] += start_[k - 1];
    ids_.resize(entries.size());
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    for (const auto& e : entries) ids_[std::size_t(fill[std::size_t(e.first)]++)] = e.second;
}

}  // namespace bixels::refinement
