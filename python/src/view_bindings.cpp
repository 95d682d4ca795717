// The viewer's GPU tables (bixels view): bixels._core.view_tables and its layout constants.
#include <algorithm>

#include "bindings.hpp"
#include "bixels/view_tables.hpp"

namespace bixels::python {

void bind_view(py::module_& m) {
    m.def(
        "view_tables",
        [](const Image& img, int channels, int threads) {
            ViewTables t;
            {
                const ImageRead read(img, "view_tables");
                py::gil_scoped_release release;
                view_tables(t, read.image(), channels, threads);
            }
            py::array_t<std::int32_t> tiles({py::ssize_t(t.tiles_y), py::ssize_t(t.tiles_x)});
            std::copy(t.tile_record.begin(), t.tile_record.end(), tiles.mutable_data());
            py::array_t<float> records(
                {py::ssize_t(t.record_count()), py::ssize_t(t.texels_per_record()), py::ssize_t(4)});
            std::copy(t.records.begin(), t.records.end(), records.mutable_data());
            return py::make_tuple(tiles, records);
        },
        py::arg("img"), py::arg("channels"), py::arg("threads") = 0, R"doc(
What a GPU needs to display img (the viewer, bixels view): (tile_record, records).
tile_record: int32 (H-1, W-1), each tile's record index or -1 for a tile with no cut side.
records: float32 (N, VIEW_HEADER_TEXELS + VIEW_MAX_REGIONS * channels, 4), per boundary tile:
(bpx, bpy, cut sides as bits, cut count), the four sides' crossing parameters, then each
region slot's residue (with boundaries minus bilinear) for the first `channels` channels as
coefficients of (1, dx, dy, dx dy), made by the patch code render uses. Region slots: sector k
starts at the k-th crossing in walk order A -> B -> C -> D; a dangling end's slots 0 and 1 are
the near parts holding the cut side's first and second corner.
)doc");
    m.attr("VIEW_HEADER_TEXELS") = ViewTables::kHeaderTexels;
    m.attr("VIEW_MAX_REGIONS") = ViewTables::kMaxRegions;
}

}  // namespace bixels::python
