// The disparity-plane SAD step and winner selection (kernels.hpp) written once over a small set
// of vector operations (`Ops`), instantiated by kernels_sse2.cpp, kernels_avx2.cpp and
// kernels_avx512.cpp. Pixels run across the 16-bit lanes (L lanes per vector) and disparities
// across the planes, so that every operation is a plain lane-wise add, subtract, absolute value,
// min, max or compare: no shuffles, no horizontal reductions. All arithmetic is integer, so each
// level gives exactly the scalar reference's results.
//
// Ops: V (a vector of L int16 lanes), load / store (unaligned), set1, add, sub, absdiff (|a - b|
// of values 0..255), min / max (signed), improve (the winner update below), mask_table_*.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "videt/stereo/subpixel.hpp"

namespace {

using videt::stereo::kernels::PlaneStep;
using videt::stereo::kernels::PlaneWinners;

// The largest cost a lane can hold, biased: lanes that must not win are raised to it (real
// costs are below 0xFFFF, so it never wins a strict comparison).
constexpr std::int16_t kBiasedNone = 0x7FFF;
constexpr std::int16_t kBiasedZero = -0x8000;

// Lane masks as values to take the max with, for L lanes of biased costs of type T: lanes marked
// get `none`, the others `zero` (the max leaves them unchanged). load(first_marked + L - n) marks
// lanes < n; load(last_marked + L - n) marks lanes >= n. kLaneMarks: the 16-bit planes'.
template <class T, int L>
struct LaneMarks {
    T first_marked[2 * L];
    T last_marked[2 * L];
    constexpr LaneMarks(T none, T zero) : first_marked(), last_marked() {
        for (int i = 0; i < 2 * L; ++i) {
            first_marked[i] = i < L ? none : zero;
            last_marked[i] = i < L ? zero : none;
        }
    }
};
template <int L>
inline constexpr LaneMarks<std::int16_t, L> kLaneMarks{kBiasedNone, kBiasedZero};

// The row step of every plane over the pixels [x0, x0 + n) of a chunk (n a multiple of L but at
// the row's end) for window 2R + 1, with (Out) or without a leaving row. For each plane: its
// column differences into run 1, sums of 2 and 4 columns into runs 2 and 4 (those the window
// needs; the top run, 2, 4 or 8 columns, is summed in the last stage from the run of half its
// size), then each pixel's window sum from the runs added to the plane. A run is read at
// offsets of 1, 2, 4 ... values, across the vectors it was stored as: a load that spans two
// stores still in flight cannot be forwarded and waits for them, so the stages are pipelined
// across planes, `kLag` planes apart, each reading runs stored well before (rings of 8).
constexpr int kLag = 2;
constexpr int kRing = 8;
template <class Ops, int R, bool Out>
VIDET_MCA_NOINLINE void plane_step_chunk(const PlaneStep& s, int x0, int n) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    constexpr int window = 2 * R + 1;
    constexpr int top = static_cast<int>(std::bit_floor(static_cast<unsigned>(window)));  // 2, 4 or 8
    constexpr int stages = top == 2 ? 1 : (top == 4 ? 2 : 3);  // run 1, run 2, run 4 before the sum
    const int count = s.disparity_count;
    const int columns = n + 2 * R;
    const std::int16_t* const left_in = s.left_in + x0;
    const std::int16_t* const left_out = Out ? s.left_out + x0 : nullptr;
    const V cap = Ops::set1(static_cast<std::int16_t>(s.truncation));  // T (kernels.hpp)
    // run(m, k): the ring entry of plane k's run of sums of m columns (m = 1, 2, 4).
    auto run = [&](int m, int k) {
        return s.runs + (static_cast<std::size_t>(m == 1 ? 0 : (m == 2 ? 1 : 2)) * kRing + (k & (kRing - 1))) * s.run_stride;
    };
    for (int t = 0; t < count + stages * kLag; ++t) {
        if (const int k = t; k < count) {
            const std::int16_t* const right_in = s.right_in + x0 + (count - 1 - k);
            const std::int16_t* const right_out = Out ? s.right_out + x0 + (count - 1 - k) : nullptr;
            std::int16_t* const run1 = run(1, k);
            for (int u = 0; u < columns; u += L) {  // mca: match loop
                V d = Ops::min(cap, Ops::absdiff(Ops::load(left_in + u), Ops::load(right_in + u)));
                if constexpr (Out) d = Ops::sub(d, Ops::min(cap, Ops::absdiff(Ops::load(left_out + u), Ops::load(right_out + u))));
                Ops::store(run1 + u, d);
            }
        }
        if constexpr (stages >= 2)
            if (const int k = t - kLag; k >= 0 && k < count) {
                const std::int16_t* const run1 = run(1, k);
                std::int16_t* const run2 = run(2, k);
                for (int u = 0; u < columns - 1; u += L)  // mca: match loop
                    Ops::store(run2 + u, Ops::add(Ops::load(run1 + u), Ops::load(run1 + u + 1)));
            }
        if constexpr (stages >= 3)
            if (const int k = t - 2 * kLag; k >= 0 && k < count) {
                const std::int16_t* const run2 = run(2, k);
                std::int16_t* const run4 = run(4, k);
                for (int u = 0; u < columns - 3; u += L)  // mca: match loop
                    Ops::store(run4 + u, Ops::add(Ops::load(run2 + u), Ops::load(run2 + u + 2)));
            }
        if (const int k = t - stages * kLag; k >= 0) {
            std::int16_t* const plane = reinterpret_cast<std::int16_t*>(s.planes + static_cast<std::size_t>(k) * s.plane_stride) + x0;
            const std::int16_t* const half = run(top / 2, k);
            const std::int16_t* const run1 = run(1, k);
            const std::int16_t* const run2 = run(2, k);
            const std::int16_t* const run4 = run(4, k);
            for (int x = 0; x < n; x += L) {  // mca: match loop
                V acc = Ops::add(Ops::load(plane + x), Ops::add(Ops::load(half + x), Ops::load(half + x + top / 2)));
                int offset = top;
                if constexpr (top / 2 >= 4 && (window & 4)) acc = Ops::add(acc, Ops::load(run4 + x + offset)), offset += 4;
                if constexpr (top / 2 >= 2 && (window & 2)) acc = Ops::add(acc, Ops::load(run2 + x + offset)), offset += 2;
                if constexpr (window & 1) acc = Ops::add(acc, Ops::load(run1 + x + offset));
                Ops::store(plane + x, acc);
            }
        }
    }
}

