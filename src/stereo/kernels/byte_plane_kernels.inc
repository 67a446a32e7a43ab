// The SAD step and winner selection on disparity planes of byte costs (kernels.hpp,
// BytePlaneStep), written over a small set of byte-vector operations (`Ops`), instantiated by
// kernels_avx2.cpp and kernels_avx512.cpp. It follows plane_kernels.inc (included before it:
// store_first, disparity_of, winner_neighbours and LaneMarks come from there), with twice the
// pixels a vector: 16 to each 128-bit part, and in the step one plane to each part (two planes a
// vector with AVX2, four with AVX-512). All arithmetic is integer, so the results are exactly the
// scalar reference's.
//
// Ops: V (L byte lanes: 32 or 64), load, set1, add, sub (8-bit wrap-around), absdiff (of values
// 0..255), umin (unsigned), max (signed), xor_, improve (as plane_kernels.inc's, on signed
// bytes), the step's parts (plane_group, part_lanes, load_same, load_parts, store_parts,
// shift_in; with prebuilt_right_parts, load_whole / store_whole of a vector), the sub-pixel
// neighbours (neighbours) and the winners' widening (Wide: the 16-bit ops of the level;
// widen_low / widen_high: the low / high half of the lanes zero-extended to 16 bits).
#include <algorithm>
#include <bit>
#include <cstdint>
#include <type_traits>

