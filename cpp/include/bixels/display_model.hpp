// What a display is (spec section 6): the model and the filter, with the one set of names
// every surface uses (C++, Python, the command line, the plugin's hints and attributes and
// the file's bixel:model). Defaults live in the options structs that hold these.
#pragma once

#include <string>

namespace bixels {

enum class DisplayModel {
    Area,   // the bixel image filtered onto the output grid, exactly (spec version 2)
    Paper,  // the paper's: bilinear at the pixel centre plus the filtered residue
};

enum class RenderFilter {
    Box,   // the output pixel's footprint: area sampling
    Tent,  // separable tent of one output pixel radius
};

// "area" / "paper" and "box" / "tent".
std::string model_name(DisplayModel model);
std::string filter_name(RenderFilter filter);

// The inverse of the names above; throws bixels::Error naming `what` (the parameter or
// attribute that held the text) and the accepted names.
DisplayModel parse_model(const std::string& name, const std::string& what = "model");
RenderFilter parse_filter(const std::string& name, const std::string& what = "filter");

}  // namespace bixels
