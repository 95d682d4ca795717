// The OpenImageIO plugin read from many threads at once, through ImageInput and through an
// ImageCache behind ImageBuf and ImageBufAlgo, must give what one thread reads and what
// bixels::render (or, raw, the stored samples and codes) gives. Every open checks that the
// format is "bixel": without the plugin OpenImageIO reads the file with its openexr reader.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imagecache.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "bixels/exr_io.hpp"
#include "bixels/render.hpp"

namespace {

constexpr int kThreads = 8;

struct Mode {
    const char* name;
    double scale;  // 0: raw
};
constexpr Mode kModes[] = {{"render", 1.0}, {"scale 4", 4.0}, {"raw", 0.0}};

// 256 x 300 samples with a few boundaries; at scale 4 the output (1024 x 1200) is larger
// than the plugin's strip of about 2^20 pixels, so reads take both its cached-strip and its
// straight-into-the-buffer paths.
const std::string& test_file() {
    static const std::string path = [] {
        const int W = 256, H = 300, C = 3;
        std::mt19937 rng(8);
        std::uniform_real_distribution<float> value(-0.5f, 1.5f);
        std::vector<float> samples(std::size_t(W) * H * C);
        for (float& s : samples) s = value(rng);
        std::vector<std::uint8_t> codes(std::size_t(W) * H, 0xC0);
        for (auto& c : codes)
            if (rng() % 16 == 0) c = std::uint8_t(rng());
        const std::string p = testing::TempDir() + "bixels_plugin_threads.bxl";
        bixels::write(p, bixels::Image(W, H, C, std::move(samples), std::move(codes)));
        return p;
    }();
    return path;
}

void use_the_plugin() {
    static std::once_flag once;
    std::call_once(once, [] { OIIO::attribute("plugin_searchpath", std::string(BIXELS_PLUGIN_DIR)); });
}

OIIO::ImageSpec config_of(const Mode& m) {
    OIIO::ImageSpec config;
    if (m.scale == 0.0) config.attribute("bixel:raw", 1);
    else if (m.scale != 1.0) config.attribute("bixel:scale", int(m.scale));
    return config;
}

std::unique_ptr<OIIO::ImageInput> open_bixel(const Mode& m) {
    use_the_plugin();
    const OIIO::ImageSpec config = config_of(m);
    auto in = OIIO::ImageInput::open(test_file(), &config);
    EXPECT_TRUE(in) << OIIO::geterror();
    if (in) EXPECT_STREQ(in->format_name(), "bixel");
    return in;
}

// What the plugin must deliver, in its native layout: the render as floats, or raw C floats
// then the code as a uint32 per pixel.
std::vector<unsigned char> expected_native(const Mode& m) {
    const bixels::Image img = bixels::read(test_file());
    std::vector<unsigned char> out;
    if (m.scale != 0.0) {
        bixels::RenderOptions opt;
        opt.scale = m.scale;
        const std::vector<float> r = bixels::render(img, opt);
        out.resize(r.size() * sizeof(float));
        std::memcpy(out.data(), r.data(), out.size());
        return out;
    }
    const std::size_t C = std::size_t(img.channels()), pixel = C * sizeof(float) + sizeof(std::uint32_t);
    out.resize(img.sample_count() * pixel);
    for (std::size_t i = 0; i < img.sample_count(); ++i) {
        std::memcpy(out.data() + i * pixel, img.samples() + i * C, C * sizeof(float));
        const std::uint32_t code = img.codes().value(i);
        std::memcpy(out.data() + i * pixel + C * sizeof(float), &code, sizeof code);
    }
    return out;
}

// Runs body(t) on kThreads threads released together.
void on_threads(const std::function<void(int)>& body) {
    std::atomic<bool> go{false};
    std::vector<std::thread> pool;
    for (int t = 0; t < kThreads; ++t)
        pool.emplace_back([&, t] {
            while (!go.load()) std::this_thread::yield();
            body(t);
        });
    go = true;
    for (auto& th : pool) th.join();
}

// Row ranges of uneven lengths (1 to 37 rows), dealt out to the threads in turn.
std::vector<std::pair<int, int>> row_ranges(int height) {
    std::vector<std::pair<int, int>> ranges;
    for (int y = 0, k = 0; y < height; ++k) {
        const int rows = 1 + (k * 7) % 37;
        ranges.emplace_back(y, std::min(height, y + rows));
        y += rows;
    }
    return ranges;
}

class PluginThreads : public testing::TestWithParam<Mode> {};

TEST_P(PluginThreads, ImageInputReadsFromManyThreadsMatchOneThreadAndTheLibrary) {
    const Mode m = GetParam();
    auto single = open_bixel(m);
    ASSERT_TRUE(single);
    const OIIO::ImageSpec spec = single->spec();
    const std::size_t row = spec.scanline_bytes(true);
    std::vector<unsigned char> one(row * std::size_t(spec.height));
    single->threads(1);
    ASSERT_TRUE(single->read_scanlines(0, 0, 0, spec.height, 0, 0, spec.nchannels, OIIO::TypeUnknown,
                                       one.data()))
        << single->geterror();
    ASSERT_EQ(one, expected_native(m)) << m.name;

    // One ImageInput shared by all threads, read through the public read_scanlines (which
    // locks) and straight through read_native_scanlines (what ImageCache and OpenImageIO's
    // own parallel reads call concurrently), plus one whole-image read racing the others.
    auto shared = open_bixel(m);
    ASSERT_TRUE(shared);
    const auto ranges = row_ranges(spec.height);
    std::vector<unsigned char> locked(one.size()), native(one.size()), whole(one.size());
    std::atomic<int> failures{0};
    on_threads([&](int t) {
        if (t == 0 && !shared->read_native_scanlines(0, 0, 0, spec.height, 0, whole.data())) ++failures;
        for (std::size_t k = std::size_t(t); k < ranges.size(); k += kThreads) {
            const auto [y0, y1] = ranges[k];
            if (!shared->read_scanlines(0, 0, y0, y1, 0, 0, spec.nchannels, OIIO::TypeUnknown,
                                        locked.data() + row * std::size_t(y0)))
                ++failures;
            if (!shared->read_native_scanlines(0, 0, y0, y1, 0, native.data() + row * std::size_t(y0)))
                ++failures;
        }
    });
    EXPECT_EQ(failures.load(), 0) << shared->geterror();
    EXPECT_EQ(locked, one) << m.name;
    EXPECT_EQ(native, one) << m.name;
    EXPECT_EQ(whole, one) << m.name;
}

TEST_P(PluginThreads, ImageCacheReadsFromManyThreadsMatchOneThread) {
    const Mode m = GetParam();
    auto single = open_bixel(m);
    ASSERT_TRUE(single);
    const OIIO::ImageSpec spec = single->spec();
    std::vector<float> one(spec.image_pixels() * std::size_t(spec.nchannels));
    single->threads(1);
    ASSERT_TRUE(single->read_image(0, 0, 0, spec.nchannels, OIIO::TypeFloat, one.data()))
        << single->geterror();

    // One cache shared by the ImageBufs and threads below, small enough (at scale 4) to
    // evict tiles while they are being read; tiles of 16 x 16 from the untiled file.
    OIIO::ImageCache* cache = OIIO::ImageCache::create(false);
    cache->attribute("autotile", 16);
    cache->attribute("max_memory_MB", 4.0f);
    const OIIO::ImageSpec config = config_of(m);
    OIIO::ImageBuf cached(test_file(), 0, 0, cache, &config);
    ASSERT_TRUE(cached.init_spec(test_file(), 0, 0)) << cached.geterror();
    EXPECT_EQ(cached.file_format_name(), "bixel");
    ASSERT_EQ(cached.spec().width, spec.width);
    ASSERT_EQ(cached.spec().height, spec.height);

    // get_pixels of interleaved bands from 8 threads at once.
    const auto ranges = row_ranges(spec.height);
    const std::size_t row = std::size_t(spec.width) * std::size_t(spec.nchannels);
    std::vector<float> bands(one.size());
    std::atomic<int> failures{0};
    on_threads([&](int t) {
        for (std::size_t k = std::size_t(t); k < ranges.size(); k += kThreads) {
            const auto [y0, y1] = ranges[k];
            const OIIO::ROI roi(0, spec.width, y0, y1, 0, 1, 0, spec.nchannels);
            if (!cached.get_pixels(roi, OIIO::TypeFloat, bands.data() + row * std::size_t(y0))) ++failures;
        }
    });
    EXPECT_EQ(failures.load(), 0) << cached.geterror();
    EXPECT_EQ(bands, one) << m.name;

    // ImageBufAlgo spreading its work over 8 threads: a copy, and a resample to the same
    // size (nearest pixel, so exactly a copy).
    for (const char* op : {"copy", "resample"}) {
        OIIO::ImageBuf dst;
        const bool ok = std::string(op) == "copy"
                            ? OIIO::ImageBufAlgo::copy(dst, cached, OIIO::TypeFloat, {}, kThreads)
                            : OIIO::ImageBufAlgo::resample(dst, cached, false, cached.roi(), kThreads);
        ASSERT_TRUE(ok) << op << ": " << dst.geterror();
        std::vector<float> got(one.size());
        ASSERT_TRUE(dst.get_pixels(dst.roi(), OIIO::TypeFloat, got.data()));
        EXPECT_EQ(got, one) << m.name << ", " << op;
    }
    cached.reset();
    OIIO::ImageCache::destroy(cache);
}

INSTANTIATE_TEST_SUITE_P(Modes, PluginThreads, testing::ValuesIn(kModes),
                         [](const testing::TestParamInfo<Mode>& info) {
                             std::string n = info.param.name;
                             for (char& c : n)
                                 if (c == ' ') c = '_';
                             return n;
                         });

}  // namespace
