#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Imath/half.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfTiledOutputFile.h>

#include "bixels/atomic_file.hpp"
#include "bixels/error.hpp"
#include "bixels/exr_io.hpp"
#include "boundary_oracle.hpp"
#include "random_bixels.hpp"
#include "error_of.hpp"

using namespace bixels;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test, removed afterwards.
class ExrIo : public testing::Test {
protected:
    void SetUp() override {
        const auto* info = testing::UnitTest::GetInstance()->current_test_info();
        dir_ = fs::path(testing::TempDir()) /
               ("bixels_exr_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
        fs::remove_all(dir_);
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }
    // The names in the folder, sorted.
    std::vector<std::string> listing() const {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
        std::sort(names.begin(), names.end());
        return names;
    }
    fs::path dir_;
};

// The codes as stored, value by value, with their point bits.
oracle::Codes codes_of(const Image& img) { return oracle::Codes(img.codes()); }

std::vector<std::uint32_t> bits_of(const Image& img) {
    std::vector<std::uint32_t> out(img.sample_count() * std::size_t(img.channels()));
    std::memcpy(out.data(), img.samples(), out.size() * sizeof(float));
    return out;
}

// Round to the nearest HALF, ties to even (11 significant bits; subnormal below 2^-14;
// 65520 and above overflow to infinity), computed in double.
float to_half(float f) {
    if (!std::isfinite(f)) return f;
    const double a = std::abs(double(f));
    if (a >= 65520.0) return std::copysign(std::numeric_limits<float>::infinity(), f);
    if (a == 0) return f;
    int e;
    std::frexp(a, &e);  // a = m 2^e, m in [0.5, 1): the leading bit is 2^(e - 1)
    const double quantum = std::ldexp(1.0, std::max(e - 1, -14) - 10);
    return float(std::copysign(std::nearbyint(a / quantum) * quantum, double(f)));
}

std::string file_error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const FileError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("not a FileError: ") + e.what();
    }
    return "no error";
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// An EXR file written by OpenEXR itself, to make files the bixel writer never would.
struct Channel {
    std::string name;
    Imf::PixelType type = Imf::FLOAT;
    int sampling = 1;
};

void write_exr(const std::string& path, int w, int h, const std::vector<Channel>& channels,
               const std::function<void(Imf::Header&)>& attributes = {}, int x0 = 0, int y0 = 0,
               std::uint32_t code_value = 0xC0) {
    const Imath::Box2i window(Imath::V2i(x0, y0), Imath::V2i(x0 + w - 1, y0 + h - 1));
    Imf::Header header(window, window);
    for (const Channel& c : channels) header.channels().insert(c.name, Imf::Channel(c.type, c.sampling, c.sampling));
    if (attributes) attributes(header);
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer fb;
    std::vector<std::vector<char>> data;  // each channel's values, packed
    for (const Channel& c : channels) {
        const int cw = w / c.sampling, ch = h / c.sampling;
        const std::size_t size = c.type == Imf::HALF ? 2 : 4;
        data.emplace_back(std::size_t(cw) * ch * size);
        char* d = data.back().data();
        for (std::size_t k = 0; k < std::size_t(cw) * ch; ++k) {
            if (c.type == Imf::UINT) {
                const std::uint32_t v = c.name == kCodeChannel ? code_value : std::uint32_t(k);
                std::memcpy(d + 4 * k, &v, 4);
            } else if (c.type == Imf::HALF) {
                const std::uint16_t v = Imath::half(float(k) / 8).bits();
                std::memcpy(d + 2 * k, &v, 2);
            } else {
                const float v = float(k) / 8;
                std::memcpy(d + 4 * k, &v, 4);
            }
        }
        fb.insert(c.name, Imf::Slice::Make(c.type, d, window, size, size * cw, c.sampling, c.sampling));
    }
    file.setFrameBuffer(fb);
    file.writePixels(h);
}

const std::vector<Channel> kRgb = {{"R"}, {"G"}, {"B"}};
const std::vector<Channel> kRgbCodes = {{"R"}, {"G"}, {"B"}, {kCodeChannel, Imf::UINT}};

