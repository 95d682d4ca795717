// The bixel.imageio plugin: OpenImageIO reads and writes bixel files (.bxl) through the
// bixels C++ library. Shared by the reader, the writer and the exported entry points.
#pragma once

#include <OpenImageIO/imageio.h>

#include "bixels/exr_io.hpp"

namespace bixels::oiio {

OIIO::ImageInput* create_input();
OIIO::ImageOutput* create_output();

// File attributes to spec attributes and back. Spec attributes whose type the file cannot
// hold, or whose names the file layout reserves, are left out.
void add_metadata(OIIO::ImageSpec& spec, const Metadata& metadata);
Metadata metadata_of(const OIIO::ImageSpec& spec);

// The threads a reader or writer uses: its own setting (ImageInput/ImageOutput::threads()),
// or when that is 0 OpenImageIO's global "threads" attribute, as OpenImageIO's own plugins
// do; 0 there too means all cores.
inline int plugin_threads(int own) { return own ? own : OIIO::get_int_attribute("threads", 0); }

}  // namespace bixels::oiio
