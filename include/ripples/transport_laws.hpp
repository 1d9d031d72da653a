// TransportLaws: the flat-bed transport statistics that every part of ripples consumes
// (dispersion relation, splash automaton, sweeps) and that calibration produces.
// Lengths are in grain diameters d.
//
//   hop_length_pdf(l)          P0(l)          hop-length distribution, \int P0 dl = 1
//   replacement_capacity(l)    n_up(l)        ejecta + rebound per impact of a hop l, <n_up> = 1
//   mean_lag(l)                eps(l)         mean impact-ejection lag x_up - x_down
//   cot_impact_angle(l)        cot theta(l)   sets the geometric hop change dl = cot theta dZ
//   lag_shape()                n_eps(eps|l)/n_up(l), the lag distribution of mean eps(l)
//
// Two forms: the power laws of Methods (eq-methods: P0 and eq-methods: nup, eps, cot0) and
// tables on an l grid (what a calibration measures), interpolated in log-log space.
#pragma once

#include <complex>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace ripples {

// Methods eq. (P0) and (nup, eps, cot0):
//   P0 ~ l^{alpha-1} e^{-l/mu} on [l_min, inf),  n_up = l^{gamma_n} / <l^{gamma_n}>,
//   eps = eps_1d l^{gamma_eps},                 cot theta = cot_theta_1d l^{gamma_theta}.
struct PowerLawTransport {
    double mu = 0;            // cut-off of the hop-length distribution (d)
    double alpha = 0;         // deviation from P0 ~ 1/l
    double l_min = 0;         // shortest hop (d); the paper uses 0.1 for alpha <= 0 and 0 otherwise
    double gamma_n = 0;       // replacement-capacity exponent
    double gamma_eps = 0;     // lag exponent
    double eps_1d = 0;        // mean lag of a hop of 1 d (d)
    double gamma_theta = 0;   // impact-angle exponent
    double cot_theta_1d = 0;  // cot theta of a hop of 1 d
};

// Tabulated laws, values at hop lengths l (strictly increasing, > 0). P0 need not be
// normalised and n_up need not average to one: both are normalised on construction, and
// the raw <n_up> is kept in FlatBedMoments::raw_mean_replacement for reporting.
struct TransportTable {
    std::vector<double> l, P0, n_up, eps, cot_theta;
    std::vector<double> count;  // optional: events per bin, for provenance
};

// Shape of the lag distribution n_eps(eps|l)/n_up(l) at given mean eps(l).
enum class LagShape {
    exponential,  // (1/eps) e^{-x/eps} on x > 0, the default of the splash automaton
    fixed,        // every ejection exactly eps downwind
};
std::string to_string(LagShape);

// Characteristic function chi(k) = \int n_eps(x|l) e^{-ikx} dx / n_up(l) of a lag distribution
// of this shape and mean eps (SI: n~_eps = n_up chi), and its l-derivative given d eps/dl.
struct LagTransform {
    std::complex<double> value, slope;
};
LagTransform lag_transform(LagShape shape, double k, double eps, double eps_slope);
LagShape lag_shape_from_string(const std::string&);  // throws InputError

// Flat-bed averages <f> = \int f P0 dl and <f>_n = \int f n_up P0 dl.
struct FlatBedMoments {
    double mean_hop = 0;              // <l>
    double mean_lag = 0;              // <eps>
    double mean_cot_theta = 0;        // <cot theta>
    double mean_cot_theta_n = 0;      // <cot theta>_n
    double eps_theta = 0;             // <eps_theta>_n = <eps cot theta>_n / <cot theta>_n (Methods)
    double raw_mean_replacement = 1;  // <n_up> before normalisation (tables)
};

class TransportLaws {
public:
    // Validate and build; throw InputError naming the key, the value and what is allowed.
    static TransportLaws power_law(const PowerLawTransport& p, LagShape lag = LagShape::exponential);
    static TransportLaws tabulated(const TransportTable& t, LagShape lag = LagShape::exponential);

    double hop_length_pdf(double l) const;
    double replacement_capacity(double l) const;
    double replacement_capacity_slope(double l) const;  // d n_up / dl
    double mean_lag(double l) const;
    double mean_lag_slope(double l) const;  // d eps / dl
    double cot_impact_angle(double l) const;

    LagShape lag_shape() const { return lag_; }
    void set_lag_shape(LagShape s) { lag_ = s; }

    // Support of P0: [support_lower, support_upper]; upper is +inf for power laws.
    double support_lower() const;
    double support_upper() const;
    // Length over which P0 decays exponentially (mu), or 0 where there is none (tables).
    double decay_length() const;
    // Grid points where tabulated laws change their interpolating piece (empty for power laws).
    const std::vector<double>& knots() const;

    const FlatBedMoments& moments() const;
    const PowerLawTransport* power_law_params() const;  // null for tables
    const TransportTable* table() const;                // null for power laws

    class Form;  // implementation of one form

private:
    explicit TransportLaws(std::shared_ptr<const Form> form, LagShape lag)
        : form_(std::move(form)), lag_(lag) {}
    std::shared_ptr<const Form> form_;
    LagShape lag_;
};

}  // namespace ripples
