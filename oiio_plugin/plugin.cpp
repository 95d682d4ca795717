// The entry points OpenImageIO looks up in bixel.imageio.so, and metadata conversion.
#include "plugin.hpp"

#include <type_traits>
#include <variant>

namespace bixels::oiio {

void add_metadata(OIIO::ImageSpec& spec, const Metadata& metadata) {
    for (const auto& [name, value] : metadata)
        std::visit(
            [&, &name = name](const auto& v) {
                using T = std::decay_t<decltype(v)>;
                if constexpr (std::is_same_v<T, double>) spec.attribute(name, OIIO::TypeDesc::DOUBLE, &v);
                else spec.attribute(name, v);
            },
            value);
}

Metadata metadata_of(const OIIO::ImageSpec& spec) {
    Metadata out;
    for (const OIIO::ParamValue& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (name.empty() || reserved_attribute(name) || p.nvalues() != 1) continue;
        const OIIO::TypeDesc t = p.type();
        if (t == OIIO::TypeInt) out.emplace_back(name, p.get_int());
        else if (t == OIIO::TypeFloat) out.emplace_back(name, p.get_float());
        else if (t == OIIO::TypeDesc::DOUBLE) out.emplace_back(name, p.get<double>());
        else if (t == OIIO::TypeString) out.emplace_back(name, p.get_string());
    }
    return out;
}

}  // namespace bixels::oiio

OIIO_PLUGIN_EXPORTS_BEGIN

OIIO_EXPORT int bixel_imageio_version = OIIO_PLUGIN_VERSION;

OIIO_EXPORT const char* bixel_imageio_library_version() { return "bixels " BIXELS_VERSION; }

OIIO_EXPORT OIIO::ImageInput* bixel_input_imageio_create() { return bixels::oiio::create_input(); }

OIIO_EXPORT const char* bixel_input_extensions[] = {"bxl", nullptr};

OIIO_EXPORT OIIO::ImageOutput* bixel_output_imageio_create() { return bixels::oiio::create_output(); }

OIIO_EXPORT const char* bixel_output_extensions[] = {"bxl", nullptr};

OIIO_PLUGIN_EXPORTS_END
