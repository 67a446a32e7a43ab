// Every SIMD level gives the scalar reference's results, bit for bit: kernel by kernel on random
// data of odd sizes, and for the whole matcher on the Middlebury scenes.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "stereo/kernels/kernels.hpp"
#include "reference.hpp"
#include "validation_support.hpp"
#include "videt/image_io.hpp"
#include "videt/stereo/matcher.hpp"
#include "videt/stereo/preprocess.hpp"
#include "videt/stereo/sad.hpp"
#include "videt/stereo/validate.hpp"

using namespace videt;
using namespace videt::stereo;

namespace {
const SimdLevel kVectorLevels[] = {SimdLevel::sse2, SimdLevel::avx2, SimdLevel::avx512};

class SimdEquivalence : public ::testing::TestWithParam<SimdLevel> {
protected:
    void SetUp() override {
        if (!simd_supported(GetParam())) GTEST_SKIP() << simd_name(GetParam()) << " not supported by this CPU";
    }
};

StereoResult run(const ImageU8& l, const ImageU8& r, StereoParams p, SimdLevel level, int threads = 1) {
    p.simd = level;
    ThreadPool pool(threads);
    StereoMatcher m(p, l.width(), l.height(), pool);
    StereoResult res;
    m.compute(l, r, res);
    return res;
}

void expect_same(const StereoResult& a, const StereoResult& b, const std::string& what) {
    EXPECT_TRUE(a.disparity == b.disparity) << what << ": final map differs";
    EXPECT_TRUE(a.semi_dense == b.semi_dense) << what << ": semi-dense map differs";
    EXPECT_TRUE(a.rejection == b.rejection) << what << ": rejection reasons differ";
}

// The outputs of a winner kernel, every entry first set to 99 (a value no kernel writes), and
// where the job asks for them: sub, the sub-pixel neighbours; right, the right winners.
struct WinnerOutputs {
    explicit WinnerOutputs(int w)
        : left_d(w, 99), right_d(w, 99), left_cost(w, 99), cost_before(w, 99), cost_after(w, 99) {}
    std::vector<std::int16_t> left_d, right_d;
    std::vector<std::uint16_t> left_cost, cost_before, cost_after;
    WinnerRow row(bool sub, bool right) {
        WinnerRow r;
        r.left_d = left_d.data();
        r.left_cost = left_cost.data();
        r.cost_before = sub ? cost_before.data() : nullptr;
        r.cost_after = sub ? cost_after.data() : nullptr;
        r.right_d = right ? right_d.data() : nullptr;
        return r;
    }
};

void expect_same_winners(const WinnerOutputs& a, const WinnerOutputs& b, const std::string& what) {
    EXPECT_EQ(a.left_d, b.left_d) << what;
    EXPECT_EQ(a.left_cost, b.left_cost) << what;
    EXPECT_EQ(a.cost_before, b.cost_before) << what;
    EXPECT_EQ(a.cost_after, b.cost_after) << what;
    EXPECT_EQ(a.right_d, b.right_d) << what;
}
}  // namespace

TEST_P(SimdEquivalence, WinnerKernelMatchesTheReferenceOnRandomCostsWithTies) {
    std::mt19937 rng(21);
    for (const auto& [width, first_d, disparities] :
         {std::tuple{37, 0, 5}, {61, 3, 32}, {100, 0, 64}, {45, 7, 33}, {20, 0, 20}, {300, 2, 97}, {29, 0, 29},
          {140, 60, 70}, {400, 5, 150}}) {
        const int w = width, min_d = first_d, count = disparities;  // a lambda may not capture a structured binding (clang 14)
        const std::size_t plane_stride = kernels::plane_stride_for(w);
        std::uniform_int_distribution<int> cost(0, 40);  // small range: many ties
        // The same costs as planes (biased, kernels.hpp) and as rows of the validate.hpp reference.
        std::vector<std::uint16_t> planes(kernels::plane_values(w, count), 0x8000), rows(static_cast<std::size_t>(w) * count);
        for (int x = 0; x < w; ++x)
            for (int k = 0; k < count; ++k) {
                const auto c = static_cast<std::uint16_t>(cost(rng) + (k == count - 1 ? 30000 : 0) * (x % 3 == 0));
                planes[k * plane_stride + x] = static_cast<std::uint16_t>(c ^ 0x8000);
                rows[static_cast<std::size_t>(x) * count + k] = c;
            }
        auto winners = [&](const kernels::Kernels& k, bool sub, bool right) {
            WinnerOutputs o(w);
            kernels::PlaneWinners j;
            j.planes = planes.data();
            j.plane_stride = plane_stride;
            j.width = w;
            j.min_disparity = min_d;
            j.disparity_count = count;
            j.out = o.row(sub, right);
            k.plane_winners(j);
            return o;
        };
        // The reference winners (validate.hpp) on the rows.
        const CostRow row{rows.data(), w, count, min_d, count};
        std::vector<std::int16_t> left_d(w), right_d(w);
        std::vector<std::uint16_t> left_cost(w);
        select_left_winners(row, left_d.data(), left_cost.data());
        select_right_winners(row, right_d.data());
        for (const auto& [sub, right] : {std::pair{true, true}, {true, false}, {false, true}, {false, false}}) {
            const WinnerOutputs a = winners(kernels::scalar_kernels(), sub, right),
                                b = winners(kernels::kernels_for(GetParam()), sub, right);
            const std::string what = std::to_string(w) + " px, " + std::to_string(count) + " disparities from " +
                                     std::to_string(min_d) + ", sub " + std::to_string(sub) + ", right " + std::to_string(right);
            EXPECT_EQ(a.left_d, left_d) << what;
            EXPECT_EQ(a.left_cost, left_cost) << what;
            if (right) {
                EXPECT_EQ(a.right_d, right_d) << what;
            }
            expect_same_winners(a, b, what);
        }
    }
}

