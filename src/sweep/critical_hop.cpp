#include "ripples/sweep/critical_hop.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>

namespace ripples::sweep {
namespace {

struct Data {
    std::vector<double> x, c;  // ln <l>, speed
    double fixed_exponent;
    bool exponent_free;
};

// Parameters: A, ln <l>_c, and gamma when free.
double exponent_of(const gsl_vector* p, const Data& d) {
    return d.exponent_free ? gsl_vector_get(p, 2) : d.fixed_exponent;
}

int residuals(const gsl_vector* p, void* data, gsl_vector* f) {
    const auto& d = *static_cast<Data*>(data);
    const double A = gsl_vector_get(p, 0), y = gsl_vector_get(p, 1), g = exponent_of(p, d);
    for (std::size_t i = 0; i < d.x.size(); ++i)
        gsl_vector_set(f, i, A * std::expm1(g * (d.x[i] - y)) - d.c[i]);
    return GSL_SUCCESS;
}

int jacobian(const gsl_vector* p, void* data, gsl_matrix* J) {
    const auto& d = *static_cast<Data*>(data);
    const double A = gsl_vector_get(p, 0), y = gsl_vector_get(p, 1), g = exponent_of(p, d);
    for (std::size_t i = 0; i < d.x.size(); ++i) {
        const double e = std::exp(g * (d.x[i] - y));
        gsl_matrix_set(J, i, 0, e - 1);
        gsl_matrix_set(J, i, 1, -A * g * e);
        if (d.exponent_free) gsl_matrix_set(J, i, 2, A * (d.x[i] - y) * e);
    }
    return GSL_SUCCESS;
}

std::optional<PowerLawFit> fit(Data d, double lc_guess) {
    const std::size_t np = d.exponent_free ? 3 : 2;
    if (d.x.size() < np + 1) return std::nullopt;
    gsl_multifit_nlinear_fdf fdf{};
    fdf.f = residuals;
    fdf.df = jacobian;
    fdf.n = d.x.size();
    fdf.p = np;
    fdf.params = &d;
    gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
    std::unique_ptr<gsl_multifit_nlinear_workspace, decltype(&gsl_multifit_nlinear_free)> w(
        gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, fdf.n, np), &gsl_multifit_nlinear_free);
    std::vector<double> start{1.0, std::log(lc_guess), d.fixed_exponent};
    // Amplitude guess from the largest |c|: c ~ A [(l/lc)^g - 1].
    double best = 0;
    for (std::size_t i = 0; i < d.x.size(); ++i) {
        const double shape = std::expm1(d.fixed_exponent * (d.x[i] - start[1]));
        if (std::abs(shape) > std::abs(best)) {
            best = shape;
            start[0] = d.c[i] / shape;
        }
    }
    gsl_vector_view p0 = gsl_vector_view_array(start.data(), np);
    gsl_multifit_nlinear_init(&p0.vector, &fdf, w.get());
    int info = 0;
    if (gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-12, nullptr, nullptr, &info, w.get()) !=
        GSL_SUCCESS)
        return std::nullopt;
    const gsl_vector* p = gsl_multifit_nlinear_position(w.get());
    PowerLawFit out;
    out.amplitude = gsl_vector_get(p, 0);
    out.mean_hop_critical = std::exp(gsl_vector_get(p, 1));
    out.exponent = exponent_of(p, d);
    double chi2 = 0;
    gsl_blas_ddot(gsl_multifit_nlinear_residual(w.get()), gsl_multifit_nlinear_residual(w.get()), &chi2);
    out.rms = std::sqrt(chi2 / d.x.size());
    if (!std::isfinite(out.rms)) return std::nullopt;
    return out;
}

}  // namespace

CriticalHop find_critical_hop(const std::vector<double>& mean_hop, const std::vector<double>& speed,
                              double fixed_exponent) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < mean_hop.size(); ++i)
        if (std::isfinite(mean_hop[i]) && mean_hop[i] > 0 && std::isfinite(speed[i])) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](auto a, auto b) { return mean_hop[a] < mean_hop[b]; });
    CriticalHop out;
    for (std::size_t j = 0; j + 1 < order.size(); ++j) {
        const double c0 = speed[order[j]], c1 = speed[order[j + 1]];
        if ((c0 < 0) != (c1 < 0)) {
            const double x0 = std::log(mean_hop[order[j]]), x1 = std::log(mean_hop[order[j + 1]]);
            out.mean_hop_critical = std::exp(x0 + (x1 - x0) * c0 / (c0 - c1));
            break;
        }
    }
    if (!out.mean_hop_critical) return out;
    Data d{{}, {}, fixed_exponent, false};
    for (std::size_t i : order) {
        d.x.push_back(std::log(mean_hop[i]));
        d.c.push_back(speed[i]);
    }
    out.fixed_exponent = fit(d, *out.mean_hop_critical);
    d.exponent_free = true;
    out.free_exponent = fit(d, *out.mean_hop_critical);
    return out;
}

}  // namespace ripples::sweep
