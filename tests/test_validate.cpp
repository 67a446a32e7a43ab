#include "videt/stereo/validate.hpp"

#include <gtest/gtest.h>

#include <array>
#include <random>
#include <vector>

#include "reference.hpp"
#include "validation_support.hpp"

using namespace videt::stereo;
using videt::test::plain_border_and_texture_check;
using videt::test::plain_left_right_check;
using videt::test::plain_uniqueness_check;

namespace {
// A cost row of `width` pixels and `count` disparities, all costs `fill`.
struct Costs {
    Costs(int width, int min_d, int count, std::uint16_t fill = 1000)
        : width(width), min_d(min_d), count(count), stride((count + 31) / 32 * 32),
          data(static_cast<std::size_t>(width) * stride, fill) {}
    std::uint16_t& at(int x, int d) { return data[static_cast<std::size_t>(x) * stride + (d - min_d)]; }
    CostRow row() const { return CostRow{data.data(), width, stride, min_d, count}; }
    int width, min_d, count, stride;
    std::vector<std::uint16_t> data;
};
constexpr auto kNone = static_cast<std::uint8_t>(Rejection::none);
}  // namespace

TEST(Validate, LeftWinnersAreTheSmallestDisparityOfMinimumCost) {
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> cost(0, 20);  // many ties
    Costs c(60, 2, 17);
    for (auto& v : c.data) v = static_cast<std::uint16_t>(cost(rng));
    std::vector<std::int16_t> d(60);
    std::vector<std::uint16_t> best(60);
    select_left_winners(c.row(), d.data(), best.data());
    for (int x = 0; x < 60; ++x) {
        if (x < 2) {
            EXPECT_EQ(d[x], -1);
            continue;
        }
        int bd = -1, bc = 1 << 20;
        for (int k = 2; k <= std::min(18, x); ++k)
            if (c.at(x, k) < bc) { bc = c.at(x, k); bd = k; }
        EXPECT_EQ(d[x], bd) << x;
        EXPECT_EQ(best[x], bc);
    }
}

TEST(Validate, RightWinnersSearchAlongTheRightScanline) {
    std::mt19937 rng(4);
    std::uniform_int_distribution<int> cost(0, 30);
    Costs c(45, 0, 10);
    for (auto& v : c.data) v = static_cast<std::uint16_t>(cost(rng));
    std::vector<std::int16_t> dr(45);
    select_right_winners(c.row(), dr.data());
    for (int xr = 0; xr < 45; ++xr) {
        int bd = -1, bc = 1 << 20;
        for (int d = 0; d < 10 && xr + d < 45; ++d)
            if (c.at(xr + d, d) < bc) { bc = c.at(xr + d, d); bd = d; }
        EXPECT_EQ(dr[xr], bd) << xr;
    }
}

TEST(Validate, LeftRightRejectsAnInconsistentMatchAndKeepsAConsistentOne) {
    Costs c(30, 0, 8);
    // Pixel 10 prefers d = 3 (right pixel 7); right pixel 7 prefers left pixel 13 (d = 6).
    c.at(10, 3) = 10;
    c.at(13, 6) = 5;
    // Pixel 20 prefers d = 2 (right pixel 18), and right pixel 18's best is also d = 2.
    c.at(20, 2) = 7;
    std::vector<std::int16_t> d(30), dr(30);
    std::vector<std::uint16_t> cost(30);
    std::vector<std::uint8_t> reason(30);
    select_left_winners(c.row(), d.data(), cost.data());
    select_right_winners(c.row(), dr.data());
    plain_border_and_texture_check(30, d.data(), nullptr, reason.data());
    ASSERT_EQ(d[10], 3);
    ASSERT_EQ(dr[7], 6);
    plain_left_right_check(30, d.data(), dr.data(), 1, reason.data());
    EXPECT_EQ(reason[10], static_cast<std::uint8_t>(Rejection::left_right));
    EXPECT_EQ(reason[20], kNone);
    EXPECT_EQ(reason[13], kNone);  // 13 -> right 7 -> back to 13: consistent
    // With a tolerance of 3 px the first match passes too.
    plain_border_and_texture_check(30, d.data(), nullptr, reason.data());
    plain_left_right_check(30, d.data(), dr.data(), 3, reason.data());
    EXPECT_EQ(reason[10], kNone);
}

TEST(Validate, TextureAndBorderAreRejectedWithTheirReason) {
    const std::vector<std::int16_t> d{-1, -1, 4, 4, 4};
    const std::vector<std::uint8_t> texture{1, 1, 1, 0, 1};
    std::vector<std::uint8_t> reason(5);
    plain_border_and_texture_check(5, d.data(), texture.data(), reason.data());
    EXPECT_EQ(reason, (std::vector<std::uint8_t>{1, 1, 0, 2, 0}));
}