// The disparity-lane layout's winners (the AVX-512 level's up to 128 disparities) against the
// scalar reference on a stored cost row.
TEST_P(SimdEquivalence, LaneWinnerKernelMatchesScalarOnRandomCostsWithTies) {
    const kernels::Kernels& level = kernels::kernels_for(GetParam());
    if (level.lane_layout_max_count == 0) GTEST_SKIP() << simd_name(GetParam()) << " has no disparity-lane layout";
    std::mt19937 rng(21);
    for (const auto& [width, first_d, disparities] :
         {std::tuple{37, 0, 5}, {61, 3, 32}, {100, 0, 64}, {45, 7, 33}, {20, 0, 20}, {300, 2, 97}, {200, 0, 128}}) {
        const int w = width, min_d = first_d, count = disparities;  // a lambda may not capture a structured binding (clang 14)
        const int stride = (count + 31) / 32 * 32;
        std::uniform_int_distribution<int> cost(0, 40);  // small range: many ties
        std::vector<std::uint16_t> costs(static_cast<std::size_t>(w) * stride);
        for (auto& c : costs) c = static_cast<std::uint16_t>(cost(rng));
        std::vector<std::uint32_t> records(2 * static_cast<std::size_t>(w));
        auto winners = [&](const kernels::Kernels& k, bool sub, bool right) {
            WinnerOutputs o(w);
            kernels::WinnerJob j;
            j.cost = costs.data();
            j.width = w;
            j.stride = stride;
            j.min_disparity = min_d;
            j.disparity_count = count;
            j.out = o.row(sub, right);
            j.records = records.data();
            k.winners(j);
            return o;
        };
        for (const auto& [sub, right] : {std::pair{true, true}, {true, false}, {false, true}, {false, false}}) {
            expect_same_winners(winners(kernels::scalar_kernels(), sub, right), winners(level, sub, right),
                                std::to_string(w) + " px, " + std::to_string(count) + " disparities, sub " +
                                    std::to_string(sub) + ", right " + std::to_string(right));
        }
    }
}

TEST_P(SimdEquivalence, PreprocessingMatchesScalar) {
    for (auto [w, h, window] : {std::tuple{37, 21, 7}, {640, 7, 31}, {5, 5, 3}, {129, 33, 9}}) {
        const ImageU8 img = test::random_image(w, h, 5u + w);
        ImageU8 n0(w, h), t0(w, h), n1(w, h), t1(w, h);
        BoxSumRows box;
        preprocess_rows(img, window, 1000.0, 0, h, box, n0, &t0, SimdLevel::scalar);
        preprocess_rows(img, window, 1000.0, 0, h, box, n1, &t1, GetParam());
        EXPECT_TRUE(n0 == n1);
        EXPECT_TRUE(t0 == t1);
    }
}

