// AVX2 level: 16 pixel lanes per vector.
#include <immintrin.h>

#include "kernels.hpp"
#ifndef VIDET_AVX2_SHIFTS
#define VIDET_AVX2_SHIFTS 1
#endif
#include "median_network.inc"
#include "row_kernels.inc"
#include "plane_kernels.inc"

namespace videt::stereo::kernels {
namespace {

struct OpsAvx2 {
    using V = __m256i;
    static constexpr int lanes = 16;
    static constexpr int winner_block = 4;  // vectors of pixels per winner block: 8 of state, 4 of costs
    static constexpr bool register_shifts = VIDET_AVX2_SHIFTS;
    // Lanes m .. 15 of a, then lanes 0 .. m - 1 of b: [a's high half, b's low half], then an
    // align within 128-bit halves.
    template <int m>
    static V shift(V a, V b) {
        const V middle = _mm256_permute2x128_si256(a, b, 0x21);
        if constexpr (m == 8) return middle;
        else if constexpr (m < 8) return _mm256_alignr_epi8(middle, a, 2 * m);
        else return _mm256_alignr_epi8(b, middle, 2 * (m - 8));
    }
    static V load(const std::int16_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static void store(std::int16_t* p, V v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    static V set1(std::int16_t v) { return _mm256_set1_epi16(v); }
    static V add(V a, V b) { return _mm256_add_epi16(a, b); }
    static V sub(V a, V b) { return _mm256_sub_epi16(a, b); }
    static V absdiff(V a, V b) { return _mm256_abs_epi16(_mm256_sub_epi16(a, b)); }
    static V min(V a, V b) { return _mm256_min_epi16(a, b); }
    static V max(V a, V b) { return _mm256_max_epi16(a, b); }
    static V eq(V a, V b) { return _mm256_cmpeq_epi16(a, b); }
    static V or_(V a, V b) { return _mm256_or_si256(a, b); }
    static V xor_(V a, V b) { return _mm256_xor_si256(a, b); }
    // The sub-pixel neighbours of the left winners of pixels [x0, x1) (plane_kernels.inc), 8 at
    // a time: each neighbour by a gather of 32-bit words at 2-byte steps (hence the planes' slack
    // past their end), only where the winner has both.
    static constexpr bool gathers_neighbours = true;
    VIDET_MCA_NOINLINE static void neighbours(const PlaneWinners& j, int x0, int x1) {
        const __m256i min_d = _mm256_set1_epi32(j.min_disparity);
        const __m256i last_k = _mm256_set1_epi32(j.disparity_count - 1);
        const __m256i stride = _mm256_set1_epi32(static_cast<int>(j.plane_stride));
        const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        const __m256i none = _mm256_set1_epi32(0x7FFF);  // kNoNeighbourCost, biased
        const __m256i low16 = _mm256_set1_epi32(0xFFFF);
        const __m128i bias = _mm_set1_epi16(kBiasedZero);
        const int* const words = reinterpret_cast<const int*>(j.planes);
        int x = x0;
        for (; x + 8 <= x1; x += 8) {  // mca: match loop
            const __m256i d = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(j.out.left_d + x)));
            const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), lane);
            const __m256i k = _mm256_sub_epi32(d, min_d);  // < 0 where there is no winner
            const __m256i last = _mm256_min_epi32(last_k, _mm256_sub_epi32(xs, min_d));
            const __m256i inside = _mm256_and_si256(_mm256_cmpgt_epi32(k, _mm256_setzero_si256()), _mm256_cmpgt_epi32(last, k));
            const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(k, stride), xs);
            const __m256i before = _mm256_mask_i32gather_epi32(none, words, _mm256_sub_epi32(at, stride), inside, 2);
            const __m256i after = _mm256_mask_i32gather_epi32(none, words, _mm256_add_epi32(at, stride), inside, 2);
            // Low 16 bits of each word, packed in order, unbiased.
            auto pack = [&](__m256i v) {
                const __m256i p = _mm256_permute4x64_epi64(_mm256_packus_epi32(_mm256_and_si256(v, low16), _mm256_setzero_si256()), 0x08);
                return _mm_xor_si128(_mm256_castsi256_si128(p), bias);
            };
            _mm_storeu_si128(reinterpret_cast<__m128i*>(j.out.cost_before + x), pack(before));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(j.out.cost_after + x), pack(after));
        }
        winner_neighbours(j, x, x1);
    }
    // Where c < best: best = c and best_k1 = k1 (k1 grows plane by plane, so the max keeps it).
    static void improve(V c, V k1, V& best, V& best_k1) {
        const V smaller = _mm256_cmpgt_epi16(best, c);
        best = _mm256_min_epi16(best, c);
        best_k1 = _mm256_max_epi16(best_k1, _mm256_and_si256(smaller, k1));
    }
};

// Signed 16-bit min/max for the median network.
struct MedianOpsAvx2 {
    using V = __m256i;
    using Scalar = ScalarMedianOps;
    static constexpr int lanes = 16;
    static V load(const std::int16_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static void store(std::int16_t* p, V v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    static V set1(std::int16_t v) { return _mm256_set1_epi16(v); }
    static V min(V a, V b) { return _mm256_min_epi16(a, b); }
    static V max(V a, V b) { return _mm256_max_epi16(a, b); }
};

}  // namespace

const Kernels& avx2_kernels() {
    static const Kernels k{SimdLevel::avx2, match_row_simd<OpsAvx2>, plane_winners_simd<OpsAvx2>, 0, nullptr, nullptr, nullptr, box_row_step_impl, preprocess_row_impl,
                           median3_row_impl,
                           median_taps_impl<MedianOpsAvx2>, semi_dense_row_impl, quarters_to_pixels_impl, own_checks_row_impl};
    return k;
}

}  // namespace videt::stereo::kernels
