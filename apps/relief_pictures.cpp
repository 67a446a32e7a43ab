// videt_relief_pictures: the pictures of docs/relief.md — for each bundled scene given, its left
// image, the preview of its ground-truth disparity (paper Fig. 4) and the rendered relief from
// the rotated view (Fig. 6), textured and shape only, all downscaled to fit the docs.
// Usage: videt_relief_pictures OUT_DIR SCENE...   (scenes from the bundled data, e.g. teddy cones)
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "image/output_set.hpp"
#include "videt/error.hpp"
#include "videt/image_io.hpp"
#include "videt/relief/relief_model.hpp"
#include "videt/relief/render.hpp"

namespace {

using namespace videt;

// Area-average downscale of an 8-bit image to `width` (height keeps the aspect ratio).
ImageU8 downscale(const ImageU8& in, int width, bool nearest) {
    const int height = static_cast<int>(static_cast<long>(in.height()) * width / in.width());
    ImageU8 out(width, height, in.channels());
    for (int y = 0; y < height; ++y) {
        const int y0 = y * in.height() / height, y1 = std::max(y0 + 1, (y + 1) * in.height() / height);
        for (int x = 0; x < width; ++x) {
            const int x0 = x * in.width() / width, x1 = std::max(x0 + 1, (x + 1) * in.width() / width);
            for (int c = 0; c < in.channels(); ++c) {
                if (nearest) {
                    out(x, y, c) = in((x0 + x1) / 2, (y0 + y1) / 2, c);
                    continue;
                }
                int sum = 0;
                for (int yy = y0; yy < y1; ++yy)
                    for (int xx = x0; xx < x1; ++xx) sum += in(xx, yy, c);
                const int n = (y1 - y0) * (x1 - x0);
                out(x, y, c) = static_cast<std::uint8_t>((sum + n / 2) / n);
            }
        }
    }
    return out;
}

ImageF32 ground_truth(const std::string& dir) {
    const double scale = nlohmann::json::parse(std::ifstream(dir + "/scene.json")).at("gt_scale").get<double>();
    return read_disparity(dir + "/gt.png", scale);
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: videt_relief_pictures OUT_DIR SCENE...\n");
        return 2;
    }
    try {
        const std::string out = argv[1];
        const char* kinds[] = {"left", "disparity", "render", "shape"};
        const auto picture = [&](const std::string& scene, const char* kind) {
            return out + "/relief_" + scene + "_" + kind + ".png";
        };
        OutputSet files;  // every picture checked first, all committed together at the end
        for (int a = 2; a < argc; ++a) {
            const std::string dir = std::string(VIDET_DATA_DIR) + "/stereo/" + argv[a];
            for (const char* input : {"/scene.json", "/gt.png", "/left.png"}) files.input(dir + input, "SCENE");
            for (const char* kind : kinds) files.output(picture(argv[a], kind), "OUT_DIR");
        }
        for (int a = 2; a < argc; ++a) {
            const std::string scene = argv[a];
            const std::string dir = std::string(VIDET_DATA_DIR) + "/stereo/" + scene;
            const ImageF32 disparity = ground_truth(dir);
            const ImageU8 left = read_image8(dir + "/left.png");
            write_png(files.stage(picture(scene, "left")), downscale(left, 300, false));
            write_png(files.stage(picture(scene, "disparity")), downscale(relief::disparity_preview(disparity), 300, true));
            relief::ReliefParams params;  // 160 mm wide, 30 mm relief, linear, holes filled
            params.step_px = 1;
            const relief::ReliefModel model = relief::ReliefModel::build(disparity, params);
            relief::RenderOptions view;
            view.width_px = 400;
            view.height_px = 300;
            write_png(files.stage(picture(scene, "render")), relief::render_relief(model, left, view));
            write_png(files.stage(picture(scene, "shape")), relief::render_relief(model, {}, view));
            std::printf("%s: %d x %d grid, %lld triangles, %lld of %lld samples filled\n", scene.c_str(), model.columns(),
                        model.rows(), static_cast<long long>(model.stats().triangles),
                        static_cast<long long>(model.stats().filled_samples),
                        static_cast<long long>(model.stats().samples));
        }
        files.commit();
    } catch (const Error& e) {
        std::fprintf(stderr, "videt_relief_pictures: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