TEST_P(SimdEquivalence, MatcherOnRandomPairsOfOddSizes) {
    // Ranges of 32, 64, 96 and 128 disparities exactly (no padding lanes), padded ones of 1 to 4
    // vectors of lanes, one whose right winners are still in flight when the row ends, and one
    // past the disparity-lane layout's 128. Each with truncations whose costs fit a byte at some
    // of these windows (the byte planes of AVX2 and AVX-512) and one that needs 16 bits.
    for (auto [w, h, min_d, max_d, window] :
         {std::tuple{97, 31, 8, 40, 9}, {33, 17, 6, 31, 3}, {211, 45, 20, 100, 15}, {64, 9, 12, 63, 7},
          {70, 12, 0, 63, 9}, {50, 11, 0, 31, 5}, {48, 10, 0, 47, 9}, {81, 13, 17, 48, 11}, {340, 12, 3, 170, 9},
          {230, 9, 1, 96, 7}, {260, 9, 5, 110, 9}, {300, 9, 0, 127, 9}}) {
        const ImageU8 l = test::random_image(w, h, 100u + w), r = test::random_image(w, h, 200u + w);
        for (const int truncation : {3, 2, 255}) {
            StereoParams p;
            p.max_disparity = max_d;
            p.min_disparity = min_d;
            p.window = window;
            p.cost_truncation = truncation;
            const std::string size = std::to_string(w) + "x" + std::to_string(h) + " window " + std::to_string(window) +
                                     " truncation " + std::to_string(truncation);
            for (int tolerance : {0, 1, 2, 3}) {
                p.left_right_tolerance_px = tolerance;
                expect_same(run(l, r, p, SimdLevel::scalar), run(l, r, p, GetParam(), 2), size + " tolerance " + std::to_string(tolerance));
            }
            // Without the sub-pixel fit, without the left-right check, without both: the kernels'
            // versions that leave those outputs out.
            for (const auto& [subpixel, left_right] : {std::pair{false, true}, {true, false}, {false, false}}) {
                StereoParams q = p;
                q.subpixel = subpixel;
                q.left_right_check = left_right;
                expect_same(run(l, r, q, SimdLevel::scalar), run(l, r, q, GetParam(), 2),
                            size + " subpixel " + std::to_string(subpixel) + ", left-right check " + std::to_string(left_right));
            }
        }
    }
}

TEST_P(SimdEquivalence, MatcherOnEveryMiddleburyScene) {
    const std::filesystem::path root = std::string(VIDET_DATA_DIR) + "/stereo";
    int scenes = 0;
    for (const auto& entry : std::filesystem::directory_iterator(root)) {
        if (!std::filesystem::exists(entry.path() / "scene.json")) continue;
        const auto j = nlohmann::json::parse(std::ifstream(entry.path() / "scene.json"));
        const ImageU8 l = read_gray8((entry.path() / "left.png").string());
        const ImageU8 r = read_gray8((entry.path() / "right.png").string());
        StereoParams p;
        p.max_disparity = j["max_disparity"].get<int>();
        // The default truncation (byte costs on AVX2 and AVX-512) and plain SAD (16 bits).
        for (const int truncation : {p.cost_truncation, 255}) {
            p.cost_truncation = truncation;
            expect_same(run(l, r, p, SimdLevel::scalar), run(l, r, p, GetParam(), 2),
                        entry.path().filename().string() + " truncation " + std::to_string(truncation));
        }
        ++scenes;
    }
    EXPECT_EQ(scenes, 13);
}

