#include "ripples/math/filon_legendre.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_legendre.h>

#include <cmath>
#include <memory>
#include <stdexcept>

namespace ripples::math {

FilonLegendre::FilonLegendre(int nodes) : nodes_(nodes), t_(nodes), w_(nodes), basis_(nodes * nodes) {
    if (nodes < 2 || nodes > 40) throw std::invalid_argument("FilonLegendre: nodes must be in [2, 40]");
    std::unique_ptr<gsl_integration_glfixed_table, decltype(&gsl_integration_glfixed_table_free)> table(
        gsl_integration_glfixed_table_alloc(nodes), &gsl_integration_glfixed_table_free);
    for (int q = 0; q < nodes; ++q) gsl_integration_glfixed_point(-1.0, 1.0, q, &t_[q], &w_[q], table.get());
    std::vector<double> p(nodes);
    for (int q = 0; q < nodes; ++q) {
        gsl_sf_legendre_Pl_array(nodes - 1, t_[q], p.data());
        for (int j = 0; j < nodes; ++j) {
            const double sign = ((j / 2) % 2 == 0) ? 1.0 : -1.0;
            basis_[j * nodes + q] = (2 * j + 1) * w_[q] * p[j] * sign;
        }
    }
    // Exact moments of the Lagrange basis by a 40-point rule (exact to degree 79 >= nodes-1+55).
    std::unique_ptr<gsl_integration_glfixed_table, decltype(&gsl_integration_glfixed_table_free)> fine(
        gsl_integration_glfixed_table_alloc(40), &gsl_integration_glfixed_table_free);
    taylor_.assign(kTaylorTerms * nodes, 0.0);
    for (int i = 0; i < 40; ++i) {
        double x, wx;
        gsl_integration_glfixed_point(-1.0, 1.0, i, &x, &wx, fine.get());
        for (int q = 0; q < nodes; ++q) {
            double lagrange = 1.0;
            for (int r = 0; r < nodes; ++r)
                if (r != q) lagrange *= (x - t_[r]) / (t_[q] - t_[r]);
            double term = wx * lagrange;  // x^m / m! accumulated
            for (int m = 0; m < kTaylorTerms; ++m) {
                const double sign = ((m / 2) % 2 == 0) ? 1.0 : -1.0;
                taylor_[m * nodes + q] += sign * term;
                term *= x / (m + 1);
            }
        }
    }
}

void FilonLegendre::oscillatory_weights(double w, std::complex<double>* out) const {
    if (w > kTaylorReach) return bessel_weights(w, out);
    // (-i w)^m = (-1)^{floor(m/2)} w^m for even m, and -i (-1)^{floor(m/2)} w^m for odd m.
    double re[40] = {}, im[40] = {};
    double power = 1.0, size = 1.0;  // w^m and w^m / m!
    for (int m = 0; m < kTaylorTerms && size > 1e-17; ++m) {
        const double* row = &taylor_[m * nodes_];
        double* acc = (m % 2 == 0) ? re : im;
        for (int q = 0; q < nodes_; ++q) acc[q] += power * row[q];
        power *= w;
        size *= w / (m + 1);
    }
    for (int q = 0; q < nodes_; ++q) out[q] = {re[q], -im[q]};
}

void FilonLegendre::bessel_weights(double w, std::complex<double>* out) const {
    // (-i)^j = (-1)^{floor(j/2)} for even j, -i (-1)^{floor(j/2)} for odd j.
    if (w == 0.0) {
        for (int q = 0; q < nodes_; ++q) out[q] = w_[q];
        return;
    }
    double bessel[40];
    if (w >= nodes_) {
        // Upward recurrence j_{n+1} = (2n+1)/w j_n - j_{n-1} is stable for n < w; ten times
        // cheaper than gsl_sf_bessel_jl_array (~400 ns) in this hot loop. Checked against GSL in tests.
        const double s = std::sin(w), c = std::cos(w);
        bessel[0] = s / w;
        bessel[1] = (s / w - c) / w;
        for (int n = 1; n + 1 < nodes_; ++n) bessel[n + 1] = (2 * n + 1) / w * bessel[n] - bessel[n - 1];
    } else {
        gsl_sf_bessel_jl_array(nodes_ - 1, w, bessel);  // Steed's variant drifts to 1e-9 by w ~ 3000
    }
    for (int q = 0; q < nodes_; ++q) {
        double re = 0.0, im = 0.0;
        for (int j = 0; j < nodes_; j += 2) re += basis_[j * nodes_ + q] * bessel[j];
        for (int j = 1; j < nodes_; j += 2) im -= basis_[j * nodes_ + q] * bessel[j];
        out[q] = {re, im};
    }
}

}  // namespace ripples::math
