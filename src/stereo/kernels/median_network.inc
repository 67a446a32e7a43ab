// Median of up to 15 values by Batcher's odd-even merge sorting network on 16 inputs (63
// compare-exchanges, Knuth TAOCP vol. 3, 5.3.4), unused inputs padded with the largest value.
// Written over `Ops` (vector min/max of signed 16-bit lanes) and fully unrolled at compile time,
// so the values stay in registers; the compiler drops the comparators the median does not need.
#include <array>
#include <utility>

namespace {

struct Comparator {
    int low, high;
};

constexpr std::array<Comparator, 63> batcher16() {
    std::array<Comparator, 63> net{};
    int n = 0;
    constexpr int N = 16;
    for (int p = 1; p < N; p <<= 1)
        for (int k = p; k >= 1; k >>= 1)
            for (int j = k % p; j + k < N; j += 2 * k)
                for (int i = 0; i < std::min(k, N - j - k); ++i)
                    if ((i + j) / (2 * p) == (i + j + k) / (2 * p)) net[n++] = {i + j, i + j + k};
    return net;
}
inline constexpr std::array<Comparator, 63> kBatcher16 = batcher16();

template <class Ops, std::size_t... I>
inline void sort16(typename Ops::V* v, std::index_sequence<I...>) {
    ((void)[&] {
        const auto a = v[kBatcher16[I].low], b = v[kBatcher16[I].high];
        v[kBatcher16[I].low] = Ops::min(a, b);
        v[kBatcher16[I].high] = Ops::max(a, b);
    }(), ...);
}

template <class Ops>
void median_taps_impl(const videt::stereo::kernels::MedianTaps& job) {
    using V = typename Ops::V;
    constexpr int L = Ops::lanes;
    const int n = job.taps;
    auto one = [&](int x) {
        V v[16];
        for (int i = 0; i < 15; ++i) v[i] = i < n ? Ops::load(job.sources[i] + x) : Ops::set1(0x7FFF);
        v[15] = Ops::set1(0x7FFF);
        sort16<Ops>(v, std::make_index_sequence<63>{});
        Ops::store(job.out + x, v[n / 2]);
    };
    int x = 0;
    for (; x + L <= job.width; x += L) one(x);
    if (x < job.width) {
        if (job.width >= L) {
            one(job.width - L);  // overlap the last full vector: same inputs, same outputs
        } else {
            using S = typename Ops::Scalar;
            for (; x < job.width; ++x) {
                typename S::V v[16];
                for (int i = 0; i < 15; ++i) v[i] = i < n ? job.sources[i][x] : std::int16_t{0x7FFF};
                v[15] = 0x7FFF;
                sort16<S>(v, std::make_index_sequence<63>{});
                job.out[x] = v[n / 2];
            }
        }
    }
}

struct ScalarMedianOps {
    using V = std::int16_t;
    using Scalar = ScalarMedianOps;
    static constexpr int lanes = 1;
    static V load(const std::int16_t* p) { return *p; }
    static void store(std::int16_t* p, V v) { *p = v; }
    static V set1(std::int16_t v) { return v; }
    static V min(V a, V b) { return a < b ? a : b; }
    static V max(V a, V b) { return a < b ? b : a; }
};

}  // namespace