// A file of one FLOAT channel Y and the UINT codes `values` (row-major), written by OpenEXR
// itself with bixel:version 1 and, when given, bixel:pointBits point_bits.
void write_codes_exr(const std::string& path, int w, int h, std::optional<int> point_bits,
                     std::vector<std::uint32_t> values) {
    Imf::Header header(w, h);
    header.channels().insert("Y", Imf::Channel(Imf::FLOAT));
    header.channels().insert(kCodeChannel, Imf::Channel(Imf::UINT));
    header.insert(kVersionAttribute, Imf::IntAttribute(1));
    if (point_bits) header.insert(kPointBitsAttribute, Imf::IntAttribute(*point_bits));
    header.compression() = Imf::NO_COMPRESSION;
    std::vector<float> y(std::size_t(w) * h, 0.5f);
    Imf::OutputFile file(path.c_str(), header);
    Imf::FrameBuffer fb;
    fb.insert("Y", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(y.data()), sizeof(float), sizeof(float) * w));
    fb.insert(kCodeChannel, Imf::Slice(Imf::UINT, reinterpret_cast<char*>(values.data()), sizeof(std::uint32_t),
                                       sizeof(std::uint32_t) * w));
    file.setFrameBuffer(fb);
    file.writePixels(h);
}

// What a file holds, read by OpenEXR itself: its bixel.code channel and bixel:pointBits
// (0 when absent).
struct RawCodes {
    int point_bits = 0;
    oracle::Codes codes;
};
RawCodes raw_codes(const std::string& path) {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    const int w = dw.max.x - dw.min.x + 1, h = dw.max.y - dw.min.y + 1;
    RawCodes out;
    if (const auto* a = file.header().findTypedAttribute<Imf::IntAttribute>(kPointBitsAttribute))
        out.point_bits = a->value();
    std::vector<std::uint32_t> values(std::size_t(w) * h, 0xDEADBEEF);
    Imf::FrameBuffer fb;
    fb.insert(kCodeChannel, Imf::Slice(Imf::UINT, reinterpret_cast<char*>(values.data()), sizeof(std::uint32_t),
                                       sizeof(std::uint32_t) * w));
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    out.codes = oracle::Codes(w, h, out.point_bits ? out.point_bits : 3, std::move(values));
    return out;
}

// Ignores SIGXFSZ and limits the size of files this process writes, until destroyed.
class FileSizeLimit {
public:
    explicit FileSizeLimit(rlim_t bytes) {
        old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
        ::getrlimit(RLIMIT_FSIZE, &old_);
        rlimit lim = old_;
        lim.rlim_cur = bytes;
        ok_ = ::setrlimit(RLIMIT_FSIZE, &lim) == 0;
    }
    ~FileSizeLimit() {
        ::setrlimit(RLIMIT_FSIZE, &old_);
        std::signal(SIGXFSZ, old_handler_);
    }
    bool ok() const { return ok_; }

private:
    rlimit old_{};
    void (*old_handler_)(int) = nullptr;
    bool ok_ = false;
};

std::vector<char> bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_F(ExrIo, FloatRoundTripIsBitExactAndKeepsTheHeader) {
    for (DisplayModel model : {DisplayModel::Area, DisplayModel::Paper}) {
        Image img = random_bixels(13, 9, 3, 1);
        img.set_model(model);
        // Values no rounding would keep: NaN, infinities, negative zero, a subnormal.
        img.samples()[0] = std::numeric_limits<float>::quiet_NaN();
        img.samples()[1] = -std::numeric_limits<float>::infinity();
        img.samples()[2] = -0.0f;
        img.samples()[3] = std::numeric_limits<float>::denorm_min();
        img.samples()[4] = 1e30f;
        const std::string p = path("float.bxl");
        write(p, img);
        FileInfo info;
        const Image back = read(p, &info);
        EXPECT_EQ(back.width(), 13);
        EXPECT_EQ(back.height(), 9);
        EXPECT_EQ(back.channels(), 3);
        EXPECT_EQ(bits_of(back), bits_of(img));
        EXPECT_EQ(codes_of(back), oracle::canonical(codes_of(img)));
        EXPECT_EQ(back.channel_names(), (std::vector<std::string>{"R", "G", "B"}));
        EXPECT_EQ(back.model(), model);

        EXPECT_EQ(info.width, 13);
        EXPECT_EQ(info.height, 9);
        EXPECT_EQ(info.channel_names, back.channel_names());
        EXPECT_EQ(info.channel_types, std::vector<SampleType>(3, SampleType::Float));
        EXPECT_TRUE(info.has_codes);
        EXPECT_EQ(info.version, kFileVersion);
        EXPECT_EQ(info.point_bits, 3);
        EXPECT_EQ(info.model, model);
        EXPECT_EQ(info.compression, "zip");
        EXPECT_TRUE(info.metadata.empty());
        const FileInfo header = read_info(p);
        EXPECT_EQ(header.channel_names, info.channel_names);
        EXPECT_EQ(header.model, model);
        EXPECT_TRUE(is_openexr_file(p));
    }
}

