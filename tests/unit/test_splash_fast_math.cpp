// The automaton's table-driven exp(-m) and -ln(u) against libm, over the ranges the inner loop
// uses (Poisson means f n_up up to a few hundred; uniforms from 32-bit words) and beyond.
#include "ripples/splash/fast_math.hpp"
#include "ripples/splash/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace ripples::splash;

namespace {
double relative_error(double got, double want) { return std::abs(got - want) / std::abs(want); }
}  // namespace

TEST(SplashFastMath, ExpNegMatchesLibm) {
    double worst = 0;
    for (int i = 0; i <= 2'000'000; ++i) {
        const double m = 50.0 * i / 2'000'000;
        worst = std::max(worst, relative_error(fast::exp_neg(m), std::exp(-m)));
    }
    for (double m = 50; m < 699; m += 0.0137) worst = std::max(worst, relative_error(fast::exp_neg(m), std::exp(-m)));
    EXPECT_LT(worst, 4e-16 * 4);  // a few ulp
    EXPECT_EQ(fast::exp_neg(0.0), 1.0);
    EXPECT_EQ(fast::exp_neg(800.0), std::exp(-800.0));  // outside the table: libm
    EXPECT_EQ(fast::exp_neg(std::numeric_limits<double>::infinity()), 0.0);
}

TEST(SplashFastMath, NegLogMatchesLibm) {
    double worst = 0;
    for (std::uint32_t x = 0; x < 4'000'000; ++x) {  // the smallest uniforms, where -ln u is largest
        const double u = to_unit(x);
        worst = std::max(worst, relative_error(fast::neg_log(u), -std::log(u)));
    }
    for (std::uint64_t x = 0; x < (std::uint64_t{1} << 32); x += 977) {
        const double u = to_unit(static_cast<std::uint32_t>(x));
        const double want = -std::log(u);
        // near u = 1 the result is tiny: compare in absolute terms there
        worst = std::max(worst, std::abs(fast::neg_log(u) - want) / std::max(want, 1e-3));
    }
    EXPECT_LT(worst, 4e-16 * 4);
    EXPECT_EQ(fast::neg_log(1.0), 0.0);
    EXPECT_EQ(fast::neg_log(1e-310), -std::log(1e-310));  // subnormal: libm
}
