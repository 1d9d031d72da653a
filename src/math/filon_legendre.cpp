#include "ripples/math/filon_legendre.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>
#include <gsl/gsl_sf_legendre.h>

#include <memory>
#include <stdexcept>

namespace ripples::math {

FilonLegendre::FilonLegendre(int nodes)
    : nodes_(nodes), t_(nodes), w_(nodes), basis_(nodes * nodes) {
    if (nodes < 2 || nodes > 40) throw std::invalid_argument("FilonLegendre: nodes must be in [2, 40]");
    std::unique_ptr<gsl_integration_glfixed_table, decltype(&gsl_integration_glfixed_table_free)> table(
        gsl_integration_glfixed_table_alloc(nodes), &gsl_integration_glfixed_table_free);
    for (int q = 0; q < nodes; ++q)
        gsl_integration_glfixed_point(-1.0, 1.0, q, &t_[q], &w_[q], table.get());
    std::vector<double> p(nodes);
    for (int q = 0; q < nodes; ++q) {
        gsl_sf_legendre_Pl_array(nodes - 1, t_[q], p.data());
        for (int j = 0; j < nodes; ++j) {
            const double sign = ((j / 2) % 2 == 0) ? 1.0 : -1.0;
            basis_[j * nodes + q] = (2 * j + 1) * w_[q] * p[j] * sign;
        }
    }
}

void FilonLegendre::oscillatory_weights(double w, std::complex<double>* out) const {
    // (-i)^j = (-1)^{floor(j/2)} for even j, -i (-1)^{floor(j/2)} for odd j.
    if (w == 0.0) {
        for (int q = 0; q < nodes_; ++q) out[q] = w_[q];
        return;
    }
    double bessel[40];
    gsl_sf_bessel_jl_array(nodes_ - 1, w, bessel);  // Steed's variant drifts to 1e-9 by w ~ 3000
    for (int q = 0; q < nodes_; ++q) {
        double re = 0.0, im = 0.0;
        for (int j = 0; j < nodes_; j += 2) re += basis_[j * nodes_ + q] * bessel[j];
        for (int j = 1; j < nodes_; j += 2) im -= basis_[j * nodes_ + q] * bessel[j];
        out[q] = {re, im};
    }
}

}  // namespace ripples::math