TEST_F(ExrIo, HalfRoundTripRoundsEachSampleToTheNearestHalf) {
    Image img = random_bixels(11, 7, 2, 2);
    // Finite samples beyond 65504 are refused (HalfWriteRefusesSamplesBeyondItsRange); inf stays.
    const float special[] = {65504.0f, -65504.0f, INFINITY, 65488.0f, -1e4f, 1e-6f, 3e-8f,
                             -2.5e-5f, 1.0f + 1.0f / 2048, 1.0f + 3.0f / 2048, 2049.0f, 0.1f};
    std::copy(std::begin(special), std::end(special), img.samples());
    const std::string p = path("half.bxl");
    WriteOptions opt;
    opt.half = true;
    write(p, img, opt);
    FileInfo info;
    const Image back = read(p, &info);
    EXPECT_EQ(info.channel_types, std::vector<SampleType>(2, SampleType::Half));
    for (std::size_t i = 0; i < img.sample_count() * 2; ++i)
        EXPECT_EQ(back.samples()[i], to_half(img.samples()[i])) << "value " << img.samples()[i];
    EXPECT_TRUE(std::isinf(back.samples()[2]));
    EXPECT_EQ(back.samples()[3], 65472.0f);  // a tie to even, down, below the largest half
    EXPECT_EQ(back.samples()[8], 1.0f);          // a tie to even, down
    EXPECT_EQ(back.samples()[9], 1.0f + 2.0f / 1024);  // and up
    EXPECT_EQ(codes_of(back), oracle::canonical(codes_of(img)));
}

TEST_F(ExrIo, HalfWriteRefusesSamplesBeyondItsRange) {
    for (const float v : {65505.0f, 65520.0f, -1e6f, 3e38f}) {
        Image img = random_bixels(5, 4, 2, 2);
        img.samples()[(2 * 5 + 3) * 2 + 1] = v;  // sample (3, 2), the second channel
        WriteOptions opt;
        opt.half = true;
        const std::string p = path("over.bxl");
        try {
            write(p, img, opt);
            ADD_FAILURE() << v << " was written as HALF";
        } catch (const FileError&) {
            ADD_FAILURE() << "a FileError, not an Error about the sample";
        } catch (const Error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find("sample (3, 2)"), std::string::npos) << m;
            EXPECT_NE(m.find("FLOAT"), std::string::npos) << m;
        }
        EXPECT_FALSE(std::filesystem::exists(p));
        opt.half = false;
        write(p, img, opt);  // FLOAT holds it
        EXPECT_EQ(read(p).samples()[(2 * 5 + 3) * 2 + 1], v);
        std::filesystem::remove(p);
    }
}

TEST_F(ExrIo, EveryCompressionKeepsTheCodesAndLosslessOnesTheSamples) {
    const Image img = random_bixels(17, 11, 2, 3);
    const std::vector<std::string> lossless = {"none", "rle", "zips", "zip", "piz"};
    ASSERT_EQ(compression_names().size(), 10u);
    for (const std::string& name : compression_names()) {
        SCOPED_TRACE(name);
        const std::string p = path(name + ".bxl");
        WriteOptions opt;
        opt.compression = name;
        write(p, img, opt);
        FileInfo info;
        const Image back = read(p, &info);
        EXPECT_EQ(info.compression, name);
        EXPECT_EQ(codes_of(back), oracle::canonical(codes_of(img)));
        if (std::find(lossless.begin(), lossless.end(), name) != lossless.end()) EXPECT_EQ(bits_of(back), bits_of(img));
        if (name == "pxr24")  // FLOAT rounded to 24 bits: 15 bits of mantissa
            for (std::size_t i = 0; i < img.sample_count() * 2; ++i)
                EXPECT_NEAR(back.samples()[i], img.samples()[i], std::abs(img.samples()[i]) * std::ldexp(1.0, -15));
    }
    const std::string p = path("unknown.bxl");
    WriteOptions opt;
    opt.compression = "lzw";
    const std::string m = error_of([&] { write(p, img, opt); });
    EXPECT_TRUE(has(m, "lzw") && has(m, "piz")) << m;
    EXPECT_FALSE(fs::exists(p));
}