// The same row step with the window sums in registers: where the level shifts lanes across two
// vectors cheaply (Ops::shift<m>(a, b): lanes m.. of a, then the first m of b), the runs of 2, 4
// and 8 columns are summed from each vector and the next, pipelined along the row (column
// differences three vectors ahead), and nothing but the plane is stored. A row is stepped in
// chunks (to keep their planes in the L1 cache for the winners), each plane's pipeline started
// afresh at each chunk.
template <class Ops, int R, bool Out>
VIDET_MCA_NOINLINE void plane_step_shifts(const PlaneStep& s, int x0, int n) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    constexpr int window = 2 * R + 1;
    constexpr int top = static_cast<int>(std::bit_floor(static_cast<unsigned>(window)));  // 2, 4 or 8
    static_assert(window - 1 < L, "a window sum reaches at most one vector ahead");
    const int count = s.disparity_count;
    const std::int16_t* const left_in = s.left_in + x0;
    const std::int16_t* const left_out = Out ? s.left_out + x0 : nullptr;
    const V cap = Ops::set1(static_cast<std::int16_t>(s.truncation));  // T (kernels.hpp)
    for (int k = 0; k < count; ++k) {
        const std::int16_t* const right_in = s.right_in + x0 + (count - 1 - k);
        const std::int16_t* const right_out = Out ? s.right_out + x0 + (count - 1 - k) : nullptr;
        std::int16_t* const plane = reinterpret_cast<std::int16_t*>(s.planes + static_cast<std::size_t>(k) * s.plane_stride) + x0;
        auto delta = [&](int u) {  // the column differences of columns u .. u + L - 1
            V d = Ops::min(cap, Ops::absdiff(Ops::load(left_in + u), Ops::load(right_in + u)));
            if constexpr (Out) d = Ops::sub(d, Ops::min(cap, Ops::absdiff(Ops::load(left_out + u), Ops::load(right_out + u))));
            return d;
        };
        // Differences of vectors v .. v + 3, sums of 2 columns of v .. v + 2, of 4 of v, v + 1:
        // at a chunk's start, from its first three vectors (the padded rows hold every column a
        // chunk's windows reach, so each chunk starts on its own, exactly).
        V d0 = delta(0), d1 = delta(L), d2 = delta(2 * L);
        V s2_0 = Ops::add(d0, Ops::template shift<1>(d0, d1)), s2_1 = Ops::add(d1, Ops::template shift<1>(d1, d2));
        V s4_0 = Ops::add(s2_0, Ops::template shift<2>(s2_0, s2_1));
        for (int x = 0; x < n; x += L) {  // mca: match loop
            const V d3 = delta(x + 3 * L);
            const V s2_2 = Ops::add(d2, Ops::template shift<1>(d2, d3));
            const V s4_1 = Ops::add(s2_1, Ops::template shift<2>(s2_1, s2_2));
            V sum;
            if constexpr (top == 8) sum = Ops::add(s4_0, Ops::template shift<4>(s4_0, s4_1));
            else if constexpr (top == 4) sum = s4_0;
            else sum = s2_0;
            // The rest of the window: runs of 4, 2, 1 columns after the top run.
            constexpr int after4 = top;
            constexpr int after2 = after4 + (top > 4 && (window & 4) ? 4 : 0);
            constexpr int after1 = after2 + (top > 2 && (window & 2) ? 2 : 0);
            if constexpr (top > 4 && (window & 4)) sum = Ops::add(sum, Ops::template shift<after4>(s4_0, s4_1));
            if constexpr (top > 2 && (window & 2)) sum = Ops::add(sum, Ops::template shift<after2>(s2_0, s2_1));
            if constexpr (window & 1) sum = Ops::add(sum, Ops::template shift<after1>(d0, d1));
            Ops::store(plane + x, Ops::add(Ops::load(plane + x), sum));
            d0 = d1, d1 = d2, d2 = d3;
            s2_0 = s2_1, s2_1 = s2_2;
            s4_0 = s4_1;
        }
    }
}

