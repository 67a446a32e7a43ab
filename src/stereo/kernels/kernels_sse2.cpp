// SSE2 level: 8 disparity lanes per vector.
#include <emmintrin.h>

#include "kernels.hpp"
#include "median_network.inc"
#include "row_kernels.inc"
#include "simd_kernels.inc"

namespace videt::stereo::kernels {
namespace {

struct OpsSse2 {
    using V16 = __m128i;
    using M = __m128i;
    static constexpr int lanes = 8;
    static constexpr bool pair_absdiff = true;
    static __m128i broadcast8(std::uint8_t v) { return _mm_set1_epi8(static_cast<char>(v)); }
    static V16 absdiff_widen(__m128i l, const std::uint8_t* r) {
        const __m128i v = _mm_loadl_epi64(reinterpret_cast<const __m128i*>(r));
        const __m128i d = _mm_sub_epi8(_mm_max_epu8(l, v), _mm_min_epu8(l, v));
        return _mm_unpacklo_epi8(d, _mm_setzero_si128());
    }
    static __m128i broadcast_pair8(std::uint8_t v) { return _mm_set1_epi8(static_cast<char>(v)); }
    static void absdiff_widen_pair(__m128i l, const std::uint8_t* r, V16& lo, V16& hi) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r));
        const __m128i d = _mm_sub_epi8(_mm_max_epu8(l, v), _mm_min_epu8(l, v));
        lo = _mm_unpacklo_epi8(d, _mm_setzero_si128());
        hi = _mm_unpackhi_epi8(d, _mm_setzero_si128());
    }
    static V16 load(const std::uint16_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
    static void store(std::uint16_t* p, V16 v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }
    static V16 set1(std::uint16_t v) { return _mm_set1_epi16(static_cast<short>(v)); }
    static V16 iota(int base) { return _mm_add_epi16(_mm_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7), set1(static_cast<std::uint16_t>(base))); }
    static V16 add(V16 a, V16 b) { return _mm_add_epi16(a, b); }
    static V16 sub(V16 a, V16 b) { return _mm_sub_epi16(a, b); }
    static V16 min(V16 a, V16 b) { return _mm_sub_epi16(a, _mm_subs_epu16(a, b)); }
    static M gt_i16(V16 a, V16 b) { return _mm_cmpgt_epi16(a, b); }
    static V16 select(M m, V16 a, V16 b) { return _mm_or_si128(_mm_and_si128(m, a), _mm_andnot_si128(m, b)); }
    static V16 select_where_changed(V16 now, V16 before, V16 a, V16 b) {
        return select(_mm_cmpeq_epi16(now, before), b, a);
    }
    static V16 or_mask(V16 v, M m) { return _mm_or_si128(v, m); }
    static std::uint16_t hmin(V16 v) {
        v = min(v, _mm_srli_si128(v, 8));
        v = min(v, _mm_srli_si128(v, 4));
        v = min(v, _mm_srli_si128(v, 2));
        return static_cast<std::uint16_t>(_mm_cvtsi128_si32(v));
    }
    static int first_equal(V16 v, V16 target) {
        const int bits = _mm_movemask_epi8(_mm_cmpeq_epi16(v, target));
        return bits ? std::countr_zero(static_cast<unsigned>(bits)) / 2 : -1;
    }
    static V16 shift_up(V16 cur, V16 below) { return _mm_or_si128(_mm_slli_si128(cur, 2), _mm_srli_si128(below, 14)); }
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
    static const Kernels k{SimdLevel::sse2, sad_step_simd<OpsSse2>, winners_simd<OpsSse2>, sad_step_winners_simd<OpsSse2>, box_row_step_impl, preprocess_row_impl,
                           median3_row_impl,
                           median_taps_impl<MedianOpsSse2>, semi_dense_row_impl, quarters_to_pixels_impl, own_checks_row_impl};
    return k;
}

}  // namespace videt::stereo::kernels
