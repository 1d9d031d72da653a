// exp(-m) and -ln(u) for the automaton's inner loop, without a libm call: one per landing (the
// Poisson draw's e^{-f n_up}) and one per ejected grain (the exponential lag). Both split the
// argument into a tabulated part and a remainder |r| <= 1/256 handled by a short Taylor
// polynomial (the classical table-driven scheme of Tang, ACM TOMS 15, 1989); relative error
// a few 1e-16 (tests/unit/test_splash_fast_math.cpp against std::exp, std::log). Branch-free
// for the arguments the automaton produces; anything else falls back to libm.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace ripples::splash::fast {

namespace detail {
struct Tables {
    double pow2[64];      // 2^(-j/64)
    double c[193];        // 3/4 + j/256: the mantissa range [3/4, 3/2) of neg_log_unit
    double log_c[193];    // ln c_j
    double inv_c[193];    // 1 / c_j
    Tables() {
        for (int j = 0; j < 64; ++j) pow2[j] = std::exp2(-j / 64.0);
        for (int j = 0; j <= 192; ++j) {
            c[j] = 0.75 + j / 256.0;
            log_c[j] = std::log1p((j - 64) / 256.0);
            inv_c[j] = 1.0 / c[j];
        }
    }
};
inline const Tables kTables{};

inline double from_bits(std::uint64_t b) {
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
}
inline std::uint64_t to_bits(double d) {
    std::uint64_t b;
    std::memcpy(&b, &d, sizeof b);
    return b;
}
}  // namespace detail

// e^{-m} for m >= 0: e^{-m} = 2^{-k/64} e^{-r}, k = round(64 m / ln 2), |r| <= ln2/128.
inline double exp_neg(double m) {
    if (!(m >= 0.0 && m < 700.0)) [[unlikely]]
        return std::exp(-m);
    constexpr double kScale = 64.0 / 0.69314718055994530942;
    // ln2/64 split so that k * kHi is exact (Cody-Waite): r carries no rounding from the reduction
    constexpr double kHi = static_cast<double>(static_cast<float>(0.69314718055994530942 / 64.0));
    constexpr double kLo = static_cast<double>(0.693147180559945309417232121458176568L / 64 - kHi);
    const auto k = static_cast<std::int64_t>(m * kScale + 0.5);
    const double r = (m - static_cast<double>(k) * kHi) - static_cast<double>(k) * kLo;  // |r| <= 0.0055
    // e^{-r} to degree 5 (Estrin pairs): truncation r^6/720 < 4e-17
    const double r2 = r * r;
    const double p = (1.0 - r) + r2 * ((0.5 - r * (1.0 / 6)) + r2 * (1.0 / 24 - r * (1.0 / 120)));
    const double scale = detail::from_bits(static_cast<std::uint64_t>(1023 - (k >> 6)) << 52);  // 2^{-floor(k/64)}
    return p * scale * detail::kTables.pow2[k & 63];
}

// -ln(u) for u in [2^-1022, 1] (no check: the uniforms of rng.hpp lie in [2^-33, 1)): u = 2^e m with
// m in [3/4, 3/2), so that e = 0 near u = 1 and nothing cancels there; ln m = ln c_j + ln(1 + r),
// c_j = 3/4 + j/256 the nearest table point, r = (m - c_j)/c_j, |r| < 0.0027. Free of branches, so
// a loop over it vectorises.
inline double neg_log_unit(double u) {
    const std::uint64_t bits = detail::to_bits(u);
    const double m1 = detail::from_bits((bits & 0x000fffffffffffffull) | 0x3ff0000000000000ull);  // [1, 2)
    const bool upper = m1 >= 1.5;
    const double m = upper ? 0.5 * m1 : m1;
    const int e = static_cast<int>(bits >> 52) - 1023 + upper;
    const int j = static_cast<int>((m - 0.75) * 256.0 + 0.5);
    const double r = (m - detail::kTables.c[j]) * detail::kTables.inv_c[j];
    // ln(1 + r) to degree 6 (Estrin pairs): truncation r^7/7 < 2e-19
    const double r2 = r * r;
    const double lr = (r - 0.5 * r2) + r2 * r * ((1.0 / 3 - 0.25 * r) + r2 * (0.2 - (1.0 / 6) * r));
    return -(e * 0.69314718055994530942 + detail::kTables.log_c[j] + lr);
}

// -ln(u) for any u, libm outside neg_log_unit's range.
inline double neg_log(double u) {
    if (!(u <= 1.0 && u >= 0x1p-1022)) [[unlikely]]
        return -std::log(u);
    return neg_log_unit(u);
}

}  // namespace ripples::splash::fast