// Whether the level takes the differences of the rows entering and leaving the window in one
// operation on rows of byte pairs (Ops::takes_row_pairs, Ops::pair_delta: plane_step_groups below).
template <class Ops, class = void>
struct TakesRowPairs : std::false_type {};
template <class Ops>
struct TakesRowPairs<Ops, std::void_t<decltype(Ops::takes_row_pairs)>> : std::bool_constant<Ops::takes_row_pairs> {};

// The padded rows entering and leaving the window as rows of byte pairs, in | out << 8 (out 0
// where no row leaves, so that its differences are 0), built in PlaneStep::scratch at the row's
// first chunk and read by its other chunks: the left row, and the right row as groups, entry v
// (G * P values from v * G * P) holding the values v .. v + P - 1, then v - 1 .. v + P - 2 and so
// on for the G parts, the right rows of G consecutive planes from plane k (for which v is
// x + count - 1 - k): one load where G parts took a load and G - 1 inserts.
struct RowPairs {
    const std::int16_t* left;
    const std::int16_t* right;
    const std::int16_t* right_groups;
};
template <class Ops>
RowPairs row_pairs(const PlaneStep& s, int x0) {
    constexpr int G = Ops::plane_group, P = Ops::part_lanes;
    static_assert(G * P <= videt::stereo::kernels::kPlaneGroupValues);
    const auto layout = videt::stereo::kernels::plane_scratch_layout(s.width, s.radius, s.disparity_count);
    const int left_n = static_cast<int>(layout.left_values), right_n = static_cast<int>(layout.right_values);
    std::int16_t* const left = s.scratch;
    std::int16_t* const right = s.scratch + layout.right;  // after 32 values that entry 0 may read
    std::int16_t* const groups = s.scratch + layout.groups;
    if (x0 == 0) {
        auto pair = [](const std::int16_t* __restrict in, const std::int16_t* __restrict out, int n,
                       std::int16_t* __restrict pairs) {
            if (out)
                for (int i = 0; i < n; ++i) pairs[i] = static_cast<std::int16_t>(in[i] | out[i] << 8);
            else
                for (int i = 0; i < n; ++i) pairs[i] = in[i];
        };
        pair(s.left_in, s.left_out, left_n, left);
        pair(s.right_in, s.right_out, right_n, right);
        // Entries 0 .. right_n - P (those before G - 1 hold values from before the row's first,
        // which only a last group's missing parts read).
        for (int v = 0; v + P <= right_n; ++v) {
            const std::int16_t* parts[G];
            for (int g = 0; g < G; ++g) parts[g] = right + v - g;
            Ops::store(groups + static_cast<std::size_t>(v) * G * P, Ops::load_parts(parts, 0));
        }
    }
    return {left, right, groups};
}

