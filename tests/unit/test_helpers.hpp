// Shared helpers for the unit tests: adaptive GSL quadrature of the laws, for checks that
// must not reuse the code under test; and the path of the shipped params files.
#pragma once

#include "ripples/transport_laws.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <functional>
#include <memory>
#include <string>

namespace ripples::test {

inline std::string params_path(const std::string& name) {
    return std::string(RIPPLES_SOURCE_DIR) + "/params/" + name;
}

// \int_lo^hi f dl by GSL QAGS (or QAGIU for hi = inf), relative tolerance 1e-11.
inline double integrate(const std::function<double(double)>& f, double lo, double hi) {
    gsl_set_error_handler_off();  // a QAGS round-off warning must not abort the test binary
    std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
        gsl_integration_workspace_alloc(4000), &gsl_integration_workspace_free);
    gsl_function F;
    F.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
    F.params = const_cast<std::function<double(double)>*>(&f);
    double result = 0, err = 0;
    if (std::isinf(hi))
        gsl_integration_qagiu(&F, lo, 0.0, 1e-11, 4000, ws.get(), &result, &err);
    else
        gsl_integration_qags(&F, lo, hi, 0.0, 1e-11, 4000, ws.get(), &result, &err);
    return result;
}

// Flat-bed average <f> = \int f P0 dl, split at decades so QAGS sees the power law near l_min.
inline double average(const TransportLaws& laws, const std::function<double(double)>& f) {
    double lo = laws.support_lower();
    const double hi = laws.support_upper();
    double sum = 0;
    if (lo == 0) {
        sum += integrate([&](double l) { return f(l) * laws.hop_length_pdf(l); }, 0.0, 1e-3);
        lo = 1e-3;
    }
    for (double a = lo; a < hi; a *= 10) {
        const double b = std::min(hi, a * 10);
        sum += integrate([&](double l) { return f(l) * laws.hop_length_pdf(l); }, a,
                         std::isinf(hi) && b > 1e6 ? INFINITY : b);
        if (std::isinf(hi) && b > 1e6) break;
    }
    return sum;
}

}  // namespace ripples::test