TEST_F(ExrIo, AttributesAndChannelNamesRoundTrip) {
    Image img = random_bixels(6, 5, 4, 4);
    img.set_channel_names({"diffuse.R", "A", "Z", "R"});
    WriteOptions opt;
    opt.metadata = {{"owner", std::string("test")}, {"count", 7}, {"gain", 1.5f}, {"exposure", 0.1}};
    const std::string p = path("attributes.bxl");
    write(p, img, opt);
    FileInfo info;
    const Image back = read(p, &info);
    // R, G, B, Y, A first within each layer, then by name (exr_io.hpp).
    const std::vector<std::string> order = {"R", "A", "Z", "diffuse.R"};
    EXPECT_EQ(back.channel_names(), order);
    const int column[4] = {3, 1, 2, 0};  // where each read channel was written
    for (std::size_t s = 0; s < img.sample_count(); ++s)
        for (int c = 0; c < 4; ++c) EXPECT_EQ(back.samples()[s * 4 + c], img.samples()[s * 4 + column[c]]);
    ASSERT_EQ(info.metadata.size(), 4u);
    for (const auto& [name, value] : opt.metadata) {
        const auto it = std::find_if(info.metadata.begin(), info.metadata.end(),
                                     [&](const auto& kv) { return kv.first == name; });
        ASSERT_NE(it, info.metadata.end()) << name;
        EXPECT_EQ(it->second, value) << name;  // type and value
    }
}

TEST_F(ExrIo, BadOptionsAreRefusedBeforeAnyFileExists) {
    const Image img = random_bixels(4, 4, 1, 5);
    const std::string p = path("bad.bxl");
    for (const std::string& name : {"bixel:model", "bixel:anything", "channels", "dataWindow", ""}) {
        WriteOptions opt;
        opt.metadata = {{name, 1}};
        const std::string m = error_of([&] { write(p, img, opt); });
        EXPECT_TRUE(has(m, "'" + name + "'") && has(m, "reserved")) << m;
    }
    for (const std::vector<std::string>& names : std::vector<std::vector<std::string>>{{""}, {kCodeChannel}}) {
        Image one = img;
        one.set_channel_names(names);
        EXPECT_NE(error_of([&] { write(p, one); }), "no error");
    }
    Image two = random_bixels(4, 4, 2, 6);
    two.set_channel_names({"Y", "Y"});
    EXPECT_TRUE(has(error_of([&] { write(p, two); }), "twice"));
    EXPECT_NE(error_of([&] { write(p, Image()); }), "no error");
    EXPECT_TRUE(listing().empty());
}

TEST_F(ExrIo, ReadErrorsNameTheFileAndTheProblem) {
    const std::string missing = path("missing.bxl");
    std::string m = file_error_of([&] { read(missing); });
    EXPECT_TRUE(has(m, missing)) << m;
    EXPECT_FALSE(is_openexr_file(missing));
    m = file_error_of([&] { read_info(missing); });
    EXPECT_TRUE(has(m, missing)) << m;

    const std::string folder = path("folder.bxl");
    fs::create_directory(folder);
    m = file_error_of([&] { read(folder); });
    EXPECT_TRUE(has(m, folder) && has(m, "folder")) << m;

    const std::string text = path("text.bxl");
    std::ofstream(text) << "this is not an image\n";
    m = file_error_of([&] { read(text); });
    EXPECT_TRUE(has(m, text) && has(m, "not an OpenEXR file")) << m;
    EXPECT_FALSE(is_openexr_file(text));

    const std::string empty = path("empty.bxl");
    std::ofstream{empty};
    m = file_error_of([&] { read(empty); });
    EXPECT_TRUE(has(m, empty) && has(m, "not an OpenEXR file")) << m;

    // Truncated in the header or in the pixel data.
    const std::string whole = path("whole.bxl");
    WriteOptions opt;
    opt.compression = "none";
    write(whole, random_bixels(20, 16, 3, 7), opt);
    const std::vector<char> bytes = bytes_of(whole);
    for (std::size_t keep : {std::size_t(12), bytes.size() / 8, bytes.size() / 2, bytes.size() - 10}) {
        const std::string cut = path("cut.bxl");
        std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(keep));
        m = file_error_of([&] { read(cut); });
        EXPECT_TRUE(has(m, cut) && has(m, "truncated")) << "kept " << keep << " bytes: " << m;
        EXPECT_TRUE(is_openexr_file(cut));
    }
}