// Whether the level steps its planes G to a vector (plane_step_groups below) for radius R.
template <class Ops, int R, class = void>
struct StepsPlaneGroups : std::false_type {};
template <class Ops, int R>
struct StepsPlaneGroups<Ops, R, std::void_t<decltype(Ops::plane_group)>>
    : std::bool_constant<(Ops::plane_group > 1 && 2 * R == Ops::part_lanes)> {};

// The same row step with G = Ops::plane_group planes in each vector, one 128-bit part of
// P = Ops::part_lanes pixels each (AVX2: planes k and k + 1 in a vector's halves), for the window
// of P + 1 columns (AVX2: 9, the default). The window sums shift lanes within each part, one
// in-lane align (Ops::shift_in<m>), where shifting across a whole vector takes a cross-lane
// permute as well, and on the Intel cores both go to the one shuffle port. The left rows are the
// same for every plane of a vector (a broadcast load), each plane's right row is read into its
// part (an insert from memory: a load and a plain ALU operation), and each part is stored to its
// plane. A last vector with fewer planes repeats the last plane in its other parts (the same
// values computed and stored twice).
//
// The sums trail: the runs of 2, 4 and 8 columns ending at each column of vector v are summed from
// vector v and the one before it, and the window of the P + 1 columns ending at column v·P + i is
// pixel (v - 1)·P + i's: each iteration finishes the vector before it and carries three vectors
// (the last differences and runs), where sums reaching ahead took three vectors of lookahead and
// six carried. Two iterations are written out, so the carried vectors swap names instead of being
// copied.
//
// Where the level takes row pairs (TakesRowPairs), the rows entering and leaving are read as one
// row of byte pairs, and both differences come from one pair of loads and one Ops::pair_delta
// (AVX2: byte absolute differences, then a multiply-add by +1 and -1 into 16 bits), where two
// rows took two pairs of loads, two absolute differences and a subtraction.
template <class Ops, int R, bool Out>
VIDET_MCA_NOINLINE void plane_step_groups(const PlaneStep& s, int x0, int n) {
    using V = typename Ops::V;
    constexpr int G = Ops::plane_group, P = Ops::part_lanes;
    static_assert(2 * R == P && P == 8, "the window is P + 1 columns: runs of 2, 4, 8 and one more");
    constexpr bool pairs = TakesRowPairs<Ops>::value;
    const int count = s.disparity_count;
    const RowPairs rows = pairs ? row_pairs<Ops>(s, x0) : RowPairs{s.left_in, s.right_in, nullptr};
    const std::int16_t* const left_in = rows.left + x0;
    const std::int16_t* const left_out = Out && !pairs ? s.left_out + x0 : nullptr;
    const V cap = Ops::set1(static_cast<std::int16_t>(s.truncation));  // T (kernels.hpp)
    [[maybe_unused]] const V pair_cap = Ops::set1(static_cast<std::int16_t>(s.truncation * 0x101));  // T in each byte
    for (int k = 0; k < count; k += G) {
        const std::int16_t* right_in[G];
        const std::int16_t* right_out[G];
        std::int16_t* plane[G];
        for (int g = 0; g < G; ++g) {
            // A last group with fewer planes: with row pairs, the missing parts are stepped into
            // the spare plane past the last (plane_values), from right values before the row's
            // first (rows.right_groups); otherwise they repeat the last plane.
            const int kg = pairs ? k + g : std::min(k + g, count - 1);
            right_in[g] = rows.right + x0 + (count - 1 - kg);
            right_out[g] = Out && !pairs ? s.right_out + x0 + (count - 1 - kg) : nullptr;
            plane[g] = reinterpret_cast<std::int16_t*>(s.planes + static_cast<std::size_t>(kg) * s.plane_stride) + x0;
        }
        // The group's right rows: one entry of rows.right_groups a vector.
        const std::int16_t* const group = pairs ? rows.right_groups + static_cast<std::size_t>(right_in[0] - rows.right) * G * P : nullptr;
        auto delta = [&](int u) {  // the column differences of columns u .. u + P - 1 of each plane
            if constexpr (pairs) {
                return Ops::pair_delta(Ops::load_same(left_in + u), Ops::load(group + static_cast<std::size_t>(u) * G * P), pair_cap);
            } else {
                V d = Ops::min(cap, Ops::absdiff(Ops::load_same(left_in + u), Ops::load_parts(right_in, u)));
                if constexpr (Out) d = Ops::sub(d, Ops::min(cap, Ops::absdiff(Ops::load_same(left_out + u), Ops::load_parts(right_out, u))));
                return d;
            }
        };
        // The vector of columns u: its differences and runs of 2 and 4 from the previous vector's
        // (d, s2, s4), which it replaces, and the pixels of u - P stepped.
        auto step = [&](int u, const V& d, const V& s2, const V& s4, V& d_new, V& s2_new, V& s4_new) {
            d_new = delta(u);
            s2_new = Ops::add(d_new, Ops::template shift_in<P - 1>(d, d_new));
            s4_new = Ops::add(s2_new, Ops::template shift_in<P - 2>(s2, s2_new));
            const V s8 = Ops::add(s4_new, Ops::template shift_in<P - 4>(s4, s4_new));
            const V window = Ops::add(s8, d);  // + the column P before the last
            Ops::store_parts(plane, u - P, Ops::add(Ops::load_parts(plane, u - P), window));
        };
        // The runs ending in the chunk's first vector, from it alone: the columns before it
        // reach only lanes that no pixel of the chunk reads (a 2-run's lane 0, a 4-run's 0 and
        // 1), so a chunk starts on its own, exactly, and nothing is carried between chunks.
        const V zero = Ops::set1(0);
        V d = delta(0);
        V s2 = Ops::add(d, Ops::template shift_in<P - 1>(zero, d));
        V s4 = Ops::add(s2, Ops::template shift_in<P - 2>(zero, s2));
        // Steps at u = P .. last finish pixels 0 .. last - 1.
        const int last = (n + P - 1) / P * P;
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

template <class Ops, int R>
void plane_step_for(const PlaneStep& s, int x0, int n) {
    if constexpr (StepsPlaneGroups<Ops, R>::value && TakesRowPairs<Ops>::value) {
        plane_step_groups<Ops, R, true>(s, x0, n);  // a row with none leaving is paired with zeros
    } else if constexpr (StepsPlaneGroups<Ops, R>::value) {
        if (s.left_out) plane_step_groups<Ops, R, true>(s, x0, n); else plane_step_groups<Ops, R, false>(s, x0, n);
    } else if constexpr (Ops::register_shifts) {
        if (s.left_out) plane_step_shifts<Ops, R, true>(s, x0, n); else plane_step_shifts<Ops, R, false>(s, x0, n);
    } else {
        if (s.left_out) plane_step_chunk<Ops, R, true>(s, x0, n); else plane_step_chunk<Ops, R, false>(s, x0, n);
    }
}

template <class Ops>
void plane_step_range(const PlaneStep& s, int x0, int n) {
    switch (s.radius) {
        case 1: return plane_step_for<Ops, 1>(s, x0, n);
        case 2: return plane_step_for<Ops, 2>(s, x0, n);
        case 3: return plane_step_for<Ops, 3>(s, x0, n);
        case 4: return plane_step_for<Ops, 4>(s, x0, n);
        case 5: return plane_step_for<Ops, 5>(s, x0, n);
        case 6: return plane_step_for<Ops, 6>(s, x0, n);
        default: return plane_step_for<Ops, 7>(s, x0, n);
    }
}

// Stores the first n (<= L) lanes of v at out.
template <class Ops>
inline void store_first(std::int16_t* out, typename Ops::V v, int n) {
    constexpr int L = Ops::lanes;
    if (n >= L) return Ops::store(out, v);
    alignas(64) std::int16_t lanes[L];
    Ops::store(lanes, v);
    std::memcpy(out, lanes, static_cast<std::size_t>(n) * sizeof(std::int16_t));
}

// The winners' d from their planes + 1 (0: none): min_d + k, or -1.
template <class Ops>
inline typename Ops::V disparity_of(typename Ops::V k1, typename Ops::V min_d_less_1) {
    const typename Ops::V d = Ops::add(k1, min_d_less_1);
    return Ops::or_(d, Ops::eq(k1, Ops::set1(0)));  // -1 where there is none
}

// Left winners of B vectors of pixels from x0, and their costs: each pixel's smallest plane of
// strictly smallest cost, the planes taken in order (Ops::improve keeps a lane's plane unless the
// new cost is smaller). Border: lanes of x < min_d + k are raised for plane k.
template <class Ops, int B, bool Border>
VIDET_MCA_INLINE void left_block(const PlaneWinners& j, int x0) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    const int count = j.disparity_count, min_d = j.min_disparity;
    V best[B], best_k1[B];
    for (int b = 0; b < B; ++b) best[b] = Ops::set1(kBiasedNone), best_k1[b] = Ops::set1(0);
    const std::int16_t* plane = reinterpret_cast<const std::int16_t*>(j.planes) + x0;
    V k1 = Ops::set1(1);
    const V one = Ops::set1(1);
    for (int k = 0; k < count; ++k, plane += j.plane_stride) {  // mca: match loop
        for (int b = 0; b < B; ++b) {
            V c = Ops::load(plane + b * L);
            if constexpr (Border) {
                const int marked = std::clamp(min_d + k - (x0 + b * L), 0, L);
                c = Ops::max(c, Ops::load(kLaneMarks<L>.first_marked + L - marked));
            }
            Ops::improve(c, k1, best[b], best_k1[b]);
        }
        k1 = Ops::add(k1, one);
    }
    const V min_d_less_1 = Ops::set1(static_cast<std::int16_t>(min_d - 1));
    const V bias = Ops::set1(kBiasedZero);
    for (int b = 0; b < B; ++b) {
        const int x = x0 + b * L, n = std::min(L, j.width - x);
        if (n <= 0) break;
        store_first<Ops>(j.out.left_d + x, disparity_of<Ops>(best_k1[b], min_d_less_1), n);
        store_first<Ops>(reinterpret_cast<std::int16_t*>(j.out.left_cost) + x, Ops::xor_(best[b], bias), n);
    }
}

// The sub-pixel neighbours of the left winners of pixels [x0, x1), read from their planes (the
// planes a pixel's winner search has just read, still in the L1 cache): two loads a pixel, where
// keeping them during the search took two selects a pixel and plane. Job: PlaneWinners, or
// BytePlaneWinners (byte_plane_kernels.inc); the costs are biased by their top bit.
template <class Job>
VIDET_MCA_INLINE void winner_neighbours(const Job& j, int x0, int x1) {
    using Cost = std::remove_cv_t<std::remove_pointer_t<decltype(j.planes)>>;
    constexpr unsigned bias = 1u << (8 * sizeof(Cost) - 1);  // 0x8000 or 0x80
    const int min_d = j.min_disparity, count = j.disparity_count;
    const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(j.plane_stride);
    for (int x = x0; x < x1; ++x) {  // mca: match loop
        const int d = j.out.left_d[x], k = d - min_d;
        const int last = std::min(count - 1, x - min_d);
        const bool inside = d >= 0 && k > 0 && k < last;
        const Cost* at = j.planes + (inside ? k : 1) * stride + x;
        j.out.cost_before[x] = inside ? static_cast<std::uint16_t>(at[-stride] ^ bias) : videt::stereo::kNoNeighbourCost;
        j.out.cost_after[x] = inside ? static_cast<std::uint16_t>(at[stride] ^ bias) : videt::stereo::kNoNeighbourCost;
    }
}

template <class Ops, class = void>
struct GathersNeighbours : std::false_type {};
template <class Ops>
struct GathersNeighbours<Ops, std::void_t<decltype(Ops::gathers_neighbours)>> : std::bool_constant<Ops::gathers_neighbours> {};

// winner_neighbours, or the level's vector version of it where it has one.
template <class Ops>
void neighbours_of(const PlaneWinners& j, int x0, int x1) {
    if constexpr (GathersNeighbours<Ops>::value) Ops::neighbours(j, x0, x1);
    else winner_neighbours(j, x0, x1);
}

// Right winners of B vectors of right pixels from xr0: right pixel xr's smallest plane k of
// smallest cost at left pixel xr + min_d + k, over the planes whose pixel is inside the row.
template <class Ops, int B, bool Border>
VIDET_MCA_INLINE void right_block(const PlaneWinners& j, int xr0) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    const int count = j.disparity_count, min_d = j.min_disparity, width = j.width;
    V best[B], best_k1[B];
    for (int b = 0; b < B; ++b) best[b] = Ops::set1(kBiasedNone), best_k1[b] = Ops::set1(0);
    const std::int16_t* plane = reinterpret_cast<const std::int16_t*>(j.planes) + xr0 + min_d;
    V k1 = Ops::set1(1);
    const V one = Ops::set1(1);
    for (int k = 0; k < count; ++k, plane += j.plane_stride + 1) {  // mca: match loop
        for (int b = 0; b < B; ++b) {
            V c = Ops::load(plane + b * L);
            if constexpr (Border) {
                const int inside = std::clamp(width - (xr0 + b * L + min_d + k), 0, L);
                c = Ops::max(c, Ops::load(kLaneMarks<L>.last_marked + L - inside));
            }
            Ops::improve(c, k1, best[b], best_k1[b]);
        }
        k1 = Ops::add(k1, one);
    }
    const V min_d_less_1 = Ops::set1(static_cast<std::int16_t>(min_d - 1));
    for (int b = 0; b < B; ++b) {
        const int xr = xr0 + b * L, n = std::min(L, width - xr);
        if (n <= 0) break;
        store_first<Ops>(j.out.right_d + xr, disparity_of<Ops>(best_k1[b], min_d_less_1), n);
    }
}

