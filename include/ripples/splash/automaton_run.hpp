// The event loop of the splash automaton (a template, so observers inline). Included by automaton.hpp.
#pragma once

#include "ripples/splash/fast_math.hpp"

namespace ripples::splash {

namespace detail {
// 1/n for the Poisson recursion: a multiplication instead of a division per step.
struct Reciprocals {
    double value[1024];
    constexpr Reciprocals() : value{} {
        for (int n = 1; n < 1024; ++n) value[n] = 1.0 / n;
    }
};
inline constexpr Reciprocals kReciprocal{};
}  // namespace detail

inline int Automaton::draw_index() {
    const std::uint64_t base = events_ & ~static_cast<std::uint64_t>(EventDraws::size - 1);
    if (base != draws_base_) [[unlikely]] {
        draw_events(stream_, tables_, base, draws_);
        draws_base_ = base;
    }
    return static_cast<int>(events_ - base);
}

// One grain leaves the bed at x_down + eps if `take`; otherwise the same work is done with a zero
// weight (no branch on take in the arithmetic, see run()).
template <class Observer>
inline void Automaton::eject(double x_down, double eps, double eps_mean, bool take, Observer& observer) {
    const double x_new = wrap(x_down + eps);
    const int c = cell_of(x_new);
    if (!frozen_) {
        count_[c] -= take;
        if (tracking_) mode_sum_ -= phase_[c] * static_cast<double>(take);
        // an unchanged cell (take = 0) satisfies the repose limit already
        if (repose_quanta_ && too_low(c)) [[unlikely]]
            relax(c);
    }
    if (queue_size_ + 1 >= queue_.size()) [[unlikely]]
        grow_queue();
    queue_[(head_ + queue_size_) & (queue_.size() - 1)] = x_new;
    queue_size_ += take;
    if (take) observer.ejected(x_down, eps, eps_mean);
}

template <class Observer>
void Automaton::run(std::uint64_t count, Observer&& observer) {
    for (std::uint64_t e = 0; e < count; ++e) {
        if (queue_size_ == 0) {  // floor of the regulation: re-seed one grain anywhere
            const double x = to_unit(stream_.block(events_, 7)[0]) * length_;
            erode(cell_of(x));
            push(x);
        }
        const double f = static_cast<double>(target_) / static_cast<double>(queue_size_);
        const double x_up = pop();
        const int slot = draw_index();
        const double l0 = draws_.hop_length[slot], cot = draws_.cot_theta[slot];
        const double l = surface_ == Surface::linear ? land_fast(x_up, l0, cot) : land(x_up, l0, cot);
        const double x_down = wrap(x_up + l);
        deposit(cell_of(x_down));
        double n_up, eps_mean;
        tables_.ejection(l, n_up, eps_mean);
        // N ~ Poisson(f n_up) by inversion from one uniform. Its outcome is known only at the end
        // of the landing's dependency chain, so a branch on it would stall the pipeline at almost
        // every landing: N <= 2 (~92 % for means near 1) is decided by comparisons and its two
        // candidate ejecta are always computed and committed with a 0/1 weight; only N > 2 loops.
        const double mean = f * n_up, u = draws_.poisson_u[slot];
        const bool exponential = tables_.lag_shape() == LagShape::exponential;
        const double p0 = fast::exp_neg(mean), p1 = p0 * mean, p2 = p1 * (mean * 0.5);
        const double c0 = p0, c1 = c0 + p1, c2 = c1 + p2;
        const int first = (u > c0) + (u > c1);
        eject(x_down, exponential ? eps_mean * draws_.unit_lag[0][slot] : eps_mean, eps_mean, first > 0, observer);
        eject(x_down, exponential ? eps_mean * draws_.unit_lag[1][slot] : eps_mean, eps_mean, first > 1, observer);
        int ejecta = first;
        if (u > c2) [[unlikely]] {
            double p = p2, cdf = c2;
            Block extra{};
            while (u > cdf && ejecta < 1023) {
                if ((ejecta - 2) % 4 == 0) extra = stream_.block(events_, 1 + (ejecta - 2) / 4);
                const std::uint32_t bits = extra[(ejecta - 2) % 4];
                ++ejecta;
                p *= mean * detail::kReciprocal.value[ejecta];
                cdf += p;
                eject(x_down, exponential ? eps_mean * fast::neg_log(to_unit(bits)) : eps_mean, eps_mean, true, observer);
                if (p < 1e-300 && cdf < u) break;  // rounding guard at the far tail
            }
        }
        observer.landed(x_up, l0, l, ejecta, mean);
        time_ += dt_;
        ++events_;
    }
}

}  // namespace ripples::splash