namespace {

using videt::stereo::kernels::BytePlaneStep;
using videt::stereo::kernels::BytePlaneWinners;

// The largest biased byte, which no real cost (at most 252) reaches: lanes that must not win are
// raised to it.
constexpr std::int8_t kByteNone = 0x7F;
constexpr std::int8_t kByteZero = -0x80;  // cost 0, biased

// The lane masks of byte costs (LaneMarks in plane_kernels.inc).
template <int L>
inline constexpr LaneMarks<std::int8_t, L> kByteLaneMarks{kByteNone, kByteZero};

// Whether the level reads the right rows' parts from entries prebuilt once a row
// (Ops::prebuilt_right_parts; RightParts below).
template <class Ops, class = void>
struct PrebuildsRightParts : std::false_type {};
template <class Ops>
struct PrebuildsRightParts<Ops, std::void_t<decltype(Ops::prebuilt_right_parts)>> : std::bool_constant<Ops::prebuilt_right_parts> {};

// The right rows entering and leaving the window as the step's vectors take them, built in
// BytePlaneStep::right_parts at the row's start: the G parts of a vector are one row G values
// apart (right[v], right[v - 1], ... of planes k, k + 1, ...), and since k steps by G and the
// columns by P (a multiple of G), the step reads them only at the v of one residue modulo G. An
// entry (G P bytes) holds those parts for one such v, so that a vector's right values are one
// load where they took G loads and G - 1 inserts; each entry is read by P / G groups of planes.
struct RightParts {
    const std::uint8_t* in = nullptr;
    const std::uint8_t* out = nullptr;
    int first = 0;  // the v of entry 0
};
template <class Ops>
RightParts right_parts(const BytePlaneStep& s) {
    constexpr int G = Ops::plane_group, P = Ops::part_lanes;
    const int lead = P - 2 * s.radius, count = s.disparity_count;
    const int residue = ((count - 1 - lead) % G + G) % G;
    RightParts parts;
    parts.first = -lead + ((residue + lead) % G + G) % G;  // the first v >= -lead of that residue
    const int entries = (s.width + P + count - parts.first) / G + 1;
    std::uint8_t* const in = s.right_parts;
    std::uint8_t* const out = s.right_parts + videt::stereo::kernels::byte_right_parts_values(s.width, count) / 2;
    auto build = [&](const std::uint8_t* row, std::uint8_t* entry) {
        for (int j = 0; j < entries; ++j, entry += G * P) {
            const std::uint8_t* part[G];
            for (int g = 0; g < G; ++g) part[g] = row + parts.first + j * G - g;
            Ops::store_whole(entry, Ops::load_parts(part, 0));
        }
    };
    build(s.right_in, in);
    parts.in = in;
    if (s.right_out) {
        build(s.right_out, out);
        parts.out = out;
    }
    return parts;
}

// The row step of every plane over the pixels [x0, x0 + n) of a chunk (n a multiple of P but at
// the row's end), window 2R + 1, with (Out) or without a leaving row. G planes to a vector, one
// to each part of P = 16 pixels, as plane_step_groups does with 16-bit lanes; the window sums
// trail: the runs of 2, 4 and 8 columns ending at each column of a vector are summed from it and
// the vector before (one in-lane align each), and the window ending at padded column c is pixel
// c - 2R's. The columns are read from 2R - P before the chunk (`lead` columns that no stored
// window reaches; the rows' margin holds them at the row's start), so that each vector after the
// first finishes the P pixels of a whole vector of the planes. A chunk starts on its own, exactly.
// A last group of fewer planes steps the spare planes past the last (byte_plane_values) in its
// other parts.
template <class Ops, int R, bool Out>
VIDET_MCA_NOINLINE void byte_plane_step(const BytePlaneStep& s, const RightParts& parts, int x0, int n) {
    using V = typename Ops::V;
    constexpr int G = Ops::plane_group, P = Ops::part_lanes;
    constexpr int span = 2 * R, lead = P - span, window = span + 1;
    static_assert(span < P, "a window reaches one part back");
    constexpr int top = static_cast<int>(std::bit_floor(static_cast<unsigned>(window)));  // 2, 4 or 8
    // Where the window's other runs end, before the column of the top run: 4, 2 and 1 columns.
    constexpr int after4 = top;
    constexpr int after2 = after4 + (top > 4 && (window & 4) ? 4 : 0);
    constexpr int after1 = after2 + (top > 2 && (window & 2) ? 2 : 0);
    static_assert(after1 == span);
    constexpr bool prebuilt = PrebuildsRightParts<Ops>::value;
    const int count = s.disparity_count;
    const V cap = Ops::set1(static_cast<std::int8_t>(s.truncation));
    const std::uint8_t* const left_in = s.left_in + x0 - lead;
    const std::uint8_t* const left_out = Out ? s.left_out + x0 - lead : nullptr;
    const int last = (n + P - 1) / P * P;
    for (int k = 0; k < count; k += G) {
        const std::uint8_t* right_in[G];
        const std::uint8_t* right_out[G];
        std::uint8_t* plane[G];
        for (int g = 0; g < G; ++g) {
            const int kg = k + g;  // count and beyond: the spare planes
            right_in[g] = s.right_in + x0 - lead + (count - 1 - kg);
            right_out[g] = Out ? s.right_out + x0 - lead + (count - 1 - kg) : nullptr;
            plane[g] = s.planes + static_cast<std::size_t>(kg) * s.plane_stride + x0 - P;  // the vector at u: pixels u - P
        }
        // The group's entries (RightParts): the one of its right rows' v at u = 0; u / G entries
        // further at u.
        const std::size_t entry = prebuilt ? static_cast<std::size_t>((x0 - lead + (count - 1 - k) - parts.first) / G) * G * P : 0;
        auto right = [&](const std::uint8_t* const (&rows)[G], const std::uint8_t* entries, int u) {
            if constexpr (prebuilt) return Ops::load_whole(entries + entry + static_cast<std::size_t>(u) * P);
            else return Ops::load_parts(rows, u);
        };
        auto delta = [&](int u) {  // the truncated column differences of columns u .. u + P - 1 of each plane
            V d = Ops::umin(cap, Ops::absdiff(Ops::load_same(left_in + u), right(right_in, parts.in, u)));
            if constexpr (Out) d = Ops::sub(d, Ops::umin(cap, Ops::absdiff(Ops::load_same(left_out + u), right(right_out, parts.out, u))));
            return d;
        };
        // The vector of columns u from the previous vector's differences and runs of 2 and 4,
        // which it replaces; the pixels u - P .. u - 1 stepped.
        auto step = [&](int u, const V& d, const V& s2, const V& s4, V& d_new, V& s2_new, V& s4_new) {
            d_new = delta(u);
            s2_new = Ops::add(d_new, Ops::template shift_in<P - 1>(d, d_new));
            if constexpr (top >= 4) s4_new = Ops::add(s2_new, Ops::template shift_in<P - 2>(s2, s2_new));
            V sum;
            if constexpr (top == 8) sum = Ops::add(s4_new, Ops::template shift_in<P - 4>(s4, s4_new));
            else if constexpr (top == 4) sum = s4_new;
            else sum = s2_new;
            if constexpr (top > 4 && (window & 4)) sum = Ops::add(sum, Ops::template shift_in<P - after4>(s4, s4_new));
            if constexpr (top > 2 && (window & 2)) sum = Ops::add(sum, Ops::template shift_in<P - after2>(s2, s2_new));
            sum = Ops::add(sum, Ops::template shift_in<P - after1>(d, d_new));
            Ops::store_parts(plane, u, Ops::add(Ops::load_parts(plane, u), sum));
        };
        // The first vector's runs from it alone: the lanes they leave out lie before every
        // window the later vectors finish.
        const V zero = Ops::set1(0);
        V d = delta(0);
        V s2 = Ops::add(d, Ops::template shift_in<P - 1>(zero, d));
        V s4 = top >= 4 ? Ops::add(s2, Ops::template shift_in<P - 2>(zero, s2)) : zero;
        int u = P;
        for (; u + P <= last; u += 2 * P) {  // mca: match loop
            V d1, s2_1, s4_1;
            step(u, d, s2, s4, d1, s2_1, s4_1);
            step(u + P, d1, s2_1, s4_1, d, s2, s4);
        }
        if (u <= last) {
            V d1, s2_1, s4_1;
            step(u, d, s2, s4, d1, s2_1, s4_1);
        }
    }
}

template <class Ops>
void byte_plane_step_range(const BytePlaneStep& s, const RightParts& parts, int x0, int n) {
    auto run = [&]<int R>() {
        if (s.left_out) byte_plane_step<Ops, R, true>(s, parts, x0, n); else byte_plane_step<Ops, R, false>(s, parts, x0, n);
    };
    switch (s.radius) {  // byte costs fit windows up to 15 (T = 1)
        case 1: return run.template operator()<1>();
        case 2: return run.template operator()<2>();
        case 3: return run.template operator()<3>();
        case 4: return run.template operator()<4>();
        case 5: return run.template operator()<5>();
        case 6: return run.template operator()<6>();
        default: return run.template operator()<7>();
    }
}

// The winners of B vectors of pixels (best_k1: plane + 1, 0 where none) as 16-bit rows from x:
// d = min_d + k or -1, and (with cost) the unbiased cost, 0xFFFF where none.
template <class Ops, int B>
VIDET_MCA_INLINE void store_byte_winners(const typename Ops::V (&best)[B], const typename Ops::V (&best_k1)[B], int x0,
                                         int width, int min_d, std::int16_t* d_out, std::uint16_t* cost_out) {
    using W = typename Ops::Wide;
    constexpr int L = Ops::lanes, H = L / 2;
    const typename W::V min_d_less_1 = W::set1(static_cast<std::int16_t>(min_d - 1));
    const typename W::V zero = W::set1(0);
    const typename Ops::V bias = Ops::set1(kByteZero);
    for (int b = 0; b < B; ++b) {
        const int x = x0 + b * L, n = std::min(L, width - x);
        if (n <= 0) break;
        const typename W::V k1[2] = {Ops::widen_low(best_k1[b]), Ops::widen_high(best_k1[b])};
        typename W::V cost[2];
        if (cost_out) {
            const typename Ops::V unbiased = Ops::xor_(best[b], bias);
            cost[0] = W::or_(Ops::widen_low(unbiased), W::eq(k1[0], zero));
            cost[1] = W::or_(Ops::widen_high(unbiased), W::eq(k1[1], zero));
        }
        for (int h = 0; h < 2 && h * H < n; ++h) {
            store_first<W>(d_out + x + h * H, disparity_of<W>(k1[h], min_d_less_1), n - h * H);
            if (cost_out) store_first<W>(reinterpret_cast<std::int16_t*>(cost_out) + x + h * H, cost[h], n - h * H);
        }
    }
}

// Left winners of B vectors of pixels from x0 (as left_block in plane_kernels.inc).
template <class Ops, int B, bool Border>
VIDET_MCA_INLINE void byte_left_block(const BytePlaneWinners& j, int x0) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    const int count = j.disparity_count, min_d = j.min_disparity;
    V best[B], best_k1[B];
    for (int b = 0; b < B; ++b) best[b] = Ops::set1(kByteNone), best_k1[b] = Ops::set1(0);
    const std::int8_t* plane = reinterpret_cast<const std::int8_t*>(j.planes) + x0;
    V k1 = Ops::set1(1);
    const V one = Ops::set1(1);
    for (int k = 0; k < count; ++k, plane += j.plane_stride) {  // mca: match loop
        for (int b = 0; b < B; ++b) {
            V c = Ops::load(plane + b * L);
            if constexpr (Border) {
                const int marked = std::clamp(min_d + k - (x0 + b * L), 0, L);
                c = Ops::max(c, Ops::load(kByteLaneMarks<L>.first_marked + L - marked));
            }
            Ops::improve(c, k1, best[b], best_k1[b]);
        }
        k1 = Ops::add(k1, one);
    }
    store_byte_winners<Ops, B>(best, best_k1, x0, j.width, min_d, j.out.left_d, j.out.left_cost);
}