// The winners of a row (kernels.hpp) as its planes are stepped: chunk(x0, n) takes the left
// winners of pixels [x0, x0 + n) and the right winners whose planes are all done, finish() the
// right winners left. Left blocks with a pixel x < min_d + count - 1 see the border; right pixels
// from width - min_d have no left pixel, and right blocks whose last pixel's last plane is past
// the row see the border.
template <class Ops>
class RowWinners {
public:
    explicit RowWinners(const PlaneWinners& j) : j_(j) {}
    void chunk(int x0, int n) {
        const int min_d = j_.min_disparity, count = j_.disparity_count;
        for (int x = x0; x < x0 + n; x += kBlock)
            if (x < min_d + count - 1) left_block<Ops, B, true>(j_, x); else left_block<Ops, B, false>(j_, x);
        if (j_.out.cost_before) neighbours_of<Ops>(j_, x0, x0 + n);
        if (j_.out.right_d)
            for (; xr0_ < right_end() && xr0_ + kBlock - 1 + min_d + count - 1 < x0 + n; xr0_ += kBlock)
                right_block<Ops, B, false>(j_, xr0_);
    }
    void finish() {
        if (!j_.out.right_d) return;
        for (; xr0_ < right_end(); xr0_ += kBlock) right_block<Ops, B, true>(j_, xr0_);
        for (int xr = std::max(0, right_end()); xr < j_.width; ++xr) j_.out.right_d[xr] = -1;
    }

private:
    static constexpr int B = Ops::winner_block, kBlock = B * Ops::lanes;
    int right_end() const { return j_.width - j_.min_disparity; }
    const PlaneWinners& j_;
    int xr0_ = 0;  // the first right block not taken yet
};

