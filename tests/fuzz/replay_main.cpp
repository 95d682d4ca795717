// Runs a fuzz harness over files without libFuzzer: how CTest replays the regression inputs
// (every crash a fuzzer found) with an ordinary compiler. As libFuzzer under
// scripts/fuzz.sh (-rss_limit_mb=2048), an input after which the process has held more
// than 2 GiB fails the replay: inputs that once exhausted memory stay failures, not slow
// passes.
#include <sys/resource.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

constexpr long kMaxResidentKiB = 2048L * 1024;

long peak_resident_kib() {
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;  // KiB on Linux
}

}  // namespace

int main(int argc, char** argv) {
    int inputs = 0;
    for (int a = 1; a < argc; ++a) {
        std::vector<std::filesystem::path> files;
        if (std::filesystem::is_directory(argv[a])) {
            for (const auto& e : std::filesystem::directory_iterator(argv[a]))
                if (e.is_regular_file()) files.push_back(e.path());
        } else {
            files.emplace_back(argv[a]);
        }
        for (const auto& f : files) {
            std::ifstream s(f, std::ios::binary);
            std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(s)), {});
            LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
            ++inputs;
            if (const long kib = peak_resident_kib(); kib > kMaxResidentKiB) {
                std::fprintf(stderr, "%s: the process has held %ld MiB, over the %ld MiB limit\n", f.c_str(),
                             kib / 1024, kMaxResidentKiB / 1024);
                return 1;
            }
        }
    }
    std::printf("replayed %d inputs\n", inputs);
    return 0;
}
