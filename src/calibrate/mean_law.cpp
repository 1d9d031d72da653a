#include "ripples/calibrate/mean_law.hpp"

#include "ripples/error.hpp"

#include <Eigen/Dense>
#include <gsl/gsl_fit.h>

#include <cmath>

namespace ripples::calibrate {

MeanLaw fit_mean_law(const std::vector<double>& l, const std::vector<double>& mean, const std::vector<double>& count,
                     double min_count) {
    std::vector<double> x, m, n, log_x, log_m, log_n;
    for (std::size_t b = 0; b < l.size(); ++b) {
        if (!(count[b] >= min_count) || !std::isfinite(mean[b])) continue;
        x.push_back(std::log(l[b]));
        m.push_back(mean[b]);
        n.push_back(count[b]);
        if (mean[b] > 0) {
            log_x.push_back(x.back());
            log_m.push_back(std::log(mean[b]));
            log_n.push_back(count[b]);
        }
    }
    if (log_x.size() < 2)
        throw InputError("calibrate: fewer than two populated bins for a power-law fit; need more events");
    // start: the weighted straight line through ln m_b
    double c0, c1, v00, v01, v11, chi2;
    gsl_fit_wlinear(log_x.data(), 1, log_n.data(), 1, log_m.data(), 1, log_x.size(), &c0, &c1, &v00, &v01, &v11, &chi2);
    Eigen::Vector2d theta(c0, c1);
    for (int it = 0; it < 100; ++it) {
        Eigen::Vector2d score = Eigen::Vector2d::Zero();
        Eigen::Matrix2d slope = Eigen::Matrix2d::Zero();  // minus the Jacobian of the score
        for (std::size_t b = 0; b < x.size(); ++b) {
            const double r = m[b] * std::exp(-(theta[0] + theta[1] * x[b]));
            const Eigen::Vector2d g(1, x[b]);
            score += n[b] * (r - 1) * g;
            slope += n[b] * r * g * g.transpose();
        }
        const Eigen::Vector2d step = slope.ldlt().solve(score);
        if (!step.allFinite() || slope.determinant() <= 0) break;
        theta += step;
        if (step.norm() < 1e-12 * (1 + theta.norm())) return {std::exp(theta[0]), theta[1]};
    }
    throw InputError("calibrate: the power-law fit of binned means did not converge; need more events");
}

}  // namespace ripples::calibrate
