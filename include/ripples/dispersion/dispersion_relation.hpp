// Linear stability of the flat bed (SI "Linear Instability"): the complex growth rate
//
//   Omega/(k phi0) = (P0~ - 1) F_up - i <L>                                  SI eq. Omega(k)
//   rho_n F_up = -i \int n~ L P0 dl + k^{-1} \int n~' L P0 dl                 SI eq. Fup
//   rho_n = 1 - \int n~ P0 e^{-ikl} dl,  L(l) = cot theta (e^{-ikl} - 1)      SI eq. L
//
// with P0~ = \int P0 e^{-ikl} dl and n~ = \int n_eps(eps|l) e^{-ik eps} d eps the lag
// transform: n_up (1 - i k eps) to first order (Methods), or exact for a lag shape.
// sigma = Re Omega, c = -Im Omega / k. Units: k in 1/d, sigma in phi0/d, c in phi0.
#pragma once

#include "ripples/transport_laws.hpp"

#include <complex>
#include <memory>

namespace ripples::dispersion {

using complex = std::complex<double>;

enum class LagModel {
    first_order,  // n~ = n_up (1 - i k eps): the paper's expansion (default)
    exponential,  // exact transform of an exponential lag distribution of mean eps
    fixed,        // exact transform of a lag of exactly eps
};
enum class Model {
    full,           // Lester et al.: hop changes dl = cot theta dZ and the impact-ejection lag
    salton_repton,  // Anderson (1987), SI eq. Omega salt-rep: F_up = i <cot theta>_n, no lag
};
enum class Method {
    automatic,    // closed form where it exists (power laws, first-order lag), else quadrature
    closed_form,  // incomplete gamma functions of complex argument
    quadrature,   // Filon-Legendre panels, any laws and any lag model
};

LagModel lag_model_from_string(const std::string&);  // throw InputError
Model model_from_string(const std::string&);
std::string to_string(LagModel);
std::string to_string(Model);

// The five integrals over hop lengths that the dispersion relation is made of, at one k.
struct ModeIntegrals {
    complex P0_tilde;  // \int P0 e^{-ikl}
    complex L_mean;    // <L> = \int L P0
    complex J;         // \int n~ P0 e^{-ikl}        (rho_n = 1 - J)
    complex I1;        // \int n~ L P0
    complex I2;        // \int (d n~/dl) L P0
};

struct Mode {
    double lambda = 0, k = 0;
    double sigma = 0;         // growth rate (phi0/d)
    double c = 0;             // propagation speed (phi0), > 0 downwind
    complex omega_over_kphi;  // Omega/(k phi0)
    complex flux_up;          // F_up = phi_up^ / (phi0 k Z^), SI eq. def of F mod rates
    complex flux_down;        // F_down = F_up + Omega/(k phi0)
};

// Source of ModeIntegrals; one per evaluation method.
class ModeIntegrator {
public:
    virtual ~ModeIntegrator() = default;
    virtual ModeIntegrals at(double k) const = 0;
};

// Omega/(k phi0) and the flux modulations from the integrals: the one place the
// dispersion formula is written.
Mode combine(double k, const ModeIntegrals& I, Model model, double mean_cot_theta_n);

struct Options {
    LagModel lag = LagModel::first_order;
    Model model = Model::full;
    Method method = Method::automatic;
};

class DispersionRelation {
public:
    DispersionRelation(const TransportLaws& laws, Options options = {});
    Mode at_wavelength(double lambda) const;  // lambda in d, > 0
    Mode at_wavenumber(double k) const;       // k in 1/d, > 0
    const TransportLaws& laws() const { return laws_; }
    const Options& options() const { return options_; }
    Method method() const { return method_; }  // the one chosen

private:
    TransportLaws laws_;
    Options options_;
    Method method_;
    std::shared_ptr<const ModeIntegrator> integrator_;
};

}  // namespace ripples::dispersion
