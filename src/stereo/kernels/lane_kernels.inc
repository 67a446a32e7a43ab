// SAD and winner-selection kernels of the disparity-lane layout written over a small set of
// vector operations (`Ops`), instantiated by kernels_avx512.cpp (the level that keeps this
// layout). Disparities run across the 16-bit lanes (L lanes per vector); all arithmetic is
// integer, so the results are exactly the scalar reference's.
#include <algorithm>
#include <bit>
#include <cstdint>

#include "videt/stereo/subpixel.hpp"

namespace {

using videt::stereo::kernels::SadStep;
using videt::stereo::kernels::WinnerJob;

// Adds the entering row's |L - R| to padded column u's sums and takes the leaving row's out;
// returns nothing, the column is updated in memory (it is read again 2r + 1 columns later).
// (Vector stores may alias anything, so the caller passes the row pointers, not the job.)
// left_in / left_out: the left pixel's value twice in 32 bits (kernels.hpp, SadStep), read once
// before any store.
// cap: the truncation T in every lane (kernels.hpp, SadStep).
template <class Ops, int Chunks>
[[gnu::always_inline]] inline void update_column(const std::uint32_t* left_in, const std::uint32_t* left_out, int chunks,
                                                 std::uint16_t* col, const std::uint16_t* r_in,
                                                 const std::uint16_t* r_out, typename Ops::V16 cap, typename Ops::V16* out) {
    using V = typename Ops::V16;
    constexpr int L = Ops::lanes;
    const V l_in = Ops::broadcast_pair(left_in);
    const V l_out = r_out ? Ops::broadcast_pair(left_out) : l_in;
    for (int c = 0; c < chunks; ++c) {
        V v = Ops::add(Ops::load(col + c * L), Ops::min(cap, Ops::absdiff(l_in, Ops::load(r_in + c * L))));
        if (r_out) v = Ops::sub(v, Ops::min(cap, Ops::absdiff(l_out, Ops::load(r_out + c * L))));
        Ops::store(col + c * L, v);
        if (Chunks) out[c] = v;
    }
}

// One SAD row step (kernels.hpp) that stores the cost row, for `Chunks` vectors per column
// (0: any number).
template <class Ops, int Chunks>
VIDET_MCA_NOINLINE void sad_step_n(const SadStep& s) {
    using V = typename Ops::V16;
    constexpr int L = Ops::lanes;
    const int chunks = Chunks > 0 ? Chunks : s.stride / L;
    const int columns = s.width + 2 * s.radius;
    const int span = 2 * s.radius;  // cost(x) sums columns x .. x + span
    const std::size_t stride = static_cast<std::size_t>(s.stride);
    const std::uint16_t* const r_in0 = s.right_in + s.right_offset;
    const std::uint16_t* const r_out0 = s.right_out ? s.right_out + s.right_offset : nullptr;
    const V cap = Ops::set1(static_cast<std::uint16_t>(s.truncation));
    auto update = [&](int u) {
        update_column<Ops, 0>(s.left_in + u, r_out0 ? s.left_out + u : nullptr, chunks, s.column + u * stride, r_in0 - u,
                              r_out0 ? r_out0 - u : nullptr, cap, nullptr);
    };
    if (!s.cost || columns <= span) {
        for (int u = 0; u < columns; ++u) update(u);
        return;
    }
    // Pixel 0's window whole; each later pixel's by the running sum.
    for (int u = 0; u <= span; ++u) update(u);
    for (int c = 0; c < chunks; ++c) {
        V acc = Ops::load(s.column + c * L);
        for (int i = 1; i <= span; ++i) acc = Ops::add(acc, Ops::load(s.column + i * stride + c * L));
        Ops::store(s.cost + c * L, acc);
    }
    for (int u = span + 1; u < columns; ++u) {  // mca: match loop
        update(u);
        const std::uint16_t* col = s.column + u * stride;
        std::uint16_t* cur = s.cost + (u - span) * stride;
        const std::uint16_t* prev = cur - stride;
        const std::uint16_t* leaving = col - (span + 1) * stride;
        for (int c = 0; c < chunks; ++c)
            Ops::store(cur + c * L, Ops::sub(Ops::add(Ops::load(prev + c * L), Ops::load(col + c * L)),
                                             Ops::load(leaving + c * L)));
    }
}

template <class Ops>
void sad_step_simd(const SadStep& s) {
    switch (s.stride / Ops::lanes) {
        case 1: return sad_step_n<Ops, 1>(s);
        case 2: return sad_step_n<Ops, 2>(s);
        case 4: return sad_step_n<Ops, 4>(s);
        default: return sad_step_n<Ops, 0>(s);
    }
}

// Winner selection, pixel by pixel in x order, on `Chunks` vectors of costs per pixel, all state in
// registers. source(x, raw) supplies pixel x's raw costs (from a stored cost row, or straight from
// the running SAD sum). Sub / Right: the job has the sub-pixel neighbours' rows / the right
// winners' row (a version for each, so that the loop over a row tests neither). Left winner: the
// smallest lane of minimum cost over lanes [0, last], last = min(count - 1, x - min_d), with its
// quarter-pixel offset. Right winners: the rolling
// state keeps, in lane k, the best cost so far of right pixel xr = x - min_d - k and its lane;
// each new pixel shifts it up one lane and takes the pixel's costs; right pixel xr is final once
// lane count - 1 has held it.
template <class Ops, int Chunks, bool Sub, bool Right, class Source>
void winners_row(const WinnerJob& job, Source&& source) {
    using V = typename Ops::V16;
    constexpr int L = Ops::lanes;
    // Job fields in locals: stores through the output pointers may not alias them.
    const int width = job.width, min_d = job.min_disparity, count = job.disparity_count;
    std::int16_t* const left_d = job.out.left_d;
    std::uint16_t* const left_cost = job.out.left_cost;
    std::uint16_t* const cost_before = job.out.cost_before;
    std::uint16_t* const cost_after = job.out.cost_after;
    std::int16_t* const right_d = job.out.right_d;
    const V ones = Ops::set1(0xFFFF);
    const V last_lane = Ops::set1(static_cast<std::uint16_t>(count - 1));
    V best[Chunks], best_k[Chunks], idx[Chunks];
    typename Ops::M padding[Chunks];
    for (int c = 0; c < Chunks; ++c) {
        best[c] = best_k[c] = ones;
        idx[c] = Ops::iota(c * L);
        padding[c] = Ops::gt_i16(idx[c], last_lane);  // lanes past the disparity range
    }
    alignas(64) std::uint16_t lanes[Chunks * L];
    auto emit_right = [&](int xr, std::uint16_t k) {
        right_d[xr] = static_cast<std::int16_t>(k == 0xFFFF ? -1 : min_d + k);
    };
    // One loop over the row (measured: a second, branch-free loop for the pixels whose lanes all
    // have a right pixel made AVX2's match 10-20% slower on Zen 5; the cause was not found).
    for (int x = 0; x < width; ++x) {  // mca: match loop
        V raw[Chunks], v[Chunks];
        source(x, raw);
        for (int c = 0; c < Chunks; ++c) v[c] = Ops::or_mask(raw[c], padding[c]);
        const int last = std::min(count - 1, x - min_d);
        int k = -1;
        if (last == count - 1) {  // the usual case: every lane in range
            V m = v[0];
            for (int c = 1; c < Chunks; ++c) m = Ops::min(m, v[c]);
            const std::uint16_t mn = Ops::hmin(m);
            const V target = Ops::set1(mn);
            k = 1 << 30;
            for (int c = Chunks - 1; c >= 0; --c) {  // branch-free: the lowest chunk holding the minimum
                const int lane = Ops::first_equal(v[c], target);
                k = lane >= 0 ? c * L + lane : k;
            }
            left_d[x] = static_cast<std::int16_t>(min_d + k);
            left_cost[x] = mn;
        } else if (last < 0) {
            left_d[x] = -1;
            left_cost[x] = 0xFFFF;
        } else {  // near the left border: lanes past `last` have no right pixel
            const V limit = Ops::set1(static_cast<std::uint16_t>(last));
            V w[Chunks];
            V m = ones;
            for (int c = 0; c < Chunks; ++c) m = Ops::min(m, w[c] = Ops::or_mask(v[c], Ops::gt_i16(idx[c], limit)));
            const std::uint16_t mn = Ops::hmin(m);
            const V target = Ops::set1(mn);
            k = 1 << 30;
            for (int c = Chunks - 1; c >= 0; --c) {
                const int lane = Ops::first_equal(w[c], target);
                k = lane >= 0 ? c * L + lane : k;
            }
            left_d[x] = static_cast<std::int16_t>(min_d + k);
            left_cost[x] = mn;
        }
        if constexpr (Sub) {  // the neighbours' costs; the fit itself runs vectorised over the row later
            for (int c = 0; c < Chunks; ++c) Ops::store(lanes + c * L, raw[c]);
            const bool inside = k > 0 && k < last;
            const int at = std::clamp(k, 1, Chunks * L - 2);
            cost_before[x] = inside ? lanes[at - 1] : videt::stereo::kNoNeighbourCost;
            cost_after[x] = inside ? lanes[at + 1] : videt::stereo::kNoNeighbourCost;
        }
        if constexpr (!Right) continue;
        V carry_best = ones, carry_k = ones;
        for (int c = 0; c < Chunks; ++c) {
            const V shifted = Ops::shift_up(best[c], carry_best);
            const V shifted_k = Ops::shift_up(best_k[c], carry_k);
            carry_best = best[c];
            carry_k = best_k[c];
            best[c] = Ops::min(v[c], shifted);
            best_k[c] = Ops::select_where_changed(best[c], shifted, idx[c], shifted_k);
        }
        const int xr = x - min_d - (count - 1);
        if (xr >= 0) {
            Ops::store(lanes, best_k[(count - 1) / L]);
            emit_right(xr, lanes[(count - 1) % L]);
        }
    }
    if constexpr (!Right) return;
    // The right pixels still in flight, then those with no candidate at all.
    for (int c = 0; c < Chunks; ++c) Ops::store(lanes + c * L, best_k[c]);
    for (int k = 0; k < count - 1; ++k) {
        const int xr = width - 1 - min_d - k;
        if (xr >= 0) emit_right(xr, lanes[k]);
    }
    for (int xr = std::max(0, width - min_d); xr < width; ++xr) right_d[xr] = -1;
}

// f.template operator()<Sub, Right>() for the outputs the job asks for: Sub, the sub-pixel
// neighbours' costs; Right, the right winners (every level's winner kernels have a version each).
template <class F>
void with_outputs(const WinnerJob& j, F&& f) {
    const bool sub = j.out.cost_before != nullptr, right = j.out.right_d != nullptr;
    if (sub && right) f.template operator()<true, true>();
    else if (sub) f.template operator()<true, false>();
    else if (right) f.template operator()<false, true>();
    else f.template operator()<false, false>();
}

template <class Ops, int Chunks, bool Sub, bool Right>
VIDET_MCA_NOINLINE void winners_simd_n(const WinnerJob& j) {
    constexpr int L = Ops::lanes;
    const std::uint16_t* cost = j.cost;
    const std::size_t stride = static_cast<std::size_t>(j.stride);
    winners_row<Ops, Chunks, Sub, Right>(j, [&](int x, typename Ops::V16* raw) {
        for (int c = 0; c < Chunks; ++c) raw[c] = Ops::load(cost + x * stride + c * L);
    });
}
template <class Ops, int Chunks>
void winners_simd_for(const WinnerJob& j) {
    with_outputs(j, [&]<bool Sub, bool Right>() { winners_simd_n<Ops, Chunks, Sub, Right>(j); });
}

// Rolling state for up to 8 vectors in registers (spilled to the stack beyond what the
// level has); larger disparity ranges use the scalar reference.
template <class Ops>
void winners_simd(const WinnerJob& j) {
    switch (j.stride / Ops::lanes) {
        case 1: return winners_simd_for<Ops, 1>(j);
        case 2: return winners_simd_for<Ops, 2>(j);
        case 3: return winners_simd_for<Ops, 3>(j);
        case 4: return winners_simd_for<Ops, 4>(j);
        case 6: return winners_simd_for<Ops, 6>(j);
        case 8: return winners_simd_for<Ops, 8>(j);
        default: return videt::stereo::kernels::scalar_kernels().winners(j);
    }
}

// The SAD row step and the winner selection in one pass: each pixel's costs stay in registers
// from the running sum to the winner, and the cost row is never stored. (Tried and slower on
// the development machine: 256-bit running sums feeding 512-bit winners.)
template <class Ops, int Chunks, bool Sub, bool Right>
VIDET_MCA_NOINLINE void sad_step_winners_n(const SadStep& s, const WinnerJob& j) {
    using V = typename Ops::V16;
    constexpr int L = Ops::lanes;
    const int span = 2 * s.radius;
    const std::size_t stride = static_cast<std::size_t>(s.stride);
    std::uint16_t* const column = s.column;
    const std::uint16_t* const r_in0 = s.right_in + s.right_offset;
    const std::uint16_t* const r_out0 = s.right_out ? s.right_out + s.right_offset : nullptr;
    const std::uint32_t* const left_in = s.left_in;
    const std::uint32_t* const left_out = s.left_out;
    V fresh[Chunks], cost[Chunks];
    const V cap = Ops::set1(static_cast<std::uint16_t>(s.truncation));
    auto update = [&](int u) {  // column u to this row; its new sums in `fresh`
        update_column<Ops, Chunks>(left_in + u, r_out0 ? left_out + u : nullptr, Chunks, column + u * stride, r_in0 - u,
                                   r_out0 ? r_out0 - u : nullptr, cap, fresh);
    };
    // Pixel 0's window whole; each later pixel's by the running sum.
    for (int u = 0; u <= span; ++u) update(u);
    for (int c = 0; c < Chunks; ++c) {
        V acc = Ops::load(column + c * L);
        for (int i = 1; i <= span; ++i) acc = Ops::add(acc, Ops::load(column + i * stride + c * L));
        cost[c] = acc;
    }
    winners_row<Ops, Chunks, Sub, Right>(j, [&](int x, V* raw) {
        if (x > 0) {
            update(x + span);
            const std::uint16_t* leaving = column + (x - 1) * stride;
            for (int c = 0; c < Chunks; ++c) cost[c] = Ops::sub(Ops::add(cost[c], fresh[c]), Ops::load(leaving + c * L));
        }
        for (int c = 0; c < Chunks; ++c) raw[c] = cost[c];
    });
}
template <class Ops, int Chunks>
void sad_step_winners_for(const SadStep& s, const WinnerJob& j) {
    with_outputs(j, [&]<bool Sub, bool Right>() { sad_step_winners_n<Ops, Chunks, Sub, Right>(s, j); });
}

template <class Ops>
bool sad_step_winners_simd(const SadStep& s, const WinnerJob& j) {
    switch (s.stride / Ops::lanes) {
        case 1: return sad_step_winners_for<Ops, 1>(s, j), true;
        case 2: return sad_step_winners_for<Ops, 2>(s, j), true;
        case 3: return sad_step_winners_for<Ops, 3>(s, j), true;
        case 4: return sad_step_winners_for<Ops, 4>(s, j), true;
        default: return false;  // the caller stores the cost row and runs winners()
    }
}

}  // namespace