template <class Ops>
void plane_winners_simd(const PlaneWinners& j) {
    RowWinners<Ops> winners(j);
    winners.chunk(0, j.width);
    winners.finish();
}

// Pixels of one chunk: the planes of that many pixels take about kChunkBytes, so that the chunk's
// planes stay in the L1 cache from their step to their winners (read from the L2 cache, the
// winners of whole rows took as long as the step); a multiple of the winner block.
constexpr int kChunkBytes = 32768;
template <class Ops>
int chunk_pixels(int count) {
    constexpr int block = Ops::winner_block * Ops::lanes;
    if (!Ops::register_shifts) return 1 << 30;  // the runs' pipeline takes whole rows (plane_step_chunk)
    return std::max(1, kChunkBytes / (2 * count) / block) * block;
}

// The row step and, when `winners` is set, the row's winners (kernels.hpp), chunk by chunk: each
// chunk's planes stepped, then its left winners, then the right winners whose planes are all done.
template <class Ops>
void match_row_simd(const PlaneStep& s, const PlaneWinners* winners) {
    const int width = s.width, count = s.disparity_count;
    const int chunk = chunk_pixels<Ops>(count);
    if (!winners) {
        for (int x0 = 0; x0 < width; x0 += chunk) plane_step_range<Ops>(s, x0, std::min(chunk, width - x0));
        return;
    }
    RowWinners<Ops> row(*winners);
    for (int x0 = 0; x0 < width; x0 += chunk) {
        const int n = std::min(chunk, width - x0);
        plane_step_range<Ops>(s, x0, n);
        row.chunk(x0, n);
    }
    row.finish();
}

}  // namespace
