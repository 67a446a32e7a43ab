// Middlebury scoring: metrics against a brute-force count, masks, invalid estimates, size checks,
// and the bundled ground truth scored against itself.
#include "videt/eval/middlebury.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "scratch_dir.hpp"
#include "videt/error.hpp"
#include "videt/eval/scene.hpp"
#include "videt/image_io.hpp"

namespace {

using videt::ImageF32;
using videt::ImageU8;
using videt::eval::GroundTruth;
using videt::eval::MaskImage;
using videt::eval::RegionMetrics;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

const std::string kStereoDir = std::string(VIDET_DATA_DIR) + "/stereo";

// Deterministic pseudo-random numbers (a fixed LCG, the same on every platform).
class Lcg {
public:
    explicit Lcg(std::uint32_t seed) : state_(seed) {}
    std::uint32_t next() {
        state_ = state_ * 1664525u + 1013904223u;
        return state_ >> 8;
    }
    double uniform() { return next() / double(1u << 24); }  // [0, 1)

private:
    std::uint32_t state_;
};

const RegionMetrics& region(const std::vector<RegionMetrics>& metrics, const std::string& name) {
    for (const RegionMetrics& m : metrics)
        if (m.region == name) return m;
    throw std::runtime_error("no region " + name);
}

template <typename Fn>
void expect_throws_naming(Fn&& fn, const std::string& name) {
    try {
        fn();
        ADD_FAILURE() << "expected videt::Error naming " << name;
    } catch (const videt::Error& e) {
        EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
}

TEST(Middlebury, DecodesGroundTruthWithScaleAndUnknownZero) {
    ImageU8 encoded(4, 1, 1);
    encoded(0, 0) = 0;
    encoded(1, 0) = 3;
    encoded(2, 0) = 16;
    encoded(3, 0) = 255;
    const ImageF32 d3 = videt::eval::decode_ground_truth(encoded, 3.0);
    EXPECT_TRUE(std::isinf(d3(0, 0)));
    EXPECT_FLOAT_EQ(d3(1, 0), 1.0f);
    EXPECT_FLOAT_EQ(d3(2, 0), 16.0f / 3.0f);
    EXPECT_FLOAT_EQ(d3(3, 0), 85.0f);
    const ImageF32 d16 = videt::eval::decode_ground_truth(encoded, 16.0);
    EXPECT_FLOAT_EQ(d16(2, 0), 1.0f);
    EXPECT_THROW(videt::eval::decode_ground_truth(encoded, 0.0), videt::Error);
    EXPECT_THROW(videt::eval::decode_ground_truth(ImageU8(2, 2, 3), 4.0), videt::Error);
}

// Four pixels, hand-computed: GT (1, 2, 3, unknown), estimate (1.4, 3, inf, 7).
TEST(Middlebury, HandComputedMetrics) {
    ImageF32 gt_disparity(4, 1, 1);
    gt_disparity(0, 0) = 1;
    gt_disparity(1, 0) = 2;
    gt_disparity(2, 0) = 3;
    gt_disparity(3, 0) = kInf;
    const GroundTruth gt = videt::eval::make_ground_truth(gt_disparity, "gt", {});
    ASSERT_EQ(gt.regions.size(), 1u);
    ImageF32 estimate(4, 1, 1);
    estimate(0, 0) = 1.5f;  // error 0.5: not bad at 0.5 (bad means strictly greater)
    estimate(1, 0) = 3.25f;  // error 1.25
    estimate(2, 0) = kInf;  // no estimate: bad at every threshold
    estimate(3, 0) = 7;     // no GT: not scored
    const auto metrics = videt::eval::evaluate_disparity(estimate, gt);
    ASSERT_EQ(metrics.size(), 1u);
    const RegionMetrics& m = metrics[0];
    EXPECT_EQ(m.region, "all");
    EXPECT_EQ(m.scored_pixels, 3);
    EXPECT_EQ(m.valid_pixels, 2);
    EXPECT_DOUBLE_EQ(m.bad_percent[0], 200.0 / 3);  // 0.5 px: the 1.25 error and the hole
    EXPECT_DOUBLE_EQ(m.bad_percent[1], 200.0 / 3);  // 1 px: same
    EXPECT_DOUBLE_EQ(m.bad_percent[2], 100.0 / 3);  // 2 px: the hole only
    EXPECT_DOUBLE_EQ(m.bad_percent[3], 100.0 / 3);
    EXPECT_DOUBLE_EQ(m.bad_valid_percent[0], 50.0);
    EXPECT_DOUBLE_EQ(m.bad_valid_percent[1], 50.0);
    EXPECT_DOUBLE_EQ(m.bad_valid_percent[2], 0.0);
    EXPECT_DOUBLE_EQ(m.density_percent, 200.0 / 3);
    EXPECT_DOUBLE_EQ(m.mean_abs_error_px, (0.5 + 1.25) / 2);
    EXPECT_DOUBLE_EQ(m.rms_error_px, std::sqrt((0.25 + 1.5625) / 2));
}

struct BruteForce {
    std::int64_t scored = 0, valid = 0;
    std::int64_t bad[4] = {0, 0, 0, 0};
    double sum_abs = 0, sum_sq = 0;
};

// Reference: one plain pass per question, straight from the definitions.
BruteForce brute_force(const ImageF32& estimate, const ImageF32& gt, const ImageU8* mask) {
    BruteForce r;
    const double thresholds[4] = {0.5, 1, 2, 4};
    for (int y = 0; y < gt.height(); ++y)
        for (int x = 0; x < gt.width(); ++x) {
            if (gt(x, y) == kInf) continue;
            if (mask && (*mask)(x, y) != 255) continue;
            ++r.scored;
            const float d = estimate(x, y);
            const bool invalid = std::isnan(d) || std::isinf(d);
            if (!invalid) {
                ++r.valid;
                const double e = std::fabs(double(d) - double(gt(x, y)));
                r.sum_abs += e;
                r.sum_sq += e * e;
            }
            for (int t = 0; t < 4; ++t)
                if (invalid || std::fabs(double(d) - double(gt(x, y))) > thresholds[t]) ++r.bad[t];
        }
    return r;
}

void expect_matches(const RegionMetrics& m, const BruteForce& r) {
    ASSERT_GT(r.scored, 0);
    ASSERT_GT(r.valid, 0);
    EXPECT_EQ(m.scored_pixels, r.scored);
    EXPECT_EQ(m.valid_pixels, r.valid);
    for (int t = 0; t < 4; ++t) {
        EXPECT_DOUBLE_EQ(m.bad_percent[t], 100.0 * r.bad[t] / r.scored) << "threshold " << t;
        const std::int64_t holes = r.scored - r.valid;
        EXPECT_DOUBLE_EQ(m.bad_valid_percent[t], 100.0 * (r.bad[t] - holes) / r.valid) << "threshold " << t;
    }
    EXPECT_DOUBLE_EQ(m.density_percent, 100.0 * r.valid / r.scored);
    EXPECT_NEAR(m.mean_abs_error_px, r.sum_abs / r.valid, 1e-12);
    EXPECT_NEAR(m.rms_error_px, std::sqrt(r.sum_sq / r.valid), 1e-12);
}

TEST(Middlebury, MatchesBruteForceCountOnConstructedMapsAndMasks) {
    const int w = 97, h = 61;
    Lcg rng(12345);
    ImageU8 encoded(w, h, 1);
    for (std::size_t i = 0; i < encoded.size(); ++i)
        encoded.data()[i] = rng.uniform() < 0.1 ? 0 : static_cast<std::uint8_t>(1 + rng.next() % 255);
    const ImageF32 gt_disparity = videt::eval::decode_ground_truth(encoded, 4.0);
    ImageF32 estimate(w, h, 1);
    for (std::size_t i = 0; i < estimate.size(); ++i) {
        const double u = rng.uniform();
        const float g = std::isinf(gt_disparity.data()[i]) ? 10.0f : gt_disparity.data()[i];
        if (u < 0.05) estimate.data()[i] = kInf;
        else if (u < 0.08) estimate.data()[i] = kNaN;
        else if (u < 0.09) estimate.data()[i] = -kInf;
        else if (u < 0.15) estimate.data()[i] = g + 0.5f;  // exactly on a threshold: not bad at 0.5
        else if (u < 0.20) estimate.data()[i] = g - 1.0f;  // exactly on a threshold: not bad at 1
        else estimate.data()[i] = g + static_cast<float>((rng.uniform() - 0.5) * 12.0);
    }
    ImageU8 all(w, h, 1), nonocc(w, h, 1), disc(w, h, 1);
    for (std::size_t i = 0; i < all.size(); ++i) {
        all.data()[i] = rng.uniform() < 0.9 ? 255 : 0;  // may select pixels without GT: never scored
        nonocc.data()[i] = rng.uniform() < 0.7 ? 255 : 0;
        const double u = rng.uniform();
        disc.data()[i] = u < 0.2 ? 255 : u < 0.8 ? 128 : 0;  // 128 = other non-occluded: not in disc
    }

    // Without masks: "all" = every pixel with GT.
    {
        const GroundTruth gt = videt::eval::make_ground_truth(gt_disparity, "gt", {});
        const auto metrics = videt::eval::evaluate_disparity(estimate, gt);
        ASSERT_EQ(metrics.size(), 1u);
        expect_matches(region(metrics, "all"), brute_force(estimate, gt_disparity, nullptr));
    }
    // With all three masks, given in a different order: regions come out as all, nonocc, disc.
    {
        const GroundTruth gt = videt::eval::make_ground_truth(
            gt_disparity, "gt", {{"disc", disc, "disc.png"}, {"all", all, "all.png"}, {"nonocc", nonocc, "nonocc.png"}});
        const auto metrics = videt::eval::evaluate_disparity(estimate, gt);
        ASSERT_EQ(metrics.size(), 3u);
        EXPECT_EQ(metrics[0].region, "all");
        EXPECT_EQ(metrics[1].region, "nonocc");
        EXPECT_EQ(metrics[2].region, "disc");
        expect_matches(metrics[0], brute_force(estimate, gt_disparity, &all));
        expect_matches(metrics[1], brute_force(estimate, gt_disparity, &nonocc));
        expect_matches(metrics[2], brute_force(estimate, gt_disparity, &disc));
    }
}

TEST(Middlebury, InvalidEstimatesCountAsBad) {
    ImageF32 gt_disparity(8, 4, 1, 5.0f);
    const GroundTruth gt = videt::eval::make_ground_truth(gt_disparity, "gt", {});
    for (const float invalid : {kInf, kNaN, -kInf}) {
        const ImageF32 estimate(8, 4, 1, invalid);
        const RegionMetrics m = videt::eval::evaluate_disparity(estimate, gt).at(0);
        EXPECT_EQ(m.scored_pixels, 32);
        EXPECT_EQ(m.valid_pixels, 0);
        for (double bad : m.bad_percent) EXPECT_DOUBLE_EQ(bad, 100.0);
        for (double bad : m.bad_valid_percent) EXPECT_TRUE(std::isnan(bad));
        EXPECT_DOUBLE_EQ(m.density_percent, 0.0);
        EXPECT_TRUE(std::isnan(m.mean_abs_error_px));
        EXPECT_TRUE(std::isnan(m.rms_error_px));
    }
    // Half the pixels invalid, the rest exact: 50% bad at every threshold, exact over valid pixels.
    ImageF32 estimate(8, 4, 1, 5.0f);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) estimate(x, y) = kInf;
    const RegionMetrics m = videt::eval::evaluate_disparity(estimate, gt).at(0);
    for (double bad : m.bad_percent) EXPECT_DOUBLE_EQ(bad, 50.0);
    for (double bad : m.bad_valid_percent) EXPECT_DOUBLE_EQ(bad, 0.0);
    EXPECT_DOUBLE_EQ(m.density_percent, 50.0);
    EXPECT_DOUBLE_EQ(m.mean_abs_error_px, 0.0);
}

TEST(Middlebury, MaskPixelsWithoutGroundTruthAreNotScored) {
    ImageF32 gt_disparity(3, 1, 1);
    gt_disparity(0, 0) = 2;
    gt_disparity(1, 0) = kInf;
    gt_disparity(2, 0) = 4;
    ImageU8 nonocc(3, 1, 1, 255);
    nonocc(2, 0) = 0;
    const GroundTruth gt = videt::eval::make_ground_truth(gt_disparity, "gt", {{"nonocc", nonocc, "nonocc.png"}});
    ASSERT_EQ(gt.regions.size(), 2u);
    EXPECT_EQ(gt.regions[0].name, "all");
    EXPECT_EQ(gt.regions[1].name, "nonocc");
    EXPECT_EQ(gt.regions[1].source, "nonocc.png");
    const std::vector<std::uint8_t> expected_all{1, 0, 1}, expected_nonocc{1, 0, 0};
    for (int x = 0; x < 3; ++x) {
        EXPECT_EQ(gt.regions[0].selected(x, 0), expected_all[x]);
        EXPECT_EQ(gt.regions[1].selected(x, 0), expected_nonocc[x]);
    }
}

TEST(Middlebury, SizeMismatchesAndBadMasksThrowNamingTheFile) {
    const ImageF32 gt_disparity(10, 6, 1, 3.0f);
    const GroundTruth gt = videt::eval::make_ground_truth(gt_disparity, "scene/gt.png", {});
    expect_throws_naming([&] { videt::eval::evaluate_disparity(ImageF32(10, 5, 1), gt, "est.pfm"); }, "est.pfm");
    expect_throws_naming([&] { videt::eval::evaluate_disparity(ImageF32(9, 6, 1), gt, "est.pfm"); }, "scene/gt.png");
    expect_throws_naming([&] { videt::eval::evaluate_disparity(ImageF32(10, 6, 3), gt, "rgb.pfm"); }, "rgb.pfm");
    expect_throws_naming(
        [&] { videt::eval::make_ground_truth(gt_disparity, "gt.png", {{"nonocc", ImageU8(10, 7, 1), "m/nonocc.png"}}); },
        "m/nonocc.png");
    expect_throws_naming(
        [&] { videt::eval::make_ground_truth(gt_disparity, "gt.png", {{"disc", ImageU8(10, 6, 3), "m/disc.png"}}); },
        "m/disc.png");
    expect_throws_naming(
        [&] { videt::eval::make_ground_truth(gt_disparity, "gt.png", {{"occ", ImageU8(10, 6, 1), "m/occ.png"}}); },
        "m/occ.png");
}

TEST(Middlebury, LoadGroundTruthChecksItsFiles) {
    ScratchDir dir;
    ImageU8 encoded(6, 4, 1, 40);
    encoded(0, 0) = 0;
    videt::write_png(dir.file("gt.png"), encoded);
    ImageU8 nonocc(6, 4, 1, 255);
    nonocc(5, 3) = 0;
    videt::write_png(dir.file("nonocc.png"), nonocc);

    const GroundTruth gt = videt::eval::load_ground_truth(dir.file("gt.png"), 4.0, dir.path().string());
    ASSERT_EQ(gt.regions.size(), 2u);
    EXPECT_EQ(gt.source, dir.file("gt.png"));
    EXPECT_FLOAT_EQ(gt.disparity(1, 0), 10.0f);
    EXPECT_TRUE(std::isinf(gt.disparity(0, 0)));
    const RegionMetrics all = videt::eval::evaluate_disparity(gt.disparity, gt).at(0);
    EXPECT_EQ(all.scored_pixels, 23);
    const RegionMetrics non = videt::eval::evaluate_disparity(gt.disparity, gt).at(1);
    EXPECT_EQ(non.scored_pixels, 22);

    // Without a mask folder, masks beside the GT are not used.
    EXPECT_EQ(videt::eval::load_ground_truth(dir.file("gt.png"), 4.0).regions.size(), 1u);

    expect_throws_naming([&] { videt::eval::load_ground_truth(dir.file("missing.png"), 4.0); }, "missing.png");
    videt::write_png(dir.file("rgb.png"), ImageU8(6, 4, 3, 9));
    expect_throws_naming([&] { videt::eval::load_ground_truth(dir.file("rgb.png"), 4.0); }, "rgb.png");
    videt::write_png(dir.file("deep.png"), videt::ImageU16(6, 4, 1, 900));
    expect_throws_naming([&] { videt::eval::load_ground_truth(dir.file("deep.png"), 4.0); }, "deep.png");
    expect_throws_naming([&] { videt::eval::load_ground_truth(dir.file("gt.png"), 0.0); }, "gt.png");
    expect_throws_naming([&] { videt::eval::load_ground_truth(dir.file("gt.png"), 4.0, dir.file("nowhere")); },
                         "nowhere");
    videt::write_png(dir.file("disc.png"), ImageU8(5, 4, 1, 255));
    expect_throws_naming([&] { videt::eval::load_ground_truth(dir.file("gt.png"), 4.0, dir.path().string()); },
                         dir.file("disc.png"));
}

// Every bundled scene: its GT scored against itself is perfect, and the regions are the ones
// its masks (or its GT) define.
TEST(Middlebury, GroundTruthAgainstItselfIsPerfectOnEveryScene) {
    const auto scenes = videt::eval::list_scenes(kStereoDir);
    ASSERT_EQ(scenes.size(), 13u);
    for (const auto& scene : scenes) {
        SCOPED_TRACE(scene.name);
        const GroundTruth gt = videt::eval::load_ground_truth(scene);
        EXPECT_EQ(gt.regions.size(), scene.masks.empty() ? 1u : 3u);
        const auto metrics = videt::eval::evaluate_disparity(gt.disparity, gt, scene.name);
        ASSERT_EQ(metrics.size(), gt.regions.size());
        for (const RegionMetrics& m : metrics) {
            SCOPED_TRACE(m.region);
            EXPECT_GT(m.scored_pixels, 1000);
            EXPECT_EQ(m.valid_pixels, m.scored_pixels);
            for (double bad : m.bad_percent) EXPECT_EQ(bad, 0.0);
            EXPECT_EQ(m.density_percent, 100.0);
            EXPECT_EQ(m.mean_abs_error_px, 0.0);
            EXPECT_EQ(m.rms_error_px, 0.0);
        }
        // "all" without an all.png is exactly the pixels whose gt.png value is nonzero.
        const ImageU8 encoded = videt::read_gray8(scene.ground_truth.string());
        std::int64_t nonzero = 0;
        for (std::size_t i = 0; i < encoded.size(); ++i) nonzero += encoded.data()[i] != 0;
        if (scene.masks.empty()) {
            EXPECT_EQ(metrics[0].scored_pixels, nonzero);
        } else {
            EXPECT_LE(metrics[0].scored_pixels, nonzero);
            EXPECT_LT(metrics[1].scored_pixels, metrics[0].scored_pixels);  // nonocc within all
            EXPECT_LT(metrics[2].scored_pixels, metrics[1].scored_pixels);  // disc within nonocc
        }
    }
}

// On real data, a shift of the GT by a constant gives the bad rates that the shift implies.
TEST(Middlebury, ShiftedGroundTruthOnTeddy) {
    const auto scene = videt::eval::read_scene(kStereoDir + "/teddy");
    const GroundTruth gt = videt::eval::load_ground_truth(scene);
    ImageF32 shifted = gt.disparity;
    for (std::size_t i = 0; i < shifted.size(); ++i) shifted.data()[i] += 1.5f;
    for (const RegionMetrics& m : videt::eval::evaluate_disparity(shifted, gt)) {
        EXPECT_EQ(m.bad_percent[0], 100.0);
        EXPECT_EQ(m.bad_percent[1], 100.0);
        EXPECT_EQ(m.bad_percent[2], 0.0);
        EXPECT_EQ(m.bad_percent[3], 0.0);
        EXPECT_NEAR(m.mean_abs_error_px, 1.5, 1e-9);
        EXPECT_NEAR(m.rms_error_px, 1.5, 1e-9);
    }
}

}  // namespace
