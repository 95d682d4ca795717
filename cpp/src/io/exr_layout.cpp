#include "io/exr_layout.hpp"

#include <algorithm>
#include <array>
#include <mutex>

#include <OpenEXR/IlmThread.h>
#include <OpenEXR/ImfThreading.h>

#include "bixels/exr_io.hpp"
#include "bixels/parallel.hpp"

namespace bixels {

namespace {

// In OpenEXR's enum order, so that the index is the Imf::Compression value.
const std::array<const char*, Imf::NUM_COMPRESSION_METHODS> kCompressionNames = {
    "none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"};

}  // namespace

const std::vector<std::string>& compression_names() {
    static const std::vector<std::string> names(kCompressionNames.begin(), kCompressionNames.end());
    return names;
}

bool reserved_attribute(const std::string& name) {
    static const char* const required[] = {
        "channels",         "compression",       "dataWindow", "displayWindow", "lineOrder",
        "pixelAspectRatio", "screenWindowCenter", "screenWindowWidth", "tiles",   "type",
        "name",             "version",            "chunkCount"};
    if (name.rfind("bixel:", 0) == 0) return true;
    return std::find_if(std::begin(required), std::end(required),
                        [&](const char* r) { return name == r; }) != std::end(required);
}

namespace exr_layout {

Imf::Compression compression_from_name(const std::string& name) {
    for (std::size_t i = 0; i < kCompressionNames.size(); ++i)
        if (name == kCompressionNames[i]) return Imf::Compression(i);
    std::string known;
    for (const char* n : kCompressionNames) known += (known.empty() ? "" : ", ") + std::string(n);
    throw Error("unknown EXR compression '" + name + "'; known: " + known);
}

std::string compression_name(Imf::Compression c) {
    const std::size_t i = std::size_t(c);
    return i < kCompressionNames.size() ? kCompressionNames[i] : "unknown";
}

int exr_threads(int threads) {
    const int n = resolve_threads(threads);
    static std::mutex growing;
    std::lock_guard<std::mutex> hold(growing);
    if (n > 1 && IlmThread::supportsThreads() && Imf::globalThreadCount() < n) Imf::setGlobalThreadCount(n);
    return n > 1 ? n : 0;  // 0: decode in this thread
}

}  // namespace exr_layout

}  // namespace bixels
