#pragma once
// The inner loops of the VSA stages, built once per SIMD level (kernels_<level>.cpp, each
// compiled for its instruction set) and chosen at run time. Every level gives bit-identical
// results; the scalar level is the reference the others are tested against.
#include <cstddef>
#include <cstdint>

#include "videt/simd.hpp"
#include "videt/stereo/sad.hpp"

// For scripts/mca.sh, which compiles the kernels to assembly with VIDET_MCA_ANALYSIS defined (the
// build never defines it): each match kernel of one template version stays a function of its own,
// so that the script finds it by name (its loops are the same code inlined or not). The script
// finds the loops by the source line of the `for` that carries the comment `mca: match loop`.
#ifdef VIDET_MCA_ANALYSIS
#define VIDET_MCA_NOINLINE [[gnu::noinline]]
#define VIDET_MCA_INLINE [[gnu::noinline]]
#else
#define VIDET_MCA_NOINLINE
#define VIDET_MCA_INLINE [[gnu::always_inline]] inline
#endif

namespace videt::stereo::kernels {

// The cost volume of one image row, in the first of two layouts (the other, disparity lanes, is
// further below; SadRowCost takes the one the level's lane_layout_max_count says): disparity
// planes. Plane k (disparity min_d + k) holds the window costs of every pixel x of the row at
// planes[k * plane_stride + x], biased by 0x8000 (cost ^ 0x8000, so that signed 16-bit min and
// compare order costs as unsigned on every level). Pixels run across the vector lanes, so the
// winners need no horizontal reduction (docs/performance.md, "Three layouts of the cost volume").

// One row step of the incremental SAD on every plane. Padded 16-bit rows: left_*[u] = L(u - r)
// and right_*[v] = R(v - r - min_d - (count - 1)), both clamped to the image, for the rows
// entering (in) and leaving (out, none at a band's start) the window. For every plane k and x:
//   planes[k][x] += sum_{u = x}^{x + 2r} (min(T, |left_in[u] - right_in[u + count - 1 - k]|)
//                                         - min(T, |left_out[u] - right_out[u + count - 1 - k]|))
// with T = truncation (sad.hpp), in 16-bit wrap-around arithmetic (the sums are exact: costs
// < 2^16). Lanes past the width
// carry values that callers ignore. runs: scratch, kPlaneRunRows rows of run_stride values.
struct PlaneStep {
    const std::int16_t* left_in = nullptr;
    const std::int16_t* right_in = nullptr;
    const std::int16_t* left_out = nullptr;
    const std::int16_t* right_out = nullptr;
    std::uint16_t* planes = nullptr;
    std::size_t plane_stride = 0;
    int width = 0, radius = 0, disparity_count = 0, truncation = 255;
    std::int16_t* runs = nullptr;
    std::size_t run_stride = 0;
    // Scratch of plane_scratch_values(width, radius, count), the level's own: rows of its own
    // built from the padded ones at the row's first chunk.
    std::int16_t* scratch = nullptr;
};
// Rows and values a row of PlaneStep::runs: the padded row and room for a vector's overrun (a
// level may work on chunks of the row, with rings of rows).
inline constexpr int kPlaneRunRows = 24;
inline std::size_t plane_run_stride(int width, int radius) { return static_cast<std::size_t>(width + 2 * radius + 160); }
// Values of the padded rows of PlaneStep: left, right.
inline std::size_t plane_left_row_size(int width, int radius) { return static_cast<std::size_t>(width + 2 * radius + 192); }
inline std::size_t plane_right_row_size(int width, int radius, int count) {
    return plane_left_row_size(width, radius) + static_cast<std::size_t>(count);
}
// PlaneStep::scratch, in values from its start: a left and a right row, each rounded up to a
// cache line (and 32 values before the right one), then the right row again in entries of up to
// kPlaneGroupValues values, one for each of its values.
inline constexpr int kPlaneGroupValues = 16;
struct PlaneScratchLayout {
    std::size_t left_values, right_values;  // the rows' lengths
    std::size_t right, groups, total;       // offsets of the right row and the entries; values in all
};
inline PlaneScratchLayout plane_scratch_layout(int width, int radius, int count) {
    PlaneScratchLayout l;
    l.left_values = plane_left_row_size(width, radius);
    l.right_values = plane_right_row_size(width, radius, count);
    l.right = (l.left_values + 31) / 32 * 32 + 32;
    l.groups = l.right + (l.right_values + 31) / 32 * 32;
    l.total = l.groups + l.right_values * kPlaneGroupValues;
    return l;
}
inline std::size_t plane_scratch_values(int width, int radius, int count) {
    return plane_scratch_layout(width, radius, count).total;
}
// Plane stride and the values the planes take, with the room the kernels may read past them and
// a spare plane past the last, which a level's step may write (nothing reads it).
inline std::size_t plane_stride_for(int width) { return static_cast<std::size_t>((width + 63) / 64 * 64 + 64); }
inline std::size_t plane_values(int width, int count) {
    return static_cast<std::size_t>(count + 1) * plane_stride_for(width) + static_cast<std::size_t>(count) + 256;
}

// Winner selection on the planes of one row into `out`: left winners as select_left_winners
// (validate.hpp); when cost_before/cost_after are set, the winner's neighbours' costs at d - 1
// and d + 1 for the sub-pixel fit (kNoNeighbourCost where d is at either end of its range at x);
// right winners as select_right_winners when right_d is set.
struct PlaneWinners {
    const std::uint16_t* planes = nullptr;
    std::size_t plane_stride = 0;
    int width = 0, min_disparity = 0, disparity_count = 0;
    WinnerRow out;  // where the winners go (sad.hpp)
};

// The disparity planes with costs in bytes, where every cost fits one: the largest, window^2 T,
// is below 256 (byte_costs_fit; with the default 9 px window and T = 3, 243). A level takes them
// for up to Kernels::byte_plane_max_count disparities. Plane k holds the costs of pixel x
// at planes[k * plane_stride + x], biased by 0x80 (cost ^ 0x80, so that signed byte min and
// compare order them as unsigned); a vector holds twice the pixels of the 16-bit planes. The row
// step is PlaneStep's, on rows of bytes, in 8-bit wrap-around arithmetic (exact: the costs are
// below 256): left_*[u] = L(u - r) and right_*[v] = R(v - r - min_d - (count - 1)), clamped to the
// image, each row readable from kByteRowMargin values before its first; planes: byte_plane_values
// bytes from kByteRowMargin bytes into a buffer.
inline constexpr int kByteRowMargin = 64;
// count planes of plane_stride_for(width) bytes, 3 spare planes past the last (a level may write
// them: it steps up to 4 planes at a time) and 256 bytes more, which kernels may read.
inline std::size_t byte_plane_values(int width, int count) {
    return static_cast<std::size_t>(count + 3) * plane_stride_for(width) + 256;
}
inline bool byte_costs_fit(int window, int truncation) { return window * window * truncation <= 255; }
struct BytePlaneStep {
    const std::uint8_t* left_in = nullptr;
    const std::uint8_t* right_in = nullptr;
    const std::uint8_t* left_out = nullptr;  // null where no row leaves
    const std::uint8_t* right_out = nullptr;
    std::uint8_t* planes = nullptr;
    std::size_t plane_stride = 0;
    int width = 0, radius = 0, disparity_count = 0, truncation = 255;
    // Scratch of byte_right_parts_values(width, count) bytes, 64-byte aligned, where a level may
    // prebuild the right rows in the parts its vectors take (byte_plane_kernels.inc).
    std::uint8_t* right_parts = nullptr;
};
inline std::size_t byte_right_parts_values(int width, int count) { return 2 * static_cast<std::size_t>(width + count + 64) * 16; }
// Winner selection on byte planes, as PlaneWinners on 16-bit ones.
struct BytePlaneWinners {
    const std::uint8_t* planes = nullptr;
    std::size_t plane_stride = 0;
    int width = 0, min_disparity = 0, disparity_count = 0;
    WinnerRow out;  // where the winners go (sad.hpp)
};

// The other layout, disparity lanes (the AVX-512 level's, up to kLaneLayoutMaxCount disparities:
// there all of a pixel's costs fit in the registers, and on the cores measured and modelled this
// layout's fused kernel was faster than the planes, docs/performance.md): the costs of pixel x are a row of `stride`
// lanes, lane k for disparity min_d + k.
//
// One row step of the incremental SAD in that layout. For every padded column u in [0, width + 2 radius) and
// disparity lane k in [0, stride):
//   column[u][k] += min(T, |left_in[u] - right_in[right_offset - u + k]|)
//                 - min(T, |left_out[u] - right_out[right_offset - u + k]|)   (when left_out is set)
// with T = truncation
// then, when cost is set, cost[x][k] = sum of column[u][k] for u in [x, x + 2 radius].
// The rows hold gray levels 0..255: right_* in 16-bit values, stored reversed so that lanes read
// consecutive values, left_* in 32-bit words of the value twice (v | v << 16), which a vector
// takes by one broadcast load (a 16-bit broadcast from memory or a register costs a shuffle as
// well). 16-bit wrap-around arithmetic; lanes past the disparity range carry values that callers
// ignore.
struct SadStep {
    const std::uint32_t* left_in = nullptr;
    const std::uint16_t* right_in = nullptr;
    const std::uint32_t* left_out = nullptr;
    const std::uint16_t* right_out = nullptr;
    std::uint16_t* column = nullptr;
    std::uint16_t* cost = nullptr;
    int width = 0, radius = 0, stride = 0, right_offset = 0, truncation = 255;
};

// Winner selection on one cost row (cost[x * stride + k], k = d - min_d) into `out`: left
// winners as select_left_winners; when cost_before/cost_after are set, the winner's neighbours' costs at
// d - 1 and d + 1 for the sub-pixel fit (kNoNeighbourCost where d is at either end of its
// range); right winners as select_right_winners when right_d is set.
// records: 2 * width 32-bit values of scratch, which a level's fused kernel may use (the AVX-512
// one writes each pixel's results there as one record and spreads them out after the row).
struct WinnerJob {
    const std::uint16_t* cost = nullptr;
    int width = 0, stride = 0, min_disparity = 0, disparity_count = 0;
    WinnerRow out;  // where the winners go (sad.hpp)
    std::uint32_t* records = nullptr;
};

// One row step of the box sums (preprocess.hpp). Column sums are stored with `radius` entries
// of padding on each side: col_sum[radius + x] belongs to image column x. They take the
// entering row and give back the leaving one (when set); then, when sum is set, the padding
// replicates the end columns and sum[x] = col_sum[x] + ... + col_sum[x + 2 radius]. The
// squares are handled likewise when col_sum_sq is set. Exact unsigned 32-bit arithmetic.
// runs: scratch of box_run_rows(radius) * (width + 2 radius) values.
struct BoxRowStep {
    const std::uint8_t* in = nullptr;
    const std::uint8_t* out = nullptr;
    std::uint32_t* col_sum = nullptr;
    std::uint32_t* col_sum_sq = nullptr;
    int width = 0, radius = 0;
    std::uint32_t* sum = nullptr;
    std::uint32_t* sum_sq = nullptr;
    std::uint32_t* runs = nullptr;
};
// Rows of BoxRowStep::runs scratch for a radius: the doubling runs 2, 4, ... <= window.
constexpr int box_run_rows(int radius) {
    int rows = 0;
    for (int length = 2; length <= 2 * radius + 1; length *= 2) ++rows;
    return rows;
}

// One row of preprocessing from its window sums (see preprocess.hpp):
//   normalised = clamp(src - round_half_up(sum / area) + 128, 0, 255)
//   texture_ok = area * sum_sq - sum^2 >= min_scaled   (when texture_ok is set)
struct PreprocessRow {
    const std::uint8_t* src = nullptr;
    const std::uint32_t* sum = nullptr;
    const std::uint32_t* sum_sq = nullptr;
    int width = 0, area = 0;
    double min_scaled = 0;
    std::uint8_t* normalised = nullptr;
    std::uint8_t* texture_ok = nullptr;
};

// One row of the 3x3 median (borders replicated) from the rows above, at and below.
// scratch: 3 * width values.
struct Median3Row {
    const std::int16_t* above = nullptr;
    const std::int16_t* row = nullptr;
    const std::int16_t* below = nullptr;
    int width = 0;
    std::int16_t* out = nullptr;
    std::int16_t* scratch = nullptr;
};

// Median of n (odd, <= 15) taps for every x: out[x] = median of sources[i][x], i < n. A
// vertical median passes n row pointers; a horizontal one n shifted pointers into a padded row.
// With out_next set, sources holds n + 1 taps and out_next[x] = median of sources[1..n][x]
// too; with out_third as well (n >= 5), n + 2 taps and out_third[x] = median of
// sources[2..n + 1][x]: consecutive windows share their taps but one, or but two, sorted once.
struct MedianTaps {
    static constexpr int kMaxTaps = 15;
    const std::int16_t* sources[kMaxTaps + 2] = {};
    int taps = 0;
    int width = 0;
    std::int16_t* out = nullptr;
    std::int16_t* out_next = nullptr;
    std::int16_t* out_third = nullptr;
};

// One row of the semi-dense map: accepted pixels (reason 0) get 4 d + the sub-pixel offset from
// the costs before / at / after the winner (0 when refine is off or a neighbour is
// kNoNeighbourCost) in quarter pixels, and that / 4 in px; the others -1 and +inf.
struct SemiDenseRow {
    const std::int16_t* disparity = nullptr;
    const std::uint16_t* cost_before = nullptr;
    const std::uint16_t* cost_at = nullptr;
    const std::uint16_t* cost_after = nullptr;
    const std::uint8_t* reason = nullptr;
    bool refine = true;
    int width = 0;
    std::int16_t* quarters = nullptr;
    float* pixels = nullptr;
};

// The checks of one row that look at each pixel alone (validate.hpp): reason[x] = border where
// disparity is -1, else texture where texture_ok (if set) is 0, else left_right where the right
// view's winner right_d[x - d] (if set) is -1 or more than `tolerance` px from d, else none. The
// accepted x are written to `accepted` in order, and their right pixels x - d to accepted_xr;
// returns their count. Every disparity is <= x and <= max_disparity (a level may read right_d
// in a window of that reach). right_d must be readable one entry past width; accepted and
// accepted_xr need width + 16 entries.
struct OwnChecksRow {
    const std::int16_t* disparity = nullptr;
    const std::uint8_t* texture_ok = nullptr;
    const std::int16_t* right_d = nullptr;
    int tolerance = 0;
    int max_disparity = 0x7FFF;
    int width = 0;
    std::uint8_t* reason = nullptr;
    std::int32_t* accepted = nullptr;
    std::int32_t* accepted_xr = nullptr;
};

inline constexpr int kLaneLayoutMaxCount = 128;

// A level's table of kernels, one per kernels_<level>.cpp, filled by name (designated
// initialisers, which C++20 takes only in this order: a field moved here fails to compile there,
// it cannot end up holding another's kernel); what a level leaves out is null or 0, which only
// the optional kernels and counts may be. test_simd_equivalence checks each table.
struct Kernels {
    SimdLevel level;
    // The row step of the planes, then (when winners is set) the winners of the row it completes.
    void (*match_row)(const PlaneStep&, const PlaneWinners* winners) = nullptr;
    void (*plane_winners)(const PlaneWinners&) = nullptr;  // the winners alone, of planes already stepped
    // Ranges of up to this many disparities take the disparity-lane layout (0: none):
    int lane_layout_max_count = 0;
    // The disparity-lane kernels (null where lane_layout_max_count is 0; the scalar level has the
    // winners, as the reference): the SAD step, the winners of a stored cost row, and both in one
    // pass (false, and nothing done, where the level has no such kernel for the stride).
    void (*sad_step)(const SadStep&) = nullptr;
    void (*winners)(const WinnerJob&) = nullptr;
    bool (*sad_step_winners)(const SadStep&, const WinnerJob&) = nullptr;
    void (*box_row_step)(const BoxRowStep&) = nullptr;
    void (*preprocess_row)(const PreprocessRow&) = nullptr;
    void (*median3_row)(const Median3Row&) = nullptr;
    void (*median_taps)(const MedianTaps&) = nullptr;
    void (*semi_dense_row)(const SemiDenseRow&) = nullptr;
    // px = quarters / 4 for a row of quarter-pixel disparities, +inf where -1.
    void (*quarters_to_pixels)(const std::int16_t* quarters, int width, float* pixels) = nullptr;
    int (*own_checks_row)(const OwnChecksRow&) = nullptr;
    // Ranges of up to this many disparities, where byte_costs_fit, take the byte planes (0: the
    // level has none), by this kernel: the row step and (when winners is set) the row's winners.
    int byte_plane_max_count = 0;
    void (*match_row_bytes)(const BytePlaneStep&, const BytePlaneWinners* winners) = nullptr;
};

// The kernels of a level (best resolved to the widest supported). The caller checks support.
const Kernels& kernels_for(SimdLevel level);

const Kernels& scalar_kernels();
const Kernels& sse2_kernels();
const Kernels& avx2_kernels();
const Kernels& avx512_kernels();

}  // namespace videt::stereo::kernels
