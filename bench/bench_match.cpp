// The match stage's parts, one SIMD level at a time: a whole 640x480/64 frame of SadRowCost rows
// (the 9x9 window stepped row by row), with the winners it is asked for — none (the planes'
// step alone), the left winners, also their sub-pixel neighbours, also the right view's winners
// (what the matcher asks for by default). Each part's cost is the difference between two
// neighbouring rows of the table (docs/performance.md, "Where the match's time goes"). Input: bench_stereo's synthetic textured pair, normalised as
// the matcher does. Run by hand: build/bench/bench_match [--benchmark_repetitions=5].
#include <benchmark/benchmark.h>

#include <vector>

#include "videt/simd.hpp"
#include "videt/stereo/params.hpp"
#include "videt/stereo/preprocess.hpp"
#include "videt/stereo/sad.hpp"
#include "videt/synthetic.hpp"

using namespace videt;
using namespace videt::stereo;

namespace {

constexpr int kWidth = 640, kHeight = 480, kMaxDisparity = 63, kWindow = 9;

struct NormalisedPair {
    ImageU8 left, right;
};

const NormalisedPair& pair() {
    static const NormalisedPair p = [] {
        const SyntheticFrame frame = render_synthetic(textured_planes_scene(kWidth, kHeight, kMaxDisparity));
        NormalisedPair n{ImageU8(kWidth, kHeight), ImageU8(kWidth, kHeight)};
        BoxSumRows box;
        preprocess_rows(frame.left, 7, 0.0, 0, kHeight, box, n.left, nullptr);
        preprocess_rows(frame.right, 7, 0.0, 0, kHeight, box, n.right, nullptr);
        return n;
    }();
    return p;
}

enum class Winners { none, left, left_neighbours, all };

void BM_MatchFrame(benchmark::State& state, SimdLevel level, Winners asked) {
    if (!simd_supported(level)) {
        state.SkipWithError("this CPU lacks the level");
        return;
    }
    const NormalisedPair& p = pair();
    SadRowCost sad;
    sad.configure(kWidth, kHeight, 0, kMaxDisparity, kWindow, videt::stereo::StereoParams{}.cost_truncation, level);
    std::vector<std::int16_t> left_d(kWidth), right_d(kWidth);
    std::vector<std::uint16_t> left_cost(kWidth), before(kWidth), after(kWidth);
    WinnerRow w;
    if (asked != Winners::none) w.left_d = left_d.data(), w.left_cost = left_cost.data();
    if (asked == Winners::left_neighbours || asked == Winners::all) w.cost_before = before.data(), w.cost_after = after.data();
    if (asked == Winners::all) w.right_d = right_d.data();
    const WinnerRow* winners = asked == Winners::none ? nullptr : &w;
    for (auto _ : state) {
        sad.start(p.left, p.right, 0, winners);
        for (int y = 1; y < kHeight; ++y) sad.next(winners);
        benchmark::DoNotOptimize(left_d.data());
        benchmark::ClobberMemory();
    }
    state.counters["pixel_disparities"] =
        benchmark::Counter(double(kWidth) * kHeight * (kMaxDisparity + 1) * state.iterations(), benchmark::Counter::kIsRate);
}

// Every part, on each level's layout for the 9 px window and the default truncation (the byte
// planes on AVX2 and AVX-512, kernels.hpp).
void register_level(const char* name, SimdLevel level) {
    const std::pair<const char*, Winners> all[] = {
        {"step", Winners::none}, {"+left", Winners::left}, {"+neighbours", Winners::left_neighbours}, {"+right", Winners::all}};
    for (const auto& [part, asked] : all)
        benchmark::RegisterBenchmark((std::string("match/") + name + "/" + part).c_str(), BM_MatchFrame, level, asked)
            ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
    register_level("sse2", SimdLevel::sse2);
    register_level("avx2", SimdLevel::avx2);
    register_level("avx512", SimdLevel::avx512);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
}