TEST_F(ExrIo, PlainExrWithoutCodesReadsWithoutBoundariesAsVersionOne) {
    const std::string p = path("plain.exr");
    write_exr(p, 6, 4, {{"Z"}, {"A"}, {"B"}, {"G"}, {"R"}});
    FileInfo info;
    const Image img = read(p, &info);
    EXPECT_FALSE(info.has_codes);
    EXPECT_EQ(info.version, 0);
    EXPECT_EQ(info.point_bits, 3);  // no bixel:pointBits: the paper's byte
    EXPECT_EQ(img.point_bits(), 3);
    EXPECT_EQ(img.model(), DisplayModel::Paper);  // no bixel:model: a version 1 file
    EXPECT_EQ(img.channel_names(), (std::vector<std::string>{"R", "G", "B", "A", "Z"}));
    EXPECT_EQ(codes_of(img), oracle::Codes(std::vector<std::uint8_t>(24, Code::no_boundary(Code::kPaperPointBits)), 6, 4));
    EXPECT_FALSE(img.has_boundaries());
    for (std::size_t s = 0; s < 24; ++s) EXPECT_EQ(img.samples()[s * 5], float(s) / 8);
}

TEST_F(ExrIo, MalformedBixelFilesAreRefusedNamingTheFileAndTheProblem) {
    struct Case {
        std::string what;
        std::function<void(const std::string&)> make;
        std::vector<std::string> parts;
    };
    const std::vector<Case> cases = {
        {"half codes", [](const std::string& p) { write_exr(p, 4, 4, {{"Y"}, {kCodeChannel, Imf::HALF}}); },
         {kCodeChannel, "HALF", "UINT"}},
        {"codes over 255", [](const std::string& p) {
             write_exr(p, 4, 4, {{"Y"}, {kCodeChannel, Imf::UINT}}, {}, 0, 0, 256);
         },
         {"256", "0-255"}},
        {"sub-sampled codes", [](const std::string& p) {
             write_exr(p, 4, 4, {{"Y"}, {kCodeChannel, Imf::UINT, 2}});
         },
         {kCodeChannel, "sub-sampled"}},
        {"UINT samples", [](const std::string& p) { write_exr(p, 4, 4, {{"Y", Imf::UINT}, {kCodeChannel, Imf::UINT}}); },
         {"channel Y", "HALF or FLOAT"}},
        {"no sample channels", [](const std::string& p) { write_exr(p, 4, 4, {{kCodeChannel, Imf::UINT}}); },
         {"no sample channels"}},
        {"data window off the origin", [](const std::string& p) { write_exr(p, 4, 4, kRgbCodes, {}, 2, 3); },
         {"data window", "(2, 3)"}},
        {"newer version", [](const std::string& p) {
             write_exr(p, 4, 4, kRgbCodes, [](Imf::Header& h) { h.insert(kVersionAttribute, Imf::IntAttribute(2)); });
         },
         {"bixel:version 2"}},
        {"point bits over 7", [](const std::string& p) {
             write_exr(p, 4, 4, kRgbCodes, [](Imf::Header& h) { h.insert(kPointBitsAttribute, Imf::IntAttribute(8)); });
         },
         {"bixel:pointBits", "8"}},
        {"point bits under 3", [](const std::string& p) {
             write_exr(p, 4, 4, kRgbCodes, [](Imf::Header& h) { h.insert(kPointBitsAttribute, Imf::IntAttribute(2)); });
         },
         {"bixel:pointBits", "2"}},
        {"point bits not an int", [](const std::string& p) {
             write_exr(p, 4, 4, kRgbCodes,
                       [](Imf::Header& h) { h.insert(kPointBitsAttribute, Imf::StringAttribute("5")); });
         },
         {"bixel:pointBits", "not an int"}},
        {"unknown model", [](const std::string& p) {
             write_exr(p, 4, 4, kRgbCodes,
                       [](Imf::Header& h) { h.insert(kModelAttribute, Imf::StringAttribute("bogus")); });
         },
         {"bixel:model", "bogus"}},
        {"model not a string", [](const std::string& p) {
             write_exr(p, 4, 4, kRgbCodes, [](Imf::Header& h) { h.insert(kModelAttribute, Imf::IntAttribute(1)); });
         },
         {"bixel:model", "not a string"}},
    };
    for (const Case& c : cases) {
        const std::string p = path("malformed.exr");
        c.make(p);
        const std::string m = file_error_of([&] { read(p); });
        EXPECT_TRUE(has(m, p)) << c.what << ": " << m;
        for (const std::string& part : c.parts) EXPECT_TRUE(has(m, part)) << c.what << ": " << m;
        fs::remove(p);
    }
    // The same layout with good attributes reads.
    const std::string good = path("good.exr");
    write_exr(good, 4, 4, kRgbCodes, [](Imf::Header& h) {
        h.insert(kVersionAttribute, Imf::IntAttribute(1));
        h.insert(kPointBitsAttribute, Imf::IntAttribute(3));
        h.insert(kModelAttribute, Imf::StringAttribute("area"));
    });
    FileInfo info;
    const Image img = read(good, &info);
    EXPECT_TRUE(info.has_codes);
    EXPECT_EQ(img.model(), DisplayModel::Area);
    EXPECT_EQ(codes_of(img), oracle::Codes(std::vector<std::uint8_t>(16, Code::no_boundary(Code::kPaperPointBits)), 4, 4));
}

