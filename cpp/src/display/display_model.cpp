#include "bixels/display_model.hpp"

#include "bixels/error.hpp"

namespace bixels {

std::string model_name(DisplayModel model) { return model == DisplayModel::Paper ? "paper" : "area"; }

std::string filter_name(RenderFilter filter) { return filter == RenderFilter::Tent ? "tent" : "box"; }

DisplayModel parse_model(const std::string& name, const std::string& what) {
    if (name == "area") return DisplayModel::Area;
    if (name == "paper") return DisplayModel::Paper;
    throw Error(what + " must be \"area\" or \"paper\", got \"" + name + "\"");
}

RenderFilter parse_filter(const std::string& name, const std::string& what) {
    if (name == "box") return RenderFilter::Box;
    if (name == "tent") return RenderFilter::Tent;
    throw Error(what + " must be \"box\" or \"tent\", got \"" + name + "\"");
}

}  // namespace bixels
