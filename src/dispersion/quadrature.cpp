#include "ripples/dispersion/quadrature.hpp"

#include <algorithm>
#include <cmath>

namespace ripples::dispersion {

namespace {

// Widest ratio b/a of a panel near the shortest hop: l^beta on [a, 3a] is resolved to
// ~1e-10 by 10 Gauss nodes (its singularity at 0 lies well outside the panel).
constexpr double kPanelRatio = 3.0;
// Where the support is unbounded, stop at 45 mu: e^{-45} ~ 3e-20 of P0's scale.
constexpr double kTailDecays = 45.0;
// Where it starts at l = 0, the panels stop at 1e-12 mu and the rest is a power-law end.
constexpr double kInnerCut = 1e-12;

std::vector<double> panel_breaks(const TransportLaws& laws) {
    const double decay = laws.decay_length();
    double lo = laws.support_lower();
    double hi = laws.support_upper();
    if (!std::isfinite(hi)) hi = lo + kTailDecays * decay;
    if (lo == 0.0) lo = kInnerCut * decay;
    std::vector<double> fixed{lo};
    for (double x : laws.knots())
        if (x > lo && x < hi) fixed.push_back(x);
    fixed.push_back(hi);
    const double widest = decay > 0 ? 0.5 * decay : INFINITY;
    std::vector<double> breaks{lo};
    for (std::size_t j = 1; j < fixed.size(); ++j) {
        const double b = fixed[j];
        for (double x = fixed[j - 1]; x < b;) {
            double next = std::min({b, x * kPanelRatio, x + widest});
            if (b - next < 0.1 * (next - x)) next = b;  // no sliver panels
            breaks.push_back(next);
            x = next;
        }
    }
    return breaks;
}

}  // namespace

QuadratureIntegrator::QuadratureIntegrator(const TransportLaws& laws, LagModel lag, int nodes_per_panel)
    : lag_model_(lag), rule_(nodes_per_panel) {
    auto node_at = [&laws](double l) {
        Node x;
        x.l = l;
        x.P0 = laws.hop_length_pdf(l);
        x.tP0 = laws.cot_impact_angle(l) * x.P0;
        x.n = laws.replacement_capacity(l);
        x.n_slope = laws.replacement_capacity_slope(l);
        x.eps = laws.mean_lag(l);
        x.eps_slope = laws.mean_lag_slope(l);
        return x;
    };
    const std::vector<double> breaks = panel_breaks(laws);
    const int q = rule_.nodes();
    for (std::size_t j = 0; j + 1 < breaks.size(); ++j) {
        const double m = 0.5 * (breaks[j] + breaks[j + 1]), h = 0.5 * (breaks[j + 1] - breaks[j]);
        mid_.push_back(m);
        half_.push_back(h);
        for (int n = 0; n < q; ++n) {
            const Node x = node_at(m + h * rule_.abscissae()[n]);
            nodes_.push_back(x);
            const double amp[kAmplitudes] = {x.P0,
                                             x.tP0,
                                             x.n * x.P0,
                                             x.n * x.eps * x.P0,
                                             x.n * x.tP0,
                                             x.n * x.eps * x.tP0,
                                             x.n_slope * x.tP0,
                                             (x.n_slope * x.eps + x.n * x.eps_slope) * x.tP0};
            for (int a = 0; a < kAmplitudes; ++a) {
                amplitudes_.push_back(amp[a]);
                plain_[a] += h * rule_.weights()[n] * amp[a];
            }
        }
    }
    if (laws.support_lower() == 0.0) {
        end_correction_ = true;
        end_a_ = node_at(breaks.front());
        end_b_ = node_at(0.5 * breaks.front());
    }
}

LagTransform QuadratureIntegrator::lag(double k, const Node& x) const {
    switch (lag_model_) {
        case LagModel::first_order:
            return {complex(1.0, -k * x.eps), complex(0.0, -k * x.eps_slope)};
        case LagModel::exponential:
            return lag_transform(LagShape::exponential, k, x.eps, x.eps_slope);
        case LagModel::fixed:
            return lag_transform(LagShape::fixed, k, x.eps, x.eps_slope);
    }
    return {};
}

ModeIntegrals QuadratureIntegrator::at(double k) const {
    ModeIntegrals I = lag_model_ == LagModel::first_order ? first_order(k) : exact_lag(k);
    if (end_correction_) add_end_correction(k, I);
    return I;
}

ModeIntegrals QuadratureIntegrator::first_order(double k) const {
    const int q = rule_.nodes();
    complex W[40];
    double last_h = -1;
    complex A[kAmplitudes] = {};
    for (std::size_t p = 0; p < mid_.size(); ++p) {
        const double h = half_[p];
        if (h != last_h) {  // equal-width panels share their Filon weights
            rule_.oscillatory_weights(k * h, W);
            last_h = h;
        }
        const complex phase = h * std::polar(1.0, -k * mid_[p]);
        const double* amp = &amplitudes_[p * q * kAmplitudes];
        complex sum[kAmplitudes] = {};
        for (int n = 0; n < q; ++n)
            for (int a = 0; a < kAmplitudes; ++a) sum[a] += amp[n * kAmplitudes + a] * W[n];
        for (int a = 0; a < kAmplitudes; ++a) A[a] += phase * sum[a];
    }
    const complex ik(0.0, k);
    auto L_type = [&](int a) { return A[a] - plain_[a]; };  // \int amplitude (e^{-ikl} - 1)
    return {A[0], L_type(1), A[2] - ik * A[3], L_type(4) - ik * L_type(5), L_type(6) - ik * L_type(7)};
}

ModeIntegrals QuadratureIntegrator::exact_lag(double k) const {
    const int q = rule_.nodes();
    const auto& w = rule_.weights();
    complex W[40];
    double last_h = -1;
    complex P0t = 0, Losc = 0, J = 0, I1osc = 0, I1 = 0, I2osc = 0, I2 = 0;
    for (std::size_t p = 0; p < mid_.size(); ++p) {
        const double h = half_[p];
        if (h != last_h) {
            rule_.oscillatory_weights(k * h, W);
            last_h = h;
        }
        const complex phase = h * std::polar(1.0, -k * mid_[p]);
        complex sp = 0, sL = 0, sJ = 0, s1 = 0, s1p = 0, s2 = 0, s2p = 0;
        const Node* x = &nodes_[p * q];
        for (int n = 0; n < q; ++n) {
            const LagTransform chi = lag(k, x[n]);
            const complex nt = x[n].n * chi.value;                                   // n~
            const complex nt_slope = x[n].n_slope * chi.value + x[n].n * chi.slope;  // n~'
            sp += x[n].P0 * W[n];
            sL += x[n].tP0 * W[n];
            sJ += nt * x[n].P0 * W[n];
            s1 += nt * x[n].tP0 * W[n];
            s1p += nt * x[n].tP0 * w[n];
            s2 += nt_slope * x[n].tP0 * W[n];
            s2p += nt_slope * x[n].tP0 * w[n];
        }
        P0t += phase * sp;
        Losc += phase * sL;
        J += phase * sJ;
        I1osc += phase * s1;
        I1 += h * s1p;
        I2osc += phase * s2;
        I2 += h * s2p;
    }
    return {P0t, Losc - plain_[1], J, I1osc - I1, I2osc - I2};
}

void QuadratureIntegrator::add_end_correction(double k, ModeIntegrals& I) const {
    // Below the first panel every integrand is a power law C l^{b-1}: its exponent is read off
    // two points, \int_0^a A dl = A(a) a / b, and \int_0^a A (e^{-ikl} - 1) dl ~ -ik A(a) a^2/(b+1).
    const double a = end_a_.l;
    auto amplitudes = [&](const Node& x, complex out[5]) {
        const LagTransform chi = lag(k, x);
        const complex nt = x.n * chi.value, nts = x.n_slope * chi.value + x.n * chi.slope;
        out[0] = x.P0;
        out[1] = x.tP0;
        out[2] = nt * x.P0;
        out[3] = nt * x.tP0;
        out[4] = nts * x.tP0;
    };
    complex A[5], B[5];
    amplitudes(end_a_, A);
    amplitudes(end_b_, B);
    auto exponent = [](complex fa, complex fb) { return 1.0 + std::log2(std::abs(fa) / std::abs(fb)); };
    auto plain = [&](int j) {
        const double b = exponent(A[j], B[j]);
        return b > 0 && std::isfinite(b) ? A[j] * a / b : complex(0.0);
    };
    auto diff = [&](int j) {
        const double b = exponent(A[j], B[j]);
        return b > -1 && std::isfinite(b) ? complex(0.0, -k) * A[j] * a * a / (b + 1) : complex(0.0);
    };
    I.P0_tilde += plain(0);
    I.L_mean += diff(1);
    I.J += plain(2);
    I.I1 += diff(3);
    I.I2 += diff(4);
}

}  // namespace ripples::dispersion