TEST_F(ExrIo, WriteReplacesAnOldFileAndLeavesNoTemporary) {
    const std::string p = path("out.bxl");
    write(p, random_bixels(5, 4, 1, 8));
    const Image second = random_bixels(7, 6, 3, 9);
    write(p, second);
    const Image back = read(p);
    EXPECT_EQ(back.width(), 7);
    EXPECT_EQ(bits_of(back), bits_of(second));
    EXPECT_EQ(listing(), std::vector<std::string>{"out.bxl"});
}

// The destination rules of AtomicFile, through write(): a FIFO stays a FIFO, a replaced
// file keeps its mode, a link is written through and stays a link.
TEST_F(ExrIo, WriteKeepsTheDestinationsKindModeAndLinks) {
    const Image img = random_bixels(5, 4, 1, 8);
    const std::string fifo = path("fifo.bxl");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string m = file_error_of([&] { write(fifo, img); });
    EXPECT_TRUE(has(m, fifo) && has(m, "FIFO")) << m;
    EXPECT_TRUE(fs::is_fifo(fifo));

    const std::string p = path("private.bxl");
    write(p, img);
    fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
    write(p, random_bixels(7, 6, 3, 9));
    EXPECT_EQ(fs::status(p).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
    EXPECT_EQ(read(p).width(), 7);

    fs::create_symlink("private.bxl", path("link.bxl"));
    write(path("link.bxl"), img);
    EXPECT_TRUE(fs::is_symlink(path("link.bxl")));
    EXPECT_EQ(read(p).width(), 5);
    EXPECT_EQ(listing(), (std::vector<std::string>{"fifo.bxl", "link.bxl", "private.bxl"}));
}

// An AtomicFile not committed leaves nothing; its temporary is hidden, named after the file.
TEST_F(ExrIo, AnUncommittedAtomicFileLeavesNothing) {
    {
        AtomicFile file(path("a.dat"), "data file");
        EXPECT_EQ(file.temporary().rfind(path(".a.dat.tmp-"), 0), 0u) << file.temporary();
        ASSERT_EQ(::write(file.fd(), "x", 1), 1);
    }
    EXPECT_TRUE(listing().empty());
}

TEST_F(ExrIo, FailedWritesLeaveNoFileAndKeepTheOldOne) {
    const Image img = random_bixels(40, 30, 3, 10);
    // Into a folder that does not exist: nothing is created.
    const std::string nowhere = path("missing/out.bxl");
    std::string m = file_error_of([&] { write(nowhere, img); });
    EXPECT_TRUE(has(m, nowhere)) << m;
    EXPECT_FALSE(fs::exists(path("missing")));

    // Onto a folder: it stays, and so does nothing else.
    const std::string folder = path("folder.bxl");
    fs::create_directory(folder);
    m = file_error_of([&] { write(folder, img); });
    EXPECT_TRUE(has(m, folder)) << m;
    EXPECT_TRUE(fs::is_directory(folder));
    EXPECT_TRUE(fs::is_empty(folder));

    // Failing midway (files limited to 4 KiB; uncompressed, this one needs 19 KiB): the old
    // file keeps every byte, and no temporary is left.
    const std::string old = path("old.bxl");
    write(old, random_bixels(4, 4, 1, 11));
    const std::vector<char> before = bytes_of(old);
    ASSERT_LT(before.size(), 4096u);
    WriteOptions opt;
    opt.compression = "none";
    {
        FileSizeLimit limit(4096);
        ASSERT_TRUE(limit.ok());
        m = file_error_of([&] { write(old, img, opt); });
    }
    EXPECT_TRUE(has(m, old)) << m;
    EXPECT_EQ(bytes_of(old), before);
    EXPECT_EQ(listing(), (std::vector<std::string>{"folder.bxl", "old.bxl"}));
    EXPECT_EQ(read(old).width(), 4);
}

// Reading and writing go by strips of 2^20 / width rows: a file of two strips comes back
// whole, the second strip in its place.
TEST_F(ExrIo, FilesOfSeveralStripsRoundTrip) {
    const int w = 1024, h = 1027;  // strips of 1024 rows
    Image img(w, h, 1);
    for (std::size_t k = 0; k < img.sample_count(); ++k) {
        img.samples()[k] = float(k);  // exact below 2^24
        img.set_code(int(k % w), int(k / w), Code(std::uint16_t(k * 37 % 256), Code::kPaperPointBits));
    }
    const std::string p = path("tall.bxl");
    WriteOptions opt;
    opt.compression = "none";
    write(p, img, opt);
    const Image back = read(p);
    ASSERT_EQ(back.height(), h);
    EXPECT_EQ(bits_of(back), bits_of(img));
    EXPECT_EQ(codes_of(back), oracle::canonical(codes_of(img)));
}

TEST_F(ExrIo, TiledPlainExrReads) {
    const std::string p = path("tiled.exr");
    const int w = 10, h = 7;
    Imf::Header header(w, h);
    header.channels().insert("Y", Imf::Channel(Imf::HALF));
    header.setTileDescription(Imf::TileDescription(4, 4));
    std::vector<Imath::half> data(std::size_t(w) * h);
    for (std::size_t k = 0; k < data.size(); ++k) data[k] = Imath::half(float(k) / 4);
    {
        Imf::TiledOutputFile file(p.c_str(), header);
        Imf::FrameBuffer fb;
        fb.insert("Y", Imf::Slice(Imf::HALF, reinterpret_cast<char*>(data.data()), sizeof(Imath::half),
                                  sizeof(Imath::half) * w));
        file.setFrameBuffer(fb);
        file.writeTiles(0, file.numXTiles() - 1, 0, file.numYTiles() - 1);
    }
    FileInfo info;
    const Image img = read(p, &info);
    EXPECT_FALSE(info.has_codes);
    EXPECT_EQ(info.channel_types, std::vector<SampleType>{SampleType::Half});
    for (std::size_t k = 0; k < data.size(); ++k) EXPECT_EQ(img.samples()[k], float(k) / 4);
    EXPECT_FALSE(img.has_boundaries());
}

// Spec sections 2a and 8: every p in 3..7 is written with bixel:pointBits p and read back
// with it, the codes bit for bit (in the writers' form), whatever the compression.
TEST_F(ExrIo, EveryPointBitCountRoundTripsBitForBit) {
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const Image img = random_bixels(13, 9, 2, 60 + unsigned(p), p);
        ASSERT_EQ(img.point_bits(), p);
        const oracle::Codes expected = oracle::canonical(codes_of(img));
        for (const std::string& compression : p == Code::kMaxPointBits ? compression_names()
                                                                          : std::vector<std::string>{"zip", "none"}) {
            SCOPED_TRACE(compression);
            const std::string f = path("p" + std::to_string(p) + "_" + compression + ".bxl");
            WriteOptions opt;
            opt.compression = compression;
            write(f, img, opt);
            // The file itself, read by OpenEXR: the attribute and the stored values.
            const RawCodes raw = raw_codes(f);
            EXPECT_EQ(raw.point_bits, p);
            EXPECT_EQ(raw.codes, expected);
            // And by the bixel reader.
            FileInfo info;
            const Image back = read(f, &info);
            EXPECT_EQ(info.point_bits, p);
            EXPECT_TRUE(info.has_codes);
            EXPECT_EQ(back.point_bits(), p);
            EXPECT_EQ(codes_of(back), expected);
            EXPECT_EQ(read_info(f).point_bits, p);
            if (compression == "zip" || compression == "none") EXPECT_EQ(bits_of(back), bits_of(img));
            // Written again, the same file (lossless compressions).
            if (compression == "zip" || compression == "none") {
                const std::string again = path("again.bxl");
                write(again, back, opt);
                EXPECT_EQ(bytes_of(again), bytes_of(f));
                fs::remove(again);
            }
            fs::remove(f);
        }
    }
}

