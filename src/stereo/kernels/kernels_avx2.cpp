// AVX2 level: 16 pixel lanes per vector.
#include <immintrin.h>

#include "kernels.hpp"
// Switches for comparisons (the defaults are the kernels kept): VIDET_AVX2_PLANE_GROUP 1 steps
// one plane a vector for every window, with whole-vector shifts; where planes are stepped one a
// vector, VIDET_AVX2_SHIFTS 0 stores the window's runs and reads them back as SSE2 does;
// VIDET_AVX2_ROW_PAIRS 0: the grouped step reads the rows entering and leaving separately.
#ifndef VIDET_AVX2_SHIFTS
#define VIDET_AVX2_SHIFTS 1
#endif
#ifndef VIDET_AVX2_PLANE_GROUP
#define VIDET_AVX2_PLANE_GROUP 2
#endif
#ifndef VIDET_AVX2_ROW_PAIRS
#define VIDET_AVX2_ROW_PAIRS 1
#endif
#include "median_network.inc"
#include "row_kernels.inc"
#include "plane_kernels.inc"
#include "byte_plane_kernels.inc"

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
    // Planes k and k + 1 in a vector's two halves for the row step of the 9-column window
    // (plane_step_groups): shift_in<m>, lanes m .. 7 of each half of a then the first m of b's,
    // is one in-lane align, where shift<m> takes a cross-lane permute as well.
    static constexpr int plane_group = VIDET_AVX2_PLANE_GROUP, part_lanes = 8;
    template <int m>
    static V shift_in(V a, V b) {
        static_assert(m > 0 && m < 8);
        return _mm256_alignr_epi8(b, a, 2 * m);
    }
    static V load_same(const std::int16_t* p) { return _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))); }
    template <class T>
    static V load_parts(T* const (&p)[2], int u) {
        return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p[0] + u))),
                                       _mm_loadu_si128(reinterpret_cast<const __m128i*>(p[1] + u)), 1);
    }
    static void store_parts(std::int16_t* const (&p)[2], int u, V v) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p[0] + u), _mm256_castsi256_si128(v));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p[1] + u), _mm256_extracti128_si256(v, 1));
    }
    static constexpr bool takes_row_pairs = VIDET_AVX2_ROW_PAIRS;
    // Rows of byte pairs (in | out << 8): min(T, |in_L - in_R|) - min(T, |out_L - out_R|) in each
    // 16-bit lane, by byte absolute differences (exact for 0..255) truncated at T (cap: T in every
    // byte) and a multiply-add of each pair by +1 and -1 (into -255..255, no saturation).
    static V pair_delta(V left, V right, V cap) {
        const V differences = _mm256_or_si256(_mm256_subs_epu8(left, right), _mm256_subs_epu8(right, left));
        return _mm256_maddubs_epi16(_mm256_min_epu8(differences, cap), _mm256_set1_epi16(static_cast<short>(0xFF01)));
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
    // a time, by gathers, or by scalar loads where the gathers are slowed by the Gather Data
    // Sampling microcode (videt::gathers_slow(): the Intel cores from Skylake to Rocket Lake;
    // Intel, "Gather Data Sampling Mitigation Performance Analysis", 2024). On Zen 5 the two
    // take about the same time; llvm-mca, which models the cores without that microcode, puts
    // the loads at 0.65-0.68 cycles per pixel-disparity of the AVX2 match against 0.61-0.63
    // with the gathers on the Intel cores, 0.50 against 0.44 on Zen 3.
    static constexpr bool gathers_neighbours = true;
    static void neighbours(const PlaneWinners& j, int x0, int x1) {
        if (videt::gathers_slow()) neighbours_by_loads(j, x0, x1);
        else neighbours_by_gathers(j, x0, x1);
    }
    // Pixels x .. x + 7 in 32-bit lanes, their winners' planes k (< 0: none) and where the winner
    // has both neighbours (0 < k < min(count - 1, x - min_d)).
    struct WinnerLanes {
        __m256i xs, k, inside;
    };
    static WinnerLanes winner_lanes(const PlaneWinners& j, int x) {
        const __m256i min_d = _mm256_set1_epi32(j.min_disparity);
        const __m256i d = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(j.out.left_d + x)));
        const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
        const __m256i k = _mm256_sub_epi32(d, min_d);
        const __m256i last = _mm256_min_epi32(_mm256_set1_epi32(j.disparity_count - 1), _mm256_sub_epi32(xs, min_d));
        return {xs, k, _mm256_and_si256(_mm256_cmpgt_epi32(k, _mm256_setzero_si256()), _mm256_cmpgt_epi32(last, k))};
    }
    // Each neighbour by a gather of 32-bit words at 2-byte steps (hence the planes' slack past
    // their end), only where the winner has both.
    VIDET_MCA_NOINLINE static void neighbours_by_gathers(const PlaneWinners& j, int x0, int x1) {
        const __m256i stride = _mm256_set1_epi32(static_cast<int>(j.plane_stride));
        const __m256i none = _mm256_set1_epi32(0x7FFF);  // kNoNeighbourCost, biased
        const __m256i low16 = _mm256_set1_epi32(0xFFFF);
        const __m128i bias = _mm_set1_epi16(kBiasedZero);
        const int* const words = reinterpret_cast<const int*>(j.planes);
        int x = x0;
        for (; x + 8 <= x1; x += 8) {  // mca: match loop
            const WinnerLanes w = winner_lanes(j, x);
            const __m256i xs = w.xs, k = w.k, inside = w.inside;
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
    // The neighbours' indices computed in a vector, then each neighbour by a scalar load put into
    // its lane (from plane 0 where the winner has no neighbours, then replaced).
    static void neighbours_by_loads(const PlaneWinners& j, int x0, int x1) {
        const __m256i one = _mm256_set1_epi32(1);
        const __m256i stride = _mm256_set1_epi32(static_cast<int>(j.plane_stride));
        const __m128i none = _mm_set1_epi16(static_cast<short>(videt::stereo::kNoNeighbourCost));
        const __m128i bias = _mm_set1_epi16(kBiasedZero);
        const std::uint16_t* const planes = j.planes;
        int x = x0;
        for (; x + 8 <= x1; x += 8) {
            const WinnerLanes w = winner_lanes(j, x);
            const __m256i xs = w.xs, k = w.k, inside = w.inside;
            // The value at plane k_of_lane and pixel x of each lane, k_of_lane 0 where not inside.
            auto lanes = [&](__m256i k_of_lane) {
                alignas(32) int at[8];
                _mm256_store_si256(reinterpret_cast<__m256i*>(at),
                                   _mm256_add_epi32(_mm256_mullo_epi32(_mm256_and_si256(k_of_lane, inside), stride), xs));
                const __m128i v = _mm_setr_epi16(
                    static_cast<short>(planes[at[0]]), static_cast<short>(planes[at[1]]), static_cast<short>(planes[at[2]]),
                    static_cast<short>(planes[at[3]]), static_cast<short>(planes[at[4]]), static_cast<short>(planes[at[5]]),
                    static_cast<short>(planes[at[6]]), static_cast<short>(planes[at[7]]));
                return _mm_xor_si128(v, bias);
            };
            const __m128i inside16 = _mm_packs_epi32(_mm256_castsi256_si128(inside), _mm256_extracti128_si256(inside, 1));
            const __m128i before = _mm_blendv_epi8(none, lanes(_mm256_sub_epi32(k, one)), inside16);
            const __m128i after = _mm_blendv_epi8(none, lanes(_mm256_add_epi32(k, one)), inside16);
            _mm_storeu_si128(reinterpret_cast<__m128i*>(j.out.cost_before + x), before);
            _mm_storeu_si128(reinterpret_cast<__m128i*>(j.out.cost_after + x), after);
        }
        winner_neighbours(j, x, x1);
    }
    // Where c < best: best = c and best_k1 = k1. (The blend written before the min: so ordered,
    // GCC 12 copies fewer registers in the winner loops, and llvm-mca's Skylake takes the left
    // winners of 4 vectors a plane in 9.1 cycles instead of 14.5.)
    static void improve(V c, V k1, V& best, V& best_k1) {
        const V smaller = _mm256_cmpgt_epi16(best, c);
        best_k1 = _mm256_blendv_epi8(best_k1, k1, smaller);  // k1 where c is strictly smaller
        best = _mm256_min_epi16(c, best);
    }
};

// The byte planes (byte_plane_kernels.inc): 32 pixel lanes per vector, 16 to each half in the
// step, where the two halves hold planes k and k + 1.
struct ByteOpsAvx2 {
    using V = __m256i;
    using Wide = OpsAvx2;
    static constexpr int lanes = 32;
    static constexpr int winner_block = 4;  // vectors of pixels per winner block
    static constexpr int plane_group = 2, part_lanes = 16;
    static constexpr bool prebuilt_right_parts = true;
    static V load_whole(const std::uint8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static void store_whole(std::uint8_t* p, V v) { _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), v); }
    template <int m>
    static V shift_in(V a, V b) {  // lanes m .. 15 of each half of a, then the first m of b's
        static_assert(m > 0 && m < 16);
        return _mm256_alignr_epi8(b, a, m);
    }
    static V load_same(const std::uint8_t* p) { return _mm256_broadcastsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))); }
    template <class T>
    static V load_parts(T* const (&p)[2], int u) {
        return _mm256_inserti128_si256(_mm256_castsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p[0] + u))),
                                       _mm_loadu_si128(reinterpret_cast<const __m128i*>(p[1] + u)), 1);
    }
    static void store_parts(std::uint8_t* const (&p)[2], int u, V v) {
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p[0] + u), _mm256_castsi256_si128(v));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(p[1] + u), _mm256_extracti128_si256(v, 1));
    }
    static V load(const std::int8_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static V set1(std::int8_t v) { return _mm256_set1_epi8(v); }
    static V add(V a, V b) { return _mm256_add_epi8(a, b); }
    static V sub(V a, V b) { return _mm256_sub_epi8(a, b); }
    // |a - b| of bytes 0..255: the larger less the smaller.
    static V absdiff(V a, V b) { return _mm256_sub_epi8(_mm256_max_epu8(a, b), _mm256_min_epu8(a, b)); }
    static V umin(V a, V b) { return _mm256_min_epu8(a, b); }
    static V max(V a, V b) { return _mm256_max_epi8(a, b); }
    static V xor_(V a, V b) { return _mm256_xor_si256(a, b); }
    static void improve(V c, V k1, V& best, V& best_k1) {  // as OpsAvx2::improve, on signed bytes
        const V smaller = _mm256_cmpgt_epi8(best, c);
        best_k1 = _mm256_blendv_epi8(best_k1, k1, smaller);
        best = _mm256_min_epi8(c, best);
    }
    static __m256i widen_low(V v) { return _mm256_cvtepu8_epi16(_mm256_castsi256_si128(v)); }
    static __m256i widen_high(V v) { return _mm256_cvtepu8_epi16(_mm256_extracti128_si256(v, 1)); }
    // The sub-pixel neighbours of the left winners of pixels [x0, x1), 8 at a time by gathers of
    // 32-bit words at byte steps (the planes' slack past their end covers the 3 bytes read past
    // a pixel), or by the scalar loop where gathers are slow (OpsAvx2::neighbours).
    VIDET_MCA_NOINLINE static void neighbours(const BytePlaneWinners& j, int x0, int x1) {
        if (videt::gathers_slow()) return winner_neighbours(j, x0, x1);
        const __m256i stride = _mm256_set1_epi32(static_cast<int>(j.plane_stride));
        const __m256i min_d = _mm256_set1_epi32(j.min_disparity);
        const __m256i low8 = _mm256_set1_epi32(0xFF), bias = _mm256_set1_epi32(0x80), none = _mm256_set1_epi32(0xFFFF);
        const int* const words = reinterpret_cast<const int*>(j.planes);
        int x = x0;
        for (; x + 8 <= x1; x += 8) {  // mca: match loop
            const __m256i d = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(j.out.left_d + x)));
            const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
            const __m256i k = _mm256_sub_epi32(d, min_d);
            const __m256i last = _mm256_min_epi32(_mm256_set1_epi32(j.disparity_count - 1), _mm256_sub_epi32(xs, min_d));
            const __m256i inside = _mm256_and_si256(_mm256_cmpgt_epi32(k, _mm256_setzero_si256()), _mm256_cmpgt_epi32(last, k));
            const __m256i at = _mm256_add_epi32(_mm256_mullo_epi32(k, stride), xs);
            // Each lane's byte unbiased, 0xFFFF (kNoNeighbourCost) where the winner lacks a neighbour.
            auto cost = [&](__m256i index) {
                const __m256i v = _mm256_mask_i32gather_epi32(none, words, index, inside, 1);
                return _mm256_or_si256(_mm256_xor_si256(_mm256_and_si256(v, low8), bias), _mm256_andnot_si256(inside, none));
            };
            auto pack = [](__m256i v) {  // the 8 lanes' low 16 bits, in order
                return _mm256_castsi256_si128(_mm256_permute4x64_epi64(_mm256_packus_epi32(v, v), 0x08));
            };
            _mm_storeu_si128(reinterpret_cast<__m128i*>(j.out.cost_before + x), pack(cost(_mm256_sub_epi32(at, stride))));
            _mm_storeu_si128(reinterpret_cast<__m128i*>(j.out.cost_after + x), pack(cost(_mm256_add_epi32(at, stride))));
        }
        winner_neighbours(j, x, x1);
    }
};