// Right winners of B vectors of right pixels from xr0 (as right_block in plane_kernels.inc).
template <class Ops, int B, bool Border>
VIDET_MCA_INLINE void byte_right_block(const BytePlaneWinners& j, int xr0) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    const int count = j.disparity_count, min_d = j.min_disparity, width = j.width;
    V best[B], best_k1[B];
    for (int b = 0; b < B; ++b) best[b] = Ops::set1(kByteNone), best_k1[b] = Ops::set1(0);
    const std::int8_t* plane = reinterpret_cast<const std::int8_t*>(j.planes) + xr0 + min_d;
    V k1 = Ops::set1(1);
    const V one = Ops::set1(1);
    for (int k = 0; k < count; ++k, plane += j.plane_stride + 1) {  // mca: match loop
        for (int b = 0; b < B; ++b) {
            V c = Ops::load(plane + b * L);
            if constexpr (Border) {
                const int inside = std::clamp(width - (xr0 + b * L + min_d + k), 0, L);
                c = Ops::max(c, Ops::load(kByteLaneMarks<L>.last_marked + L - inside));
            }
            Ops::improve(c, k1, best[b], best_k1[b]);
        }
        k1 = Ops::add(k1, one);
    }
    store_byte_winners<Ops, B>(best, best_k1, xr0, width, min_d, j.out.right_d, nullptr);
}