// A file OpenEXR wrote with bixel:pointBits p reads with p, its codes kept as stored; a
// value at or over 2^(2p+2) is no code of p point bits and is refused, naming where it is.
TEST_F(ExrIo, CodesAboveTheLimitOfTheirPointBitsAreRefusedNamingColumnAndRow) {
    const int w = 5, h = 4;
    for (int p = Code::kMinPointBits; p <= Code::kMaxPointBits; ++p) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const std::uint32_t limit = std::uint32_t(1) << (2 * p + 2);
        std::vector<std::uint32_t> values(std::size_t(w) * h, 3u << (2 * p));
        values[std::size_t(1) * w + 2] = limit - 1;  // the largest code: reads
        values[std::size_t(3) * w + 4] = std::uint32_t(1) << (2 * p);  // V cut on the last row: kept as stored
        const std::string good = path("good.exr");
        write_codes_exr(good, w, h, p, values);
        FileInfo info;
        const Image img = read(good, &info);
        EXPECT_EQ(info.point_bits, p);
        EXPECT_EQ(read_info(good).point_bits, p);
        EXPECT_EQ(img.point_bits(), p);
        EXPECT_EQ(codes_of(img), oracle::Codes(w, h, p, values));

        for (const std::uint32_t bad : {limit, limit + 1, 2 * limit - 1, std::uint32_t(0xFFFFFFFF)}) {
            values[std::size_t(1) * w + 2] = bad;
            const std::string f = path("bad.exr");
            write_codes_exr(f, w, h, p, values);
            const std::string m = file_error_of([&] { read(f); });
            EXPECT_TRUE(has(m, f)) << m;
            EXPECT_TRUE(has(m, "column 2, row 1")) << m;
            EXPECT_TRUE(has(m, std::to_string(bad))) << m;
            EXPECT_TRUE(has(m, kPointBitsAttribute)) << m;
            EXPECT_TRUE(has(m, std::to_string(limit - 1))) << m;
            fs::remove(f);
        }
    }
    // Without the attribute a file has the paper's bytes: 256 is refused, 255 reads.
    std::vector<std::uint32_t> values(std::size_t(w) * h, 0xC0);
    values[7] = 255;
    write_codes_exr(path("v1.exr"), w, h, std::nullopt, values);
    EXPECT_EQ(read(path("v1.exr")).point_bits(), 3);
    values[7] = 256;
    write_codes_exr(path("v1.exr"), w, h, std::nullopt, values);
    const std::string m = file_error_of([&] { read(path("v1.exr")); });
    EXPECT_TRUE(has(m, "column 2, row 1") && has(m, "256")) << m;
}

