// A program outside the videt tree that uses the installed package (tests/consumer/CMakeLists.txt,
// run by tests/install_consumer_test.cmake): the dense disparity of one rectified pair, matched
// the way `videt stereo` does it (apps/stereo.cpp), written as PFM.
//   stereo_consumer LEFT RIGHT OUT.pfm [--min-disparity N] [--max-disparity N] [--window N]
//                   [--norm-window N] [--threads N] [--simd LEVEL]
#include <videt/error.hpp>
#include <videt/image_io.hpp>
#include <videt/stereo/matcher.hpp>
#include <videt/thread_pool.hpp>

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>

namespace {

int parse_int(std::string_view option, std::string_view text) {
    int value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size())
        throw videt::Error(std::string(option) + ": '" + std::string(text) + "' is not a whole number");
    return value;
}

int run(int argc, char** argv) {
    if (argc < 4 || (argc - 4) % 2 != 0) {
        std::fprintf(stderr, "usage: %s LEFT RIGHT OUT.pfm [--min-disparity N] [--max-disparity N] [--window N] "
                             "[--norm-window N] [--threads N] [--simd LEVEL]\n", argv[0]);
        return 2;
    }
    videt::stereo::StereoParams params;  // the library's defaults, as `videt stereo` starts from
    int threads = 0;                     // `videt stereo --threads` default: all cores
    for (int i = 4; i < argc; i += 2) {
        const std::string_view option = argv[i], value = argv[i + 1];
        if (option == "--min-disparity") params.min_disparity = parse_int(option, value);
        else if (option == "--max-disparity") params.max_disparity = parse_int(option, value);
        else if (option == "--window") params.window = parse_int(option, value);
        else if (option == "--norm-window") params.norm_window = parse_int(option, value);
        else if (option == "--threads") threads = parse_int(option, value);
        else if (option == "--simd") {
            if (!videt::parse_simd(argv[i + 1], params.simd))
                throw videt::Error("--simd: '" + std::string(value) + "' is not one of scalar, sse2, avx2, avx512, best");
        } else {
            throw videt::Error(std::string(option) + ": unknown option");
        }
    }
    // As apps/stereo.cpp: the left image read with its own channels and turned gray, the right
    // one read as gray.
    const videt::ImageU8 left = videt::to_gray(videt::read_image8(argv[1]));
    const videt::ImageU8 right = videt::read_gray8(argv[2]);
    if (!left.same_size(right)) throw videt::Error(std::string(argv[2]) + ": size differs from the left image");
    videt::ThreadPool pool(threads);
    videt::stereo::StereoMatcher matcher(params, left.width(), left.height(), pool);
    videt::stereo::StereoResult result;
    matcher.compute(left, right, result);
    videt::write_pfm(argv[3], result.disparity);
    std::printf("stereo_consumer: %dx%d, disparities %d..%d, window %d -> %s\n", left.width(), left.height(),
                params.min_disparity, params.max_disparity, params.window, argv[3]);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(argc, argv);
    } catch (const videt::Error& e) {
        std::fprintf(stderr, "stereo_consumer: error: %s\n", e.what());
        return 1;
    }
}