// The winners of a row of byte planes as they are stepped, chunk by chunk (as RowWinners in
// plane_kernels.inc).
template <class Ops>
class ByteRowWinners {
public:
    explicit ByteRowWinners(const BytePlaneWinners& j) : j_(j) {}
    void chunk(int x0, int n) {
        const int min_d = j_.min_disparity, count = j_.disparity_count;
        for (int x = x0; x < x0 + n; x += kBlock)
            if (x < min_d + count - 1) byte_left_block<Ops, B, true>(j_, x); else byte_left_block<Ops, B, false>(j_, x);
        if (j_.out.cost_before) Ops::neighbours(j_, x0, x0 + n);
        if (j_.out.right_d)
            for (; xr0_ < right_end() && xr0_ + kBlock - 1 + min_d + count - 1 < x0 + n; xr0_ += kBlock)
                byte_right_block<Ops, B, false>(j_, xr0_);
    }
    void finish() {
        if (!j_.out.right_d) return;
        for (; xr0_ < right_end(); xr0_ += kBlock) byte_right_block<Ops, B, true>(j_, xr0_);
        for (int xr = std::max(0, right_end()); xr < j_.width; ++xr) j_.out.right_d[xr] = -1;
    }

private:
    static constexpr int B = Ops::winner_block, kBlock = B * Ops::lanes;
    int right_end() const { return j_.width - j_.min_disparity; }
    const BytePlaneWinners& j_;
    int xr0_ = 0;
};

// The row step and, when `winners` is set, the row's winners (kernels.hpp), in chunks whose
// planes take about kChunkBytes (plane_kernels.inc), a multiple of the winner block.
template <class Ops>
void match_row_bytes_simd(const BytePlaneStep& s, const BytePlaneWinners* winners) {
    constexpr int block = Ops::winner_block * Ops::lanes;
    const int width = s.width, count = s.disparity_count;
    const int chunk = std::max(1, kChunkBytes / count / block) * block;
    RightParts parts;
    if constexpr (PrebuildsRightParts<Ops>::value) parts = right_parts<Ops>(s);
    if (!winners) {
        for (int x0 = 0; x0 < width; x0 += chunk) byte_plane_step_range<Ops>(s, parts, x0, std::min(chunk, width - x0));
        return;
    }
    ByteRowWinners<Ops> row(*winners);
    for (int x0 = 0; x0 < width; x0 += chunk) {
        const int n = std::min(chunk, width - x0);
        byte_plane_step_range<Ops>(s, parts, x0, n);
        row.chunk(x0, n);
    }
    row.finish();
}

}  // namespace