TEST(Validate, UniquenessKeepsTheBetterOfTwoClaimsOnOneRightPixel) {
    // Only pixels 10 (d 3) and 12 (d 5) take part; both claim right pixel 7.
    std::vector<std::int16_t> d(20, 0);
    d[10] = 3;
    d[12] = 5;
    std::vector<std::uint16_t> cost(20, 100);
    std::vector<std::int32_t> claimed(20);
    std::vector<std::uint16_t> claimed_cost(20);
    const auto texture = static_cast<std::uint8_t>(Rejection::texture);
    const auto uniqueness = static_cast<std::uint8_t>(Rejection::uniqueness);
    auto run = [&](std::uint16_t cost10, std::uint16_t cost12) {
        std::vector<std::uint8_t> reason(20, texture);
        reason[10] = reason[12] = kNone;
        cost[10] = cost10;
        cost[12] = cost12;
        // The library's claims of the two accepted pixels give what the plain reference gives.
        std::vector<std::uint8_t> library_reason = reason;
        const std::int32_t accepted[] = {10, 12}, accepted_xr[] = {10 - d[10], 12 - d[12]};
        claim_accepted(accepted, accepted_xr, 2, 20, cost.data(), library_reason.data(), claimed.data(),
                       claimed_cost.data());
        plain_uniqueness_check(20, d.data(), cost.data(), reason.data());
        EXPECT_EQ(library_reason, reason) << cost10 << " " << cost12;
        return std::pair{reason[10], reason[12]};
    };
    EXPECT_EQ(run(90, 40), std::pair(uniqueness, kNone));  // a better later claim evicts the holder
    EXPECT_EQ(run(90, 95), std::pair(kNone, uniqueness));  // a worse later claim is rejected
    EXPECT_EQ(run(90, 90), std::pair(kNone, uniqueness));  // a tie keeps the first
    // Different right pixels: both kept.
    d[12] = 4;
    EXPECT_EQ(run(90, 40), std::pair(kNone, kNone));
}

TEST(Validate, UniquenessEvictionChains) {
    // Pixels 10, 11, 12 and 13 (d 3, 4, 5, 6) all claim right pixel 7, in that order: each
    // claim is judged against the current holder, the one that evicted the last.
    std::vector<std::int16_t> d(20, 0);
    for (int x = 10; x <= 13; ++x) d[x] = static_cast<std::int16_t>(x - 7);
    const auto u = static_cast<std::uint8_t>(Rejection::uniqueness);
    auto run = [&](std::array<std::uint16_t, 4> costs) {
        std::vector<std::uint16_t> cost(20, 100);
        for (int k = 0; k < 4; ++k) cost[10 + k] = costs[k];
        std::vector<std::uint8_t> reason(20, static_cast<std::uint8_t>(Rejection::texture));
        for (int x = 10; x <= 13; ++x) reason[x] = kNone;
        std::vector<std::int32_t> claimed(20);
        std::vector<std::uint16_t> claimed_cost(20);
        plain_uniqueness_check(20, d.data(), cost.data(), reason.data());
        // The matcher's path gives the same.
        std::vector<std::uint8_t> matcher_reason(20, static_cast<std::uint8_t>(Rejection::texture));
        const std::int32_t accepted[] = {10, 11, 12, 13}, accepted_xr[] = {7, 7, 7, 7};
        claim_accepted(accepted, accepted_xr, 4, 20, cost.data(), matcher_reason.data(), claimed.data(),
                       claimed_cost.data());
        for (int x = 10; x <= 13; ++x) matcher_reason[x] = matcher_reason[x] == u ? u : kNone;
        std::array<std::uint8_t, 4> r{reason[10], reason[11], reason[12], reason[13]};
        EXPECT_EQ(r, (std::array<std::uint8_t, 4>{matcher_reason[10], matcher_reason[11], matcher_reason[12],
                                                  matcher_reason[13]}));
        return r;
    };
    using R = std::array<std::uint8_t, 4>;
    EXPECT_EQ(run({90, 60, 30, 10}), (R{u, u, u, kNone}));  // each better claim evicts the last holder
    EXPECT_EQ(run({90, 40, 60, 50}), (R{u, kNone, u, u}));  // the evictor now holds: worse claims fail
    EXPECT_EQ(run({90, 40, 60, 20}), (R{u, u, u, kNone}));  // and a better one evicts the evictor
    EXPECT_EQ(run({30, 40, 30, 30}), (R{kNone, u, u, u}));  // ties keep the holder
}

TEST(Validate, TheMatchersPathEqualsTheChecksInSequence) {
    // The matcher validates a row in two steps: each pixel's own checks (scalar reference kernel
    // here; every SIMD level in test_simd_equivalence), then the claims of the accepted pixels.
    std::mt19937 rng(8);
    for (int trial = 0; trial < 200; ++trial) {
        const auto row = videt::test::random_validation_row(rng, 50 + trial % 17);
        for (int variant = 0; variant < 32; ++variant) {  // every set of checks, tolerances 0 to 3 px
            const videt::test::Checks checks{(variant & 4) != 0, (variant & 1) != 0, (variant & 2) != 0, variant >> 3};
            ASSERT_EQ(videt::test::reasons_in_sequence(row, checks),
                      videt::test::reasons_as_the_matcher(row, checks, kernels::scalar_kernels()))
                << "trial " << trial << " variant " << variant;
        }
    }
}
