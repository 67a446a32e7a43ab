// Winner selection on a cost row and the uniqueness claims of the accepted pixels (validate.hpp).
#include "videt/stereo/validate.hpp"

#include <algorithm>

namespace videt::stereo {

void select_left_winners(const CostRow& row, std::int16_t* disparity, std::uint16_t* cost) {
    for (int x = 0; x < row.width; ++x) {
        const int last = row.max_disparity_at(x) - row.min_disparity;
        if (last < 0) {
            disparity[x] = -1;
            cost[x] = 0xFFFF;
            continue;
        }
        const std::uint16_t* c = row.at(x);
        int best = 0;
        std::uint16_t best_cost = c[0];
        for (int k = 1; k <= last; ++k) {
            if (c[k] < best_cost) {
                best_cost = c[k];
                best = k;
            }
        }
        disparity[x] = static_cast<std::int16_t>(row.min_disparity + best);
        cost[x] = best_cost;
    }
}

void select_right_winners(const CostRow& row, std::int16_t* right_disparity) {
    for (int xr = 0; xr < row.width; ++xr) {
        int best = -1;
        std::uint32_t best_cost = 0x10000;
        for (int k = 0; k < row.disparity_count; ++k) {
            const int x = xr + row.min_disparity + k;
            if (x >= row.width) break;
            const std::uint16_t c = row.at(x)[k];
            if (c < best_cost) {
                best_cost = c;
                best = k;
            }
        }
        right_disparity[xr] = static_cast<std::int16_t>(best < 0 ? -1 : row.min_disparity + best);
    }
}

namespace {
// Left pixel x (accepted so far) claims right pixel xr: a holder with a strictly worse cost is
// evicted, otherwise x itself is rejected.
inline void claim(int x, int xr, const std::uint16_t* cost, std::uint8_t* reason, std::int32_t* claimed_by,
                  std::uint16_t* claimed_cost) {
    const int holder = claimed_by[xr];
    if (holder >= 0) {
        if (cost[x] >= claimed_cost[xr]) {
            reason[x] = to_byte(Rejection::uniqueness);
            return;
        }
        reason[holder] = to_byte(Rejection::uniqueness);
    }
    claimed_by[xr] = x;
    claimed_cost[xr] = cost[x];
}
}  // namespace

void claim_accepted(const std::int32_t* accepted, const std::int32_t* accepted_xr, int count, int width,
                    const std::uint16_t* cost, std::uint8_t* reason, std::int32_t* claimed_by,
                    std::uint16_t* claimed_cost) {
    std::fill(claimed_by, claimed_by + width, -1);
    // A right pixel beyond every one claimed so far is free: take it without reading it back
    // (on surfaces x - d grows along the row, so reading back would tie each claim to the
    // previous one's store). The right pixels come listed: no load waits for x.
    int furthest = -1;
    for (int i = 0; i < count; ++i) {
        const int x = accepted[i];
        const int xr = accepted_xr[i];
        if (xr > furthest) {
            furthest = xr;
            claimed_by[xr] = x;
            claimed_cost[xr] = cost[x];
        } else {
            claim(x, xr, cost, reason, claimed_by, claimed_cost);
        }
    }
}

}  // namespace videt::stereo
