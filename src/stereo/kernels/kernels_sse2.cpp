// SSE2 level: 8 pixel lanes per vector.
#include <emmintrin.h>

#include "kernels.hpp"
#include "median_network.inc"
#include "row_kernels.inc"
#include "plane_kernels.inc"

namespace videt::stereo::kernels {
namespace {

struct OpsSse2 {
    using V = __m128i;
    static constexpr int lanes = 8;
    static constexpr int winner_block = 4;  // vectors of pixels per winner block: 8 of state, 4 of costs
    static constexpr bool register_shifts = false;  // a window reaches past the next vector
    static V load(const std::int16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
    static void store(std::int16_t* p, V v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
    static V set1(std::int16_t v) { return _mm_set1_epi16(v); }
    static V add(V a, V b) { return _mm_add_epi16(a, b); }
    static V sub(V a, V b) { return _mm_sub_epi16(a, b); }
    static V absdiff(V a, V b) {  // SSE2 has no 16-bit absolute value
        return _mm_max_epi16(_mm_sub_epi16(a, b), _mm_sub_epi16(b, a));
    }
    static V min(V a, V b) { return _mm_min_epi16(a, b); }
    static V max(V a, V b) { return _mm_max_epi16(a, b); }
    static V eq(V a, V b) { return _mm_cmpeq_epi16(a, b); }
    static V or_(V a, V b) { return _mm_or_si128(a, b); }
    static V xor_(V a, V b) { return _mm_xor_si128(a, b); }
    // Where c < best: best = c and best_k1 = k1 (k1 grows plane by plane, so the max keeps it).
    static void improve(V c, V k1, V& best, V& best_k1) {
        const V smaller = _mm_cmpgt_epi16(best, c);
        best = _mm_min_epi16(best, c);
        best_k1 = _mm_max_epi16(best_k1, _mm_and_si128(smaller, k1));
    }
};

// Signed 16-bit min/max for the median network.
struct MedianOpsSse2 {
    using V = __m128i;
    using Scalar = ScalarMedianOps;
    static constexpr int lanes = 8;
    static V load(const std::int16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
    static void store(std::int16_t* p, V v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
    static V set1(std::int16_t v) { return _mm_set1_epi16(v); }
    static V min(V a, V b) { return _mm_min_epi16(a, b); }
    static V max(V a, V b) { return _mm_max_epi16(a, b); }
};

}  // namespace

const Kernels& sse2_kernels() {
    static const Kernels k{
        .level = SimdLevel::sse2,
        .match_row = match_row_simd<OpsSse2>,
        .plane_winners = plane_winners_simd<OpsSse2>,
        .box_row_step = box_row_step_impl,
        .preprocess_row = preprocess_row_impl,
        .median3_row = median3_row_impl,
        .median_taps = median_taps_impl<MedianOpsSse2>,
        .semi_dense_row = semi_dense_row_impl,
        .quarters_to_pixels = quarters_to_pixels_impl,
        .own_checks_row = own_checks_row_impl,
    };
    return k;
}

}  // namespace videt::stereo::kernels
