#pragma once
// Checked arithmetic for sizes and offsets that come from a file or an option: each returns
// false, instead of overflowing, when the exact result does not fit in std::int64_t. Readers
// use these before they allocate or index anything with such a number.
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace videt::detail {

inline bool checked_add(std::int64_t a, std::int64_t b, std::int64_t& out) { return !__builtin_add_overflow(a, b, &out); }
inline bool checked_mul(std::int64_t a, std::int64_t b, std::int64_t& out) { return !__builtin_mul_overflow(a, b, &out); }

// The product of all factors; false on overflow.
inline bool checked_product(std::initializer_list<std::int64_t> factors, std::int64_t& out) {
    std::int64_t p = 1;
    for (const std::int64_t f : factors)
        if (!checked_mul(p, f, p)) return false;
    out = p;
    return true;
}

// Whether [offset, offset + length) lies inside [0, size), computed without overflow.
inline bool span_fits(std::int64_t offset, std::int64_t length, std::int64_t size) {
    std::int64_t end = 0;
    return offset >= 0 && length >= 0 && checked_add(offset, length, end) && end <= size;
}

// v rounded to the nearest integer when it is finite and within [lo, hi]; false otherwise (a
// float-to-integer conversion of anything else is undefined behaviour). |lo|, |hi| <= 2^53.
inline bool rounded_within(double v, std::int64_t lo, std::int64_t hi, std::int64_t& out) {
    if (!std::isfinite(v)) return false;
    const double r = std::round(v);
    if (!(r >= static_cast<double>(lo) && r <= static_cast<double>(hi))) return false;
    out = static_cast<std::int64_t>(r);
    return true;
}

}  // namespace videt::detail
