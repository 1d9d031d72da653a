// The body of Automaton::stage, compiled twice: for the portable x86-64 baseline
// (automaton_stage.cpp) and for AVX2 without FMA (automaton_stage_avx2.cpp, with the vector landing
// search of landing_simd.hpp), which rounds every operation alike, so both give the same bits. Define RIPPLES_STAGE_NAME and
// RIPPLES_STAGE_ATTRIBUTES before including it.
#include "ripples/splash/automaton.hpp"

#include <Eigen/Core>

namespace ripples::splash {

namespace {
// 1/k for the Poisson recursion: a multiplication instead of a division per term.
struct Reciprocals {
    double value[1024];
    constexpr Reciprocals() : value{} {
        for (int k = 1; k < 1024; ++k) value[k] = 1.0 / k;
    }
};
constexpr Reciprocals kReciprocal{};
constexpr int kUnrolled = 8;  // Poisson terms evaluated for every event; P(N >= 8) < 1e-4 at mean 1.5

// Poisson by inversion, N = number of partial sums below u (they increase): the first kUnrolled
// terms for every event, the tail only where u lies beyond them. first_term = e^-mean; tail_term
// and tail_sum are n doubles of scratch.
RIPPLES_STAGE_ATTRIBUTES inline void poisson_counts(const double* u_count, const double* means,
                                                    const double* first_term, int* ejecta, double* tail_term,
                                                    double* tail_sum, std::size_t n) {
    for (std::size_t j = 0; j < n; ++j) {
        const double u = u_count[j], mean = means[j];
        double term = first_term[j], sum = term;
        int count = 0;
#pragma GCC unroll 8
        for (int k = 1; k <= kUnrolled; ++k) {
            count += u > sum;
            term *= mean * kReciprocal.value[k];
            sum += term;
        }
        ejecta[j] = count;
        tail_term[j] = term;
        tail_sum[j] = sum;
    }
    for (std::size_t j = 0; j < n; ++j) {
        if (ejecta[j] < kUnrolled) continue;
        const double u = u_count[j], mean = means[j];
        double term = tail_term[j], sum = tail_sum[j];
        int count = kUnrolled;
        while (u > sum && count < 1023) {
            ++count;
            term *= mean * kReciprocal.value[count];
            sum += term;
            if (term < 1e-300 && sum < u) break;  // rounding guard at the far tail
        }
        ejecta[j] = count;
    }
}

// The ejecta of n <= Batch landings: Poisson counts of the given means, and two lags each in units of
// the mean lag (exponential, or the mean itself for LagShape::delta).
template <int Batch>
RIPPLES_STAGE_ATTRIBUTES inline void draw_ejecta(LagShape shape, const double* u_count,
                                                 const double* uniform0, const double* uniform1,
                                                 const double* mean, int* ejecta, double* lag0, double* lag1,
                                                 std::size_t n) {
    using Array = Eigen::Map<Eigen::ArrayXd>;
    using ConstArray = Eigen::Map<const Eigen::ArrayXd>;
    const auto m = static_cast<Eigen::Index>(n);
    double first_term[Batch], tail_term[Batch], tail_sum[Batch];
    Array(first_term, m) = (-ConstArray(mean, m)).exp();
    if (shape == LagShape::exponential) {
        Array(lag0, m) = -ConstArray(uniform0, m).log();
        Array(lag1, m) = -ConstArray(uniform1, m).log();
    } else {
        Array(lag0, m).setOnes();
        Array(lag1, m).setOnes();
    }
    poisson_counts(u_count, mean, first_term, ejecta, tail_term, tail_sum, n);
}
}  // namespace

RIPPLES_STAGE_ATTRIBUTES void Automaton::RIPPLES_STAGE_NAME(std::size_t n) {
    Staged& s = staged_;
    double cot[kBatch], u_count[kBatch], uniform[2][kBatch];
    const std::size_t ring = queue_.size() - 1;
    for (std::size_t j = 0; j < n; ++j) {
        const std::uint64_t e = events_ + j;
        const std::uint64_t base = e & ~static_cast<std::uint64_t>(kBatch - 1);
        if (base != batch_base_) {
            stream_.blocks<kBatch>(base, 0, batch_);
            batch_base_ = base;
        }
        const int i = static_cast<int>(e - base);
        const Hop hop = tables_->sample_hop(to_unit(batch_[0][i]));
        s.l0[j] = hop.length;
        cot[j] = hop.cot_theta;
        u_count[j] = to_unit(batch_[1][i]);
        uniform[0][j] = to_unit(batch_[2][i]);
        uniform[1][j] = to_unit(batch_[3][i]);
        s.x_up[j] = queue_[(head_ + j) & ring];
    }
    if (surface_ == Surface::linear) {
        bool near[kBatch];
#ifdef RIPPLES_STAGE_LANDING_SIMD
        const landing::Isa isa = landing::in_use();
        const landing::Lattice bed{seen_.data() + kPad, dx_, inv_dx_, length_, inv_length_};
        const std::size_t done = landing::near(isa, bed, s.x_up, s.l0, cot, s.l, near, n);  // whole vectors
#else
        const std::size_t done = 0;
#endif
        for (std::size_t j = done; j < n; ++j) near[j] = land_near(s.x_up[j], s.l0[j], cot[j], s.l[j]);
#ifdef RIPPLES_STAGE_LANDING_SIMD
        int far[kBatch];
        std::size_t count = 0;
        for (std::size_t j = 0; j < n; ++j) {
            far[count] = static_cast<int>(j);
            count += !near[j];
        }
        bool found[kBatch];
        if (count > 0) landing::window(isa, bed, kWindow, s.x_up, s.l0, cot, s.l, far, found, count);
        for (std::size_t g = 0; g < count; ++g)
            if (!found[g]) s.l[far[g]] = land_linear(s.x_up[far[g]], s.l0[far[g]], cot[far[g]]);
#else
        for (std::size_t j = 0; j < n; ++j)
            if (!near[j]) s.l[j] = land_linear(s.x_up[j], s.l0[j], cot[j]);
#endif
    } else {
        for (std::size_t j = 0; j < n; ++j) s.l[j] = land(s.x_up[j], s.l0[j], cot[j]);
    }
    for (std::size_t j = 0; j < n; ++j) {
        s.x_down[j] = wrap(s.x_up[j] + s.l[j]);
        double n_up;
        tables_->ejection(s.l[j], n_up, s.eps_mean[j]);
        s.mean[j] = f_ * n_up;
    }
    draw_ejecta<kBatch>(tables_->lag_shape(), u_count, uniform[0], uniform[1], s.mean, s.ejecta, s.lag[0],
                        s.lag[1], n);
}

}  // namespace ripples::splash
