#include "ripples/calibrate/mean_law.hpp"

#include "ripples/error.hpp"

#include <Eigen/Dense>
#include <gsl/gsl_fit.h>

#include <cmath>

namespace ripples::calibrate {

MeanLaw fit_mean_law(const std::vector<double>& l, const std::vector<double>& mean, const std::vector<double>& count,
                     double min_count, const std::string& what) {
    std::vector<double> x, m, n, log_m;
    for (std::size_t b = 0; b < l.size(); ++b) {
        if (!(count[b] >= min_count) || !(mean[b] > 0) || !std::isfinite(mean[b])) continue;
        x.push_back(std::log(l[b]));
        m.push_back(mean[b]);
        n.push_back(count[b]);
        log_m.push_back(std::log(mean[b]));
    }
    if (x.size() < 2)
        throw InputError("calibrate: fewer than two bins of " + what + " with " + std::to_string(static_cast<int>(min_count)) +
                         " events or more and a positive mean measured to --bin-max-error; need more events (or a larger "
                         "--bin-max-error)");
    // start: the weighted straight line through ln m_b
    double c0, c1, v00, v01, v11, chi2;
    gsl_fit_wlinear(x.data(), 1, n.data(), 1, log_m.data(), 1, x.size(), &c0, &c1, &v00, &v01, &v11, &chi2);
    // The equations are the stationary point of Q = sum n_b (m_b / f_b + ln f_b), convex in (ln a, gamma) for
    // positive means: Newton's steps, halved until Q falls.
    auto objective = [&](const Eigen::Vector2d& t) {
        double q = 0;
        for (std::size_t b = 0; b < x.size(); ++b) {
            const double eta = t[0] + t[1] * x[b];
            q += n[b] * (m[b] * std::exp(-eta) + eta);
        }
        return q;
    };
    Eigen::Vector2d theta(c0, c1);
    double q = objective(theta);
    for (int it = 0; it < 100 && std::isfinite(q); ++it) {
        Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
        Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
        for (std::size_t b = 0; b < x.size(); ++b) {
            const double r = m[b] * std::exp(-(theta[0] + theta[1] * x[b]));
            const Eigen::Vector2d g(1, x[b]);
            gradient += n[b] * (1 - r) * g;
            hessian += n[b] * r * g * g.transpose();
        }
        const Eigen::Vector2d step = -hessian.ldlt().solve(gradient);
        if (!step.allFinite()) break;
        // Q is a sum of terms of order n_b: its rounding leaves (ln a, gamma) uncertain at about 1e-8
        const double size = step.norm() / (1 + theta.norm());
        if (size < 1e-8) return {std::exp(theta[0]), theta[1]};
        double scale = 1, q_next = objective(theta + step);
        while (!(q_next <= q) && scale > 1e-9) {
            scale /= 2;
            q_next = objective(theta + scale * step);
        }
        if (!(q_next <= q) || scale < 1e-6) {  // no step lowers Q: at its minimum to rounding, or stuck far from it
            if (size < 1e-5) return {std::exp(theta[0]), theta[1]};
            break;
        }
        theta += scale * step;
        q = q_next;
    }
    throw InputError("calibrate: the power-law fit of " + what + " did not converge; need more events");
}

}  // namespace ripples::calibrate
