// SAD and winner-selection kernels written once over a small set of vector operations (`Ops`),
// instantiated by kernels_sse2.cpp, kernels_avx2.cpp and kernels_avx512.cpp. Disparities run
// across the 16-bit lanes (L lanes per vector); all arithmetic is integer, so each level gives
// exactly the scalar reference's results.
#include <bit>
#include <cstdint>

namespace {

using videt::stereo::kernels::SadStep;
using videt::stereo::kernels::WinnerJob;

template <class Ops>
void sad_step_simd(const SadStep& s) {
    using V = typename Ops::V16;
    constexpr int L = Ops::lanes;
    const int chunks = s.stride / L;
    const int columns = s.width + 2 * s.radius;
    const int span = 2 * s.radius;  // cost(x) sums columns x .. x + span
    const std::size_t stride = static_cast<std::size_t>(s.stride);
    for (int u = 0; u < columns; ++u) {
        std::uint16_t* col = s.column + u * stride;
        const std::uint8_t* r_in = s.right_in + s.right_offset - u;
        const auto l_in = Ops::broadcast8(s.left_in[u]);
        if (s.left_out) {
            const std::uint8_t* r_out = s.right_out + s.right_offset - u;
            const auto l_out = Ops::broadcast8(s.left_out[u]);
            for (int c = 0; c < chunks; ++c) {
                V v = Ops::load(col + c * L);
                v = Ops::add(v, Ops::absdiff_widen(l_in, r_in + c * L));
                v = Ops::sub(v, Ops::absdiff_widen(l_out, r_out + c * L));
                Ops::store(col + c * L, v);
            }
        } else {
            for (int c = 0; c < chunks; ++c)
                Ops::store(col + c * L, Ops::add(Ops::load(col + c * L), Ops::absdiff_widen(l_in, r_in + c * L)));
        }
        if (!s.cost || u < span) continue;
        const int x = u - span;
        std::uint16_t* cur = s.cost + x * stride;
        if (x == 0) {
            for (int c = 0; c < chunks; ++c) {
                V acc = Ops::load(s.column + c * L);
                for (int i = 1; i <= span; ++i) acc = Ops::add(acc, Ops::load(s.column + i * stride + c * L));
                Ops::store(cur + c * L, acc);
            }
        } else {
            const std::uint16_t* prev = cur - stride;
            const std::uint16_t* leaving = s.column + (x - 1) * stride;
            for (int c = 0; c < chunks; ++c)
                Ops::store(cur + c * L, Ops::sub(Ops::add(Ops::load(prev + c * L), Ops::load(col + c * L)),
                                                 Ops::load(leaving + c * L)));
        }
    }
}

// Winner selection for a cost row of `Chunks` vectors per pixel (0: any number, the rolling
// state held in scratch memory; 1..4: held in registers). The rolling right-view state keeps, in
// lane k, the best cost so far of right pixel xr = x - min_d - k and its lane; each new pixel
// shifts it up one lane and takes the pixel's costs.
template <class Ops, int Chunks>
void winners_simd_n(const WinnerJob& j) {
    using V = typename Ops::V16;
    constexpr int L = Ops::lanes;
    constexpr int kRegs = Chunks > 0 ? Chunks : 1;
    const int chunks = Chunks > 0 ? Chunks : j.stride / L;
    const std::size_t stride = static_cast<std::size_t>(j.stride);
    const int count = j.disparity_count;
    const V ones = Ops::set1(0xFFFF);
    const V last_lane = Ops::set1(static_cast<std::uint16_t>(count - 1));
    std::uint16_t* best_mem = j.scratch;
    std::uint16_t* best_k_mem = j.scratch + stride;
    V best[kRegs], best_k[kRegs], idx[kRegs], v[kRegs];
    typename Ops::M padding[kRegs];
    for (int c = 0; c < kRegs; ++c) {
        best[c] = best_k[c] = v[c] = ones;
        idx[c] = Ops::iota(c * L);
        padding[c] = Ops::gt_i16(idx[c], last_lane);  // lanes past the disparity range
    }
    for (int c = 0; c < chunks; ++c) {
        Ops::store(best_mem + c * L, ones);
        Ops::store(best_k_mem + c * L, ones);
    }
    // The costs of pixel x's chunk c, lanes past the range set to 0xFFFF.
    auto costs = [&](const std::uint16_t* cx, int c) {
        return Chunks ? Ops::or_mask(Ops::load(cx + c * L), padding[c])
                      : Ops::or_mask(Ops::load(cx + c * L), Ops::gt_i16(Ops::iota(c * L), last_lane));
    };
    auto emit_right = [&](int xr, std::uint16_t k) {
        j.right_d[xr] = static_cast<std::int16_t>(k == 0xFFFF ? -1 : j.min_disparity + k);
    };
    alignas(64) std::uint16_t lanes_out[L];
    for (int x = 0; x < j.width; ++x) {
        const std::uint16_t* cx = j.cost + x * stride;
        // Left winner over lanes [0, last]: the smallest lane of minimum cost.
        const int last = std::min(count - 1, x - j.min_disparity);
        if (last < 0) {
            j.left_d[x] = -1;
            j.left_cost[x] = 0xFFFF;
        } else if (Chunks && last == count - 1) {  // the usual case: every lane in range
            V m = v[0] = costs(cx, 0);
            for (int c = 1; c < chunks; ++c) m = Ops::min(m, v[c] = costs(cx, c));
            const std::uint16_t mn = Ops::hmin(m);
            const V target = Ops::set1(mn);
            int k = 1 << 30;
            for (int c = chunks - 1; c >= 0; --c) {  // branch-free: keep the lowest chunk holding the minimum
                const int lane = Ops::first_equal(v[c], target);
                k = lane >= 0 ? c * L + lane : k;
            }
            j.left_d[x] = static_cast<std::int16_t>(j.min_disparity + k);
            j.left_cost[x] = mn;
        } else {
            const V limit = Ops::set1(static_cast<std::uint16_t>(last));
            const int used = last / L + 1;
            V m = ones;
            for (int c = 0; c < used; ++c)
                m = Ops::min(m, Ops::or_mask(Ops::load(cx + c * L), Ops::gt_i16(Ops::iota(c * L), limit)));
            const std::uint16_t mn = Ops::hmin(m);
            const V target = Ops::set1(mn);
            int k = -1;
            for (int c = 0; c < used && k < 0; ++c) {
                const V w = Ops::or_mask(Ops::load(cx + c * L), Ops::gt_i16(Ops::iota(c * L), limit));
                const int lane = Ops::first_equal(w, target);
                if (lane >= 0) k = c * L + lane;
            }
            j.left_d[x] = static_cast<std::int16_t>(j.min_disparity + k);
            j.left_cost[x] = mn;
            if (Chunks)
                for (int c = 0; c < chunks; ++c) v[c] = costs(cx, c);
        }
        if (!j.right_d) continue;
        V carry_best = ones, carry_k = ones;
        for (int c = 0; c < chunks; ++c) {
            const V b = Chunks ? best[c] : Ops::load(best_mem + c * L);
            const V bk = Chunks ? best_k[c] : Ops::load(best_k_mem + c * L);
            const V shifted = Ops::shift_up(b, carry_best);
            V nk = Ops::shift_up(bk, carry_k);
            carry_best = b;
            carry_k = bk;
            const V w = Chunks ? v[c] : costs(cx, c);
            const V nb = Ops::min(w, shifted);
            nk = Ops::select_where_changed(nb, shifted, Chunks ? idx[c] : Ops::iota(c * L), nk);
            if (Chunks) {
                best[c] = nb;
                best_k[c] = nk;
            } else {
                Ops::store(best_mem + c * L, nb);
                Ops::store(best_k_mem + c * L, nk);
            }
        }
        const int xr = x - j.min_disparity - (count - 1);
        if (xr >= 0) {
            if (Chunks) {
                Ops::store(lanes_out, best_k[(count - 1) / L]);
                emit_right(xr, lanes_out[(count - 1) % L]);
            } else {
                emit_right(xr, best_k_mem[count - 1]);
            }
        }
    }
    if (!j.right_d) return;
    if (Chunks)
        for (int c = 0; c < chunks; ++c) Ops::store(best_k_mem + c * L, best_k[c]);
    for (int k = 0; k < count - 1; ++k) {
        const int xr = j.width - 1 - j.min_disparity - k;
        if (xr >= 0) emit_right(xr, best_k_mem[k]);
    }
    for (int xr = std::max(0, j.width - j.min_disparity); xr < j.width; ++xr) j.right_d[xr] = -1;
}

template <class Ops>
void winners_simd(const WinnerJob& j) {
    switch (j.stride / Ops::lanes) {
        case 1: return winners_simd_n<Ops, 1>(j);
        case 2: return winners_simd_n<Ops, 2>(j);
        case 3: return winners_simd_n<Ops, 3>(j);
        case 4: return winners_simd_n<Ops, 4>(j);
        default: return winners_simd_n<Ops, 0>(j);
    }
}

}  // namespace