// The refusal names the row in the file, past the first strip of 2^20 / width rows too.
TEST_F(ExrIo, CodesAboveTheLimitAreFoundInAnyStrip) {
    const int w = 1 << 16, h = 18, p = 7;  // strips of 16 rows
    std::vector<std::uint32_t> values(std::size_t(w) * h, 0xC000);
    values[std::size_t(17) * w + 40000] = 1u << 16;
    const std::string f = path("tall.exr");
    write_codes_exr(f, w, h, p, values);
    const std::string m = file_error_of([&] { read(f); });
    EXPECT_TRUE(has(m, "column 40000, row 17")) << m;
}

// A file's bixel:pointBits outside 3..7 is refused by read and read_info alike, naming
// the attribute and its value.
TEST_F(ExrIo, PointBitsOutsideTheRangeAreRefusedNamingTheAttribute) {
    for (int p : {-1, 0, 1, 2, 8, 9, 16}) {
        SCOPED_TRACE("p = " + std::to_string(p));
        const std::string f = path("bits.exr");
        write_codes_exr(f, 4, 3, p, std::vector<std::uint32_t>(12, 0));
        for (const std::string& m : {file_error_of([&] { read(f); }), file_error_of([&] { read_info(f); })}) {
            EXPECT_TRUE(has(m, f)) << m;
            EXPECT_TRUE(has(m, kPointBitsAttribute)) << m;
            EXPECT_TRUE(has(m, " " + std::to_string(p))) << m;
        }
        fs::remove(f);
    }
}
