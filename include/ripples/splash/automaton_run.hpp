// The event loop of the splash automaton (a template, so observers inline). Included by automaton.hpp.
#pragma once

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

// Poisson(mean) by inversion from one uniform; ejecta counts are small (mean n_up <~ 20).
inline int poisson(double u, double mean) {
    double p = std::exp(-mean), cdf = p;
    int n = 0;
    while (u > cdf && n < 1023) {
        ++n;
        p *= mean * kReciprocal.value[n];
        cdf += p;
        if (p < 1e-300 && cdf < u) break;  // rounding guard at the far tail
    }
    return n;
}
}  // namespace detail

inline const Block& Automaton::random_block() {
    const std::uint64_t base = events_ & ~static_cast<std::uint64_t>(kBatch - 1);
    if (base != batch_base_) {
        stream_.blocks<kBatch>(base, 0, batch_);
        batch_base_ = base;
    }
    const int i = static_cast<int>(events_ - base);
    current_ = {batch_[0][i], batch_[1][i], batch_[2][i], batch_[3][i]};
    return current_;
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
        const Block& r = random_block();
        const Hop hop = tables_.sample_hop(to_unit(r[0]));
        const double l = surface_ == Surface::linear ? land_linear(x_up, hop.length, hop.cot_theta)
                                                     : land(x_up, hop.length, hop.cot_theta);
        const double x_down = wrap(x_up + l);
        deposit(cell_of(x_down));
        double n_up, eps_mean;
        tables_.ejection(l, n_up, eps_mean);
        const int ejecta = detail::poisson(to_unit(r[1]), f * n_up);
        Block extra{};
        for (int j = 0; j < ejecta; ++j) {
            std::uint32_t bits;
            if (j < 2) {
                bits = r[2 + j];
            } else {
                if ((j - 2) % 4 == 0) extra = stream_.block(events_, 1 + (j - 2) / 4);
                bits = extra[(j - 2) % 4];
            }
            const double eps = tables_.lag_shape() == LagShape::exponential ? -eps_mean * std::log(to_unit(bits)) : eps_mean;
            const double x_new = wrap(x_down + eps);
            erode(cell_of(x_new));
            push(x_new);
            observer.ejected(x_down, eps, eps_mean);
        }
        observer.landed(x_up, hop.length, l, ejecta, f * n_up);
        time_ += dt_;
        ++events_;
    }
}

}  // namespace ripples::splash
