// Power-law transport laws, Methods eq. (P0) and (nup, eps, cot0).
#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/math/gsl_setup.hpp"
#include "form.hpp"

#include "ripples/math/power_moment.hpp"

#include <cmath>
#include <sstream>

namespace ripples {
namespace {

void require(bool ok, const std::string& key, double value, const std::string& allowed) {
    if (!ok) throw InputError(key, key + " = " + io::show_number(value) + ": " + allowed);
}

class PowerLawForm final : public TransportLaws::Form {
public:
    explicit PowerLawForm(const PowerLawTransport& p) : p_(p) {
        validate();
        norm_ = moment(p_.alpha);
        mean_l_gamma_n_ = moment(p_.alpha + p_.gamma_n) / norm_;
        FlatBedMoments& m = moments;
        m.mean_hop = moment(p_.alpha + 1) / norm_;
        m.mean_lag = p_.eps_1d * moment(p_.alpha + p_.gamma_eps) / norm_;
        m.mean_cot_theta = p_.cot_theta_1d * moment(p_.alpha + p_.gamma_theta) / norm_;
        m.mean_cot_theta_n =
            p_.cot_theta_1d * moment(p_.alpha + p_.gamma_n + p_.gamma_theta) / (norm_ * mean_l_gamma_n_);
        m.eps_theta = p_.eps_1d * moment(p_.alpha + p_.gamma_n + p_.gamma_eps + p_.gamma_theta) /
                      moment(p_.alpha + p_.gamma_n + p_.gamma_theta);
        m.raw_mean_replacement = 1.0;
        for (double v : {norm_, mean_l_gamma_n_, m.mean_hop, m.mean_lag, m.mean_cot_theta, m.mean_cot_theta_n,
                         m.eps_theta})
            if (!std::isfinite(v) || v < 0)
                throw InputError("transport", "transport: the moments of these power laws overflow (mu = " +
                                                  io::show_number(p_.mu) +
                                                  ", exponents too large); use smaller mu or exponents");
    }

    double P0(double l) const override {
        return l < p_.l_min ? 0.0 : std::pow(l, p_.alpha - 1) * std::exp(-l / p_.mu) / norm_;
    }
    double n_up(double l) const override { return std::pow(l, p_.gamma_n) / mean_l_gamma_n_; }
    double n_up_slope(double l) const override { return p_.gamma_n * n_up(l) / l; }
    double eps(double l) const override { return p_.eps_1d * std::pow(l, p_.gamma_eps); }
    double eps_slope(double l) const override { return p_.gamma_eps * eps(l) / l; }
    double cot_theta(double l) const override { return p_.cot_theta_1d * std::pow(l, p_.gamma_theta); }
    double lower() const override { return p_.l_min; }
    double upper() const override { return INFINITY; }
    double decay() const override { return p_.mu; }
    const std::vector<double>& knots() const override { return no_knots_; }
    const PowerLawTransport* power_law() const override { return &p_; }

    // \int_{l_min}^inf l^{a-1} e^{-l/mu} dl = mu^a Gamma(a, l_min/mu). Not GSL's gamma_inc: for
    // a < 0 it is off by up to ~4e-4 relative at small x (measured against quadrature,
    // tests/unit/test_power_moment).
    double moment(double a) const { return math::power_moment(a, 1.0 / p_.mu, p_.l_min).real(); }

private:
    void validate() const {
        const struct {
            const char* key;
            double v;
        } all[] = {{"transport.mu", p_.mu},
                   {"transport.alpha", p_.alpha},
                   {"transport.l_min", p_.l_min},
                   {"transport.gamma_n", p_.gamma_n},
                   {"transport.gamma_eps", p_.gamma_eps},
                   {"transport.eps_1d", p_.eps_1d},
                   {"transport.gamma_theta", p_.gamma_theta},
                   {"transport.cot_theta_1d", p_.cot_theta_1d}};
        for (const auto& e : all) require(std::isfinite(e.v), e.key, e.v, "must be a finite number");
        require(p_.mu > 0 && p_.mu <= 1e7, "transport.mu", p_.mu,
                "the hop-length cut-off must be > 0 and at most 1e7 d");
        require(p_.l_min >= 0, "transport.l_min", p_.l_min, "the shortest hop must be >= 0 (in d)");
        require(p_.l_min < p_.mu * 700, "transport.l_min", p_.l_min,
                "must be far below 700 mu (no hops left)");
        require(p_.alpha > 0 || p_.l_min > 0, "transport.l_min", p_.l_min,
                "must be > 0 when alpha <= 0 (alpha = " + io::show_number(p_.alpha) +
                    "): P0 ~ l^(alpha-1) is not normalisable at l -> 0; the paper uses l_min = 0.1");
        require(p_.eps_1d >= 0 && p_.eps_1d <= 1e4, "transport.eps_1d", p_.eps_1d,
                "the mean lag at 1 d must lie in [0, 1e4] d (downwind)");
        require(p_.cot_theta_1d > 0 && p_.cot_theta_1d <= 1e4, "transport.cot_theta_1d", p_.cot_theta_1d,
                "must be > 0 and at most 1e4");
        for (const auto& e : all)
            if (e.key != std::string("transport.mu") && e.key != std::string("transport.l_min") &&
                e.key != std::string("transport.eps_1d") && e.key != std::string("transport.cot_theta_1d"))
                require(std::abs(e.v) <= 10, e.key, e.v, "exponents must lie in [-10, 10]");
        if (p_.l_min > 0) return;
        // With l_min = 0 every moment \int l^{a-1} e^{-l/mu} dl needs a > 0 (Methods: the averages
        // of n_up, eps and cot theta, and the flux integrals of SI eq. Fup).
        const struct {
            const char* what;
            double a;
            const char* key;
        } sums[] = {
            {"<n_up> = <l^gamma_n>", p_.alpha + p_.gamma_n, "transport.gamma_n"},
            {"<eps>", p_.alpha + p_.gamma_eps, "transport.gamma_eps"},
            {"<cot theta>", p_.alpha + p_.gamma_theta, "transport.gamma_theta"},
            {"<cot theta>_n", p_.alpha + p_.gamma_n + p_.gamma_theta, "transport.gamma_theta"},
            {"<eps cot theta>_n", p_.alpha + p_.gamma_n + p_.gamma_eps + p_.gamma_theta,
             "transport.gamma_eps"},
            {"<eps n_up>", p_.alpha + p_.gamma_n + p_.gamma_eps, "transport.gamma_eps"},
        };
        for (const auto& s : sums)
            if (!(s.a > 0))
                throw InputError(s.key,
                                 std::string(s.key) + ": with l_min = 0 the moment " + s.what +
                                     " diverges at l -> 0 (alpha + exponents = " + io::show_number(s.a) +
                                     " must be > 0); raise the exponents or set l_min > 0");
    }

    PowerLawTransport p_;
    double norm_ = 1, mean_l_gamma_n_ = 1;
    std::vector<double> no_knots_;
};

}  // namespace

TransportLaws TransportLaws::power_law(const PowerLawTransport& p, LagShape lag) {
    math::quiet_gsl_errors();
    return TransportLaws(std::make_shared<PowerLawForm>(p), lag);
}

}  // namespace ripples
