#include "ripples/dispersion/dispersion_relation.hpp"

#include "ripples/dispersion/closed_form.hpp"
#include "ripples/dispersion/quadrature.hpp"
#include "ripples/error.hpp"

#include <cmath>
#include <sstream>

namespace ripples::dispersion {

LagModel lag_model_from_string(const std::string& s) {
    if (s == "first-order") return LagModel::first_order;
    if (s == "exponential") return LagModel::exponential;
    if (s == "fixed") return LagModel::fixed;
    throw InputError("--lag", "--lag " + s + ": allowed are first-order, exponential, fixed");
}
Model model_from_string(const std::string& s) {
    if (s == "full") return Model::full;
    if (s == "salton-repton") return Model::salton_repton;
    throw InputError("--model", "--model " + s + ": allowed are full, salton-repton");
}
std::string to_string(LagModel m) {
    switch (m) {
        case LagModel::first_order:
            return "first-order";
        case LagModel::exponential:
            return "exponential";
        case LagModel::fixed:
            return "fixed";
    }
    return "?";
}
std::string to_string(Model m) { return m == Model::full ? "full" : "salton-repton"; }

Mode combine(double k, const ModeIntegrals& I, Model model, double mean_cot_theta_n) {
    const complex i(0.0, 1.0);
    Mode m;
    m.k = k;
    m.lambda = 2 * M_PI / k;
    if (model == Model::full) {
        m.flux_up = (-i * I.I1 + I.I2 / k) / (1.0 - I.J);                   // SI eq. Fup
        m.omega_over_kphi = (I.P0_tilde - 1.0) * m.flux_up - i * I.L_mean;  // SI eq. Omega(k)
    } else {
        // Salton rain focused on upwind faces, ejecta with no lag: phi_up ~ dZ/dx, F_up = i C;
        // C = <cot theta>_n, the SI's scale of the marginal modulation F_* ~ i <cot theta>.
        m.flux_up = i * mean_cot_theta_n;
        m.omega_over_kphi = (I.P0_tilde - 1.0) * m.flux_up;  // SI eq. Omega salt-rep
    }
    m.flux_down = m.flux_up + m.omega_over_kphi;
    m.sigma = k * m.omega_over_kphi.real();
    m.c = -m.omega_over_kphi.imag();
    return m;
}

DispersionRelation::DispersionRelation(const TransportLaws& laws, Options options)
    : laws_(laws), options_(options) {
    const PowerLawTransport* p = laws_.power_law_params();
    const bool closed_possible = p != nullptr && options_.lag == LagModel::first_order;
    method_ = options_.method;
    if (method_ == Method::automatic) method_ = closed_possible ? Method::closed_form : Method::quadrature;
    if (method_ == Method::closed_form && !closed_possible)
        throw InputError("--method",
                         std::string("--method closed-form: needs power-law laws and --lag first-order") +
                             (p ? "" : " (these laws are tabulated)"));
    if (method_ == Method::closed_form)
        integrator_ = std::make_shared<ClosedFormIntegrator>(*p);
    else
        integrator_ = std::make_shared<QuadratureIntegrator>(laws_, options_.lag);
}

Mode DispersionRelation::at_wavenumber(double k) const {
    if (!(k > 0) || !std::isfinite(k)) {
        std::ostringstream s;
        s << "wavenumber k = " << k << ": must be a finite number > 0 (in 1/d)";
        throw InputError("k", s.str());
    }
    return combine(k, integrator_->at(k), options_.model, laws_.moments().mean_cot_theta_n);
}

Mode DispersionRelation::at_wavelength(double lambda) const {
    if (!(lambda > 0) || !std::isfinite(lambda)) {
        std::ostringstream s;
        s << "lambda = " << lambda << ": wavelengths must be finite and > 0 (in d)";
        throw InputError("lambda", s.str());
    }
    Mode m = at_wavenumber(2 * M_PI / lambda);
    m.lambda = lambda;
    return m;
}

}  // namespace ripples::dispersion