TEST_P(SimdEquivalence, ValidationEqualsTheChecksInSequence) {
    // The matcher's validation (own checks of the level, then the claims of the accepted pixels)
    // against the plain checks one after the other.
    // Ranges up to 64 and beyond (the AVX-512 level reads right winners in a window of 64 px),
    // rows shorter and longer than that window; left-right tolerances 0 to 3 px.
    std::mt19937 rng(5);
    for (int trial = 0; trial < 600; ++trial) {
        const int max_disparity = trial % 3 == 0 ? 12 : trial % 3 == 1 ? 64 : 65 + trial % 100;
        const auto row = test::random_validation_row(rng, trial % 2 ? 17 + trial % 53 : 70 + trial % 230, max_disparity);
        for (int variant = 0; variant < 32; ++variant) {
            const test::Checks checks{(variant & 4) != 0, (variant & 1) != 0, (variant & 2) != 0, variant >> 3};
            ASSERT_EQ(test::reasons_in_sequence(row, checks),
                      test::reasons_as_the_matcher(row, checks, kernels::kernels_for(GetParam())))
                << "trial " << trial << " variant " << variant;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Levels, SimdEquivalence, ::testing::ValuesIn(kVectorLevels),
                         [](const auto& info) { return std::string(simd_name(info.param)); });

// Each level's kernel table (kernels_<level>.cpp, filled by name): it names its own level, the
// lookup by level gives it, every kernel a level runs is there, and the optional ones are there
// exactly where the level says it takes their layout, within the layout's limits: a table filled
// by position with its two counts swapped (both ints, so it compiled) fails here.
TEST(KernelTables, EveryLevelNamesItsLevelAndHasEveryKernelItRuns) {
    const std::pair<SimdLevel, const kernels::Kernels& (*)()> tables[] = {
        {SimdLevel::scalar, &kernels::scalar_kernels},
        {SimdLevel::sse2, &kernels::sse2_kernels},
        {SimdLevel::avx2, &kernels::avx2_kernels},
        {SimdLevel::avx512, &kernels::avx512_kernels}};
    for (const auto& [level, table_of] : tables) {
        if (!simd_supported(level)) continue;  // its code may not run here (EveryLevelThisCpuHasIsTested)
        const kernels::Kernels& k = table_of();
        const std::string name = simd_name(level);
        EXPECT_EQ(k.level, level) << name;
        EXPECT_EQ(&kernels::kernels_for(level), &k) << name;
        const std::pair<const char*, bool> every_level_runs[] = {
            {"match_row", k.match_row != nullptr},           {"plane_winners", k.plane_winners != nullptr},
            {"box_row_step", k.box_row_step != nullptr},     {"preprocess_row", k.preprocess_row != nullptr},
            {"median3_row", k.median3_row != nullptr},       {"median_taps", k.median_taps != nullptr},
            {"semi_dense_row", k.semi_dense_row != nullptr}, {"quarters_to_pixels", k.quarters_to_pixels != nullptr},
            {"own_checks_row", k.own_checks_row != nullptr}};
        for (const auto& [kernel, there] : every_level_runs) EXPECT_TRUE(there) << name << ": no " << kernel;
        const bool lanes = k.lane_layout_max_count > 0;
        EXPECT_LE(k.lane_layout_max_count, kernels::kLaneLayoutMaxCount) << name;
        EXPECT_EQ(k.sad_step != nullptr, lanes) << name;
        EXPECT_EQ(k.sad_step_winners != nullptr, lanes) << name;
        EXPECT_EQ(k.winners != nullptr, lanes || level == SimdLevel::scalar) << name;  // scalar: the reference
        EXPECT_LE(k.byte_plane_max_count, 255) << name;
        EXPECT_EQ(k.match_row_bytes != nullptr, k.byte_plane_max_count > 0) << name;
    }
}

// The levels above skip where the CPU lacks them; none may skip where it has them. The kernel's
// own list of CPU flags (read independently of the library's detection) names what this machine
// runs: each level it allows must be supported, so that its tests above ran.
TEST(SimdLevels, EveryLevelThisCpuHasIsTested) {
    std::ifstream cpuinfo("/proc/cpuinfo");
    ASSERT_TRUE(cpuinfo) << "/proc/cpuinfo";
    std::set<std::string> flags;
    for (std::string line; std::getline(cpuinfo, line);)
        if (line.rfind("flags", 0) == 0) {
            std::istringstream words(line.substr(line.find(':') + 1));
            for (std::string w; words >> w;) flags.insert(w);
            break;
        }
    ASSERT_FALSE(flags.empty());
    auto has = [&](std::initializer_list<const char*> names) {
        for (const char* n : names)
            if (!flags.count(n)) return false;
        return true;
    };
    EXPECT_EQ(simd_supported(SimdLevel::sse2), has({"sse2"}));
    EXPECT_EQ(simd_supported(SimdLevel::avx2), has({"avx2"}));
    EXPECT_EQ(simd_supported(SimdLevel::avx512), has({"avx512f", "avx512bw", "avx512vl"}));
    RecordProperty("best_level", simd_name(resolve_simd(SimdLevel::best)));
}

// Where the AVX2 kernels read scattered values by scalar loads instead of gathers (the Gather Data
// Sampling microcode): the kernel's status lines as Linux writes them, and the override CTest
// sets, so that this program's tests run once with each way (tests/CMakeLists.txt).
TEST(SimdLevels, SlowGathersFollowTheGatherDataSamplingStatusAndTheOverride) {
    EXPECT_TRUE(gathers_slow_for_status("Mitigation: Microcode\n"));
    EXPECT_TRUE(gathers_slow_for_status("Mitigation: Microcode (locked)\n"));
    EXPECT_TRUE(gathers_slow_for_status("Unknown: Dependent on hypervisor mitigation\n"));
    EXPECT_FALSE(gathers_slow_for_status("Not affected\n"));
    EXPECT_FALSE(gathers_slow_for_status("Vulnerable\n"));
    EXPECT_FALSE(gathers_slow_for_status("Vulnerable: No microcode\n"));
    EXPECT_FALSE(gathers_slow_for_status(nullptr));
    const char* forced = std::getenv("VIDET_SLOW_GATHERS");
    ASSERT_NE(forced, nullptr) << "CTest runs this program with VIDET_SLOW_GATHERS=0 and =1";
    EXPECT_EQ(gathers_slow(), std::string(forced) == "1");
    RecordProperty("slow_gathers", gathers_slow() ? "1" : "0");
}
