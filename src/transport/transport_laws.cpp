#include "ripples/transport_laws.hpp"

#include "ripples/error.hpp"
#include "ripples/math/gsl_setup.hpp"
#include "form.hpp"

namespace ripples {

std::string to_string(LagShape s) {
    switch (s) {
        case LagShape::exponential:
            return "exponential";
        case LagShape::fixed:
            return "fixed";
    }
    return "?";
}

LagShape lag_shape_from_string(const std::string& s) {
    if (s == "exponential") return LagShape::exponential;
    if (s == "fixed") return LagShape::fixed;
    throw InputError("lag.shape", "lag.shape = \"" + s + "\": allowed are \"exponential\" and \"fixed\"");
}

double TransportLaws::hop_length_pdf(double l) const { return form_->P0(l); }
double TransportLaws::replacement_capacity(double l) const { return form_->n_up(l); }
double TransportLaws::replacement_capacity_slope(double l) const { return form_->n_up_slope(l); }
double TransportLaws::mean_lag(double l) const { return form_->eps(l); }
double TransportLaws::mean_lag_slope(double l) const { return form_->eps_slope(l); }
double TransportLaws::cot_impact_angle(double l) const { return form_->cot_theta(l); }
double TransportLaws::support_lower() const { return form_->lower(); }
double TransportLaws::support_upper() const { return form_->upper(); }
double TransportLaws::decay_length() const { return form_->decay(); }
const std::vector<double>& TransportLaws::knots() const { return form_->knots(); }
const FlatBedMoments& TransportLaws::moments() const { return form_->moments; }
const PowerLawTransport* TransportLaws::power_law_params() const { return form_->power_law(); }
const TransportTable* TransportLaws::table() const { return form_->table(); }

// exponential: chi = 1/(1 + i k eps); fixed: chi = e^{-i k eps}.
LagTransform lag_transform(LagShape shape, double k, double eps, double eps_slope) {
    const std::complex<double> ike(0.0, k * eps);
    const std::complex<double> d_ike(0.0, k * eps_slope);
    if (shape == LagShape::exponential) {
        const std::complex<double> chi = 1.0 / (1.0 + ike);
        return {chi, -d_ike * chi * chi};
    }
    const std::complex<double> chi = std::exp(-ike);
    return {chi, -d_ike * chi};
}

}  // namespace ripples
