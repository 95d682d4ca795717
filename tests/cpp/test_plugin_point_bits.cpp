// Finer points (spec section 2a) through the OpenImageIO plugin: a raw read of a file of any
// p says bixel:pointBits p and gives its codes as stored; writing that back through the
// plugin keeps p and the codes; codes beyond p's range are refused.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <string>
#include <vector>

#include "bixels/exr_io.hpp"
#include "boundary_oracle.hpp"
#include "random_bixels.hpp"

namespace {

void use_the_plugin() {
    static std::once_flag once;
    std::call_once(once, [] { OIIO::attribute("plugin_searchpath", std::string(BIXELS_PLUGIN_DIR)); });
}

std::string temp_path(const std::string& name) {
    return testing::TempDir() + "bixels_plugin_p_" + std::to_string(::getpid()) + "_" + name;
}

// A raw read: the spec and the native pixels (floats, then the code as a uint32).
struct Raw {
    OIIO::ImageSpec spec;
    std::vector<unsigned char> pixels;
};

Raw read_raw(const std::string& path) {
    use_the_plugin();
    OIIO::ImageSpec config;
    config.attribute("bixel:raw", 1);
    auto in = OIIO::ImageInput::open(path, &config);
    EXPECT_TRUE(in) << OIIO::geterror();
    Raw r;
    if (!in) return r;
    EXPECT_STREQ(in->format_name(), "bixel");
    r.spec = in->spec();
    r.pixels.resize(r.spec.image_bytes(true));
    EXPECT_TRUE(in->read_image(0, 0, 0, r.spec.nchannels, OIIO::TypeUnknown, r.pixels.data())) << in->geterror();
    return r;
}

// The code channel of a raw read, value by value.
std::vector<std::uint32_t> codes_of(const Raw& r) {
    const int C = r.spec.nchannels;
    std::vector<std::uint32_t> out(std::size_t(r.spec.width) * r.spec.height);
    for (std::size_t k = 0; k < out.size(); ++k)
        std::memcpy(&out[k], r.pixels.data() + (k * C + std::size_t(C - 1)) * 4, 4);
    return out;
}

bool write_raw(const std::string& path, const OIIO::ImageSpec& spec, const std::vector<unsigned char>& pixels,
               std::string& error) {
    use_the_plugin();
    auto out = OIIO::ImageOutput::create(path);
    if (!out) {
        error = OIIO::geterror();
        return false;
    }
    EXPECT_STREQ(out->format_name(), "bixel");
    const bool ok = out->open(path, spec) && out->write_image(OIIO::TypeUnknown, pixels.data()) && out->close();
    if (!ok) error = out->geterror();
    return ok;
}

}  // namespace

TEST(PluginPointBits, RawReadsAndWritesKeepThePointBitsAndTheCodes) {
    for (int p = bixels::Code::kMinPointBits; p <= bixels::Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const bixels::Image img = random_bixels(13, 9, 3, 80 + unsigned(p), p);
        const std::string in_path = temp_path("in.bxl"), out_path = temp_path("out.bxl");
        bixels::write(in_path, img);
        const oracle::Codes expected = oracle::canonical(oracle::Codes(img.codes()));

        const Raw r = read_raw(in_path);
        ASSERT_EQ(r.spec.nchannels, 4);
        EXPECT_EQ(r.spec.channel_name(3), bixels::kCodeChannel);
        EXPECT_EQ(r.spec.get_int_attribute(bixels::kPointBitsAttribute, -1), p);
        EXPECT_EQ(oracle::Codes(13, 9, p, codes_of(r)), expected);

        std::string error;
        ASSERT_TRUE(write_raw(out_path, r.spec, r.pixels, error)) << error;
        bixels::FileInfo info;
        const bixels::Image back = bixels::read(out_path, &info);
        EXPECT_EQ(info.point_bits, p);
        EXPECT_EQ(back.point_bits(), p);
        EXPECT_EQ(oracle::Codes(back.codes()), expected);
        for (std::size_t k = 0; k < img.sample_count() * 3; ++k) EXPECT_EQ(back.samples()[k], img.samples()[k]);

        // A code at or over 2^(2p+2) is refused, naming where it is; nothing is written.
        std::remove(out_path.c_str());
        std::vector<unsigned char> bad = r.pixels;
        const std::uint32_t over = bixels::Code::value_limit(p);
        std::memcpy(bad.data() + ((std::size_t(2) * 13 + 5) * 4 + 3) * 4, &over, 4);  // sample (5, 2)
        EXPECT_FALSE(write_raw(out_path, r.spec, bad, error));
        EXPECT_NE(error.find("column 5, row 2"), std::string::npos) << error;
        EXPECT_NE(error.find(std::to_string(over)), std::string::npos) << error;
        EXPECT_FALSE(std::ifstream(out_path).good());
        std::remove(in_path.c_str());
    }
}

TEST(PluginPointBits, WritesWithPointBitsOutsideTheRangeAreRefused) {
    const bixels::Image img = random_bixels(6, 5, 1, 3);
    const std::string in_path = temp_path("small.bxl"), out_path = temp_path("bad_p.bxl");
    bixels::write(in_path, img);
    Raw r = read_raw(in_path);
    for (int p : {2, 8}) {
        r.spec.attribute(bixels::kPointBitsAttribute, p);
        std::string error;
        EXPECT_FALSE(write_raw(out_path, r.spec, r.pixels, error));
        EXPECT_NE(error.find(bixels::kPointBitsAttribute), std::string::npos) << error;
        EXPECT_FALSE(std::ifstream(out_path).good());
    }
    std::remove(in_path.c_str());
}
