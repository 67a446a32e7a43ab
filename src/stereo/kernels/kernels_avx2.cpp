// AVX2 level: 16 disparity lanes per vector.
#include <immintrin.h>

#include "kernels.hpp"
#include "median_network.inc"
#include "row_kernels.inc"
#include "simd_kernels.inc"

namespace videt::stereo::kernels {
namespace {

struct OpsAvx2 {
    using V16 = __m256i;
    using M = __m256i;
    static constexpr int lanes = 16;
    static constexpr bool pair_absdiff = true;
    static __m128i broadcast8(std::uint8_t v) { return _mm_set1_epi8(static_cast<char>(v)); }
    static V16 absdiff_widen(__m128i l, const std::uint8_t* r) {
        const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(r));
        return _mm256_cvtepu8_epi16(_mm_sub_epi8(_mm_max_epu8(l, v), _mm_min_epu8(l, v)));
    }
    static __m256i broadcast_pair8(std::uint8_t v) { return _mm256_set1_epi8(static_cast<char>(v)); }
    static void absdiff_widen_pair(__m256i l, const std::uint8_t* r, V16& lo, V16& hi) {
        const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(r));
        const __m256i d = _mm256_sub_epi8(_mm256_max_epu8(l, v), _mm256_min_epu8(l, v));
        lo = _mm256_cvtepu8_epi16(_mm256_castsi256_si128(d));
        hi = _mm256_cvtepu8_epi16(_mm256_extracti128_si256(d, 1));
    }
    static V16 load(const std::uint16_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static void store(std::uint16_t* p, V16 v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    static V16 set1(std::uint16_t v) { return _mm256_set1_epi16(static_cast<short>(v)); }
    static V16 iota(int base) {
        return _mm256_add_epi16(_mm256_setr_epi16(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15),
                                set1(static_cast<std::uint16_t>(base)));
    }
    static V16 add(V16 a, V16 b) { return _mm256_add_epi16(a, b); }
    static V16 sub(V16 a, V16 b) { return _mm256_sub_epi16(a, b); }
    static V16 min(V16 a, V16 b) { return _mm256_min_epu16(a, b); }
    static M gt_i16(V16 a, V16 b) { return _mm256_cmpgt_epi16(a, b); }
    static V16 select(M m, V16 a, V16 b) { return _mm256_blendv_epi8(b, a, m); }
    static V16 select_where_changed(V16 now, V16 before, V16 a, V16 b) {
        return _mm256_blendv_epi8(a, b, _mm256_cmpeq_epi16(now, before));
    }
    static V16 or_mask(V16 v, M m) { return _mm256_or_si256(v, m); }
    static std::uint16_t hmin(V16 v) {
        const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(v), _mm256_extracti128_si256(v, 1));
        return static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(m)));
    }
    static int first_equal(V16 v, V16 target) {
        const unsigned bits = static_cast<unsigned>(_mm256_movemask_epi8(_mm256_cmpeq_epi16(v, target)));
        return bits ? std::countr_zero(bits) / 2 : -1;
    }
    static V16 shift_up(V16 cur, V16 below) {
        const __m256i t = _mm256_permute2x128_si256(below, cur, 0x21);  // [below.high, cur.low]
        return _mm256_alignr_epi8(cur, t, 14);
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
    static const Kernels k{SimdLevel::avx2, sad_step_simd<OpsAvx2>, winners_simd<OpsAvx2>, sad_step_winners_simd<OpsAvx2>, box_row_step_impl, preprocess_row_impl,
                           median3_row_impl,
                           median_taps_impl<MedianOpsAvx2>, semi_dense_row_impl, quarters_to_pixels_impl, own_checks_row_impl};
    return k;
}

}  // namespace videt::stereo::kernels