// Indices of the set bits of each 8-bit mask, in order (the rest 0): the lanes a permute packs to
// the front.
struct CompressTable {
    std::uint8_t lanes[256][8];
    constexpr CompressTable() : lanes() {
        for (int m = 0; m < 256; ++m) {
            int n = 0;
            for (int i = 0; i < 8; ++i)
                if (m >> i & 1) lanes[m][n++] = static_cast<std::uint8_t>(i);
        }
    }
};
constexpr CompressTable kCompress{};

// own_checks_row (kernels.hpp) 8 pixels at a time, without branches: the right view's winners
// by 8 scalar loads put together in a vector (with a gather of them instead, Zen 5 took 0.75
// against 0.47 ms for the validate stage at 640x480/64, and on the Intel cores with the Gather
// Data Sampling microcode gathers can be much slower), the reasons in validate.hpp's order by
// blends, the accepted pixels packed to the front by a permute and stored whole (the lists have
// 16 entries of room).
int own_checks_row_avx2(const OwnChecksRow& j) {
    using videt::stereo::Rejection;
    using videt::stereo::to_byte;
    const int width = j.width;
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i zero = _mm256_setzero_si256();
    const __m256i tolerance = _mm256_set1_epi32(j.tolerance);
    const __m256i border_reason = _mm256_set1_epi32(to_byte(Rejection::border));
    const __m256i texture_reason = _mm256_set1_epi32(to_byte(Rejection::texture));
    const __m256i left_right_reason = _mm256_set1_epi32(to_byte(Rejection::left_right));
    const std::int16_t* const right_d = j.right_d;
    int n = 0, x = 0;
    for (; x + 8 <= width; x += 8) {
        const __m256i d = _mm256_cvtepi16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(j.disparity + x)));
        const __m256i xs = _mm256_add_epi32(_mm256_set1_epi32(x), lane);
        const __m256i border = _mm256_cmpgt_epi32(zero, d);
        __m256i textureless = zero, inconsistent = zero;
        if (j.texture_ok)
            textureless = _mm256_cmpeq_epi32(
                _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(j.texture_ok + x))), zero);
        if (j.right_d) {
            alignas(32) int xr[8];  // x - d, or x
            _mm256_store_si256(reinterpret_cast<__m256i*>(xr), _mm256_sub_epi32(xs, _mm256_andnot_si256(border, d)));
            const __m256i dr = _mm256_setr_epi32(right_d[xr[0]], right_d[xr[1]], right_d[xr[2]], right_d[xr[3]],
                                                 right_d[xr[4]], right_d[xr[5]], right_d[xr[6]], right_d[xr[7]]);
            inconsistent = _mm256_or_si256(_mm256_cmpgt_epi32(zero, dr),
                                           _mm256_cmpgt_epi32(_mm256_abs_epi32(_mm256_sub_epi32(dr, d)), tolerance));
        }
        __m256i r = _mm256_and_si256(inconsistent, left_right_reason);
        r = _mm256_blendv_epi8(r, texture_reason, textureless);
        r = _mm256_blendv_epi8(r, border_reason, border);
        const __m128i r16 = _mm_packs_epi32(_mm256_castsi256_si128(r), _mm256_extracti128_si256(r, 1));
        _mm_storel_epi64(reinterpret_cast<__m128i*>(j.reason + x), _mm_packus_epi16(r16, r16));
        const int accepted = ~_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_or_si256(border, _mm256_or_si256(textureless, inconsistent)))) & 0xFF;
        const __m256i pick = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(kCompress.lanes[accepted])));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(j.accepted + n), _mm256_permutevar8x32_epi32(xs, pick));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(j.accepted_xr + n),
                            _mm256_permutevar8x32_epi32(_mm256_sub_epi32(xs, d), pick));
        n += __builtin_popcount(static_cast<unsigned>(accepted));
    }
    return own_checks_from(j, x, n);  // the last pixels as the reference does them
}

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
    static const Kernels k{
        .level = SimdLevel::avx2,
        .match_row = match_row_simd<OpsAvx2>,
        .plane_winners = plane_winners_simd<OpsAvx2>,
        .box_row_step = box_row_step_impl,
        .preprocess_row = preprocess_row_impl,
        .median3_row = median3_row_impl,
        .median_taps = median_taps_impl<MedianOpsAvx2>,
        .semi_dense_row = semi_dense_row_impl,
        .quarters_to_pixels = quarters_to_pixels_impl,
        .own_checks_row = own_checks_row_avx2,
        .byte_plane_max_count = 255,
        .match_row_bytes = match_row_bytes_simd<ByteOpsAvx2>,
    };
    return k;
}

}  // namespace videt::stereo::kernels
