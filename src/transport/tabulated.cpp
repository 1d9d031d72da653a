// Tabulated transport laws: values on an l grid, interpolated piecewise-cubically (GSL's
// monotone Steffen scheme, so no overshoot) in ln l, and in ln f where a column is positive:
// power-law-like columns are then reproduced exactly between knots. P0 vanishes outside the
// grid; the other columns are held at their end values there.
#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/math/gsl_setup.hpp"
#include "form.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_interp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <sstream>

namespace ripples {
namespace {

class Column {
public:
    Column(const std::vector<double>& log_l, const std::vector<double>& values)
        : log_l_(log_l),
          log_values_(std::all_of(values.begin(), values.end(), [](double v) { return v > 0; })) {
        y_.resize(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) y_[i] = log_values_ ? std::log(values[i]) : values[i];
        interp_.reset(gsl_interp_alloc(gsl_interp_steffen, y_.size()));
        gsl_interp_init(interp_.get(), log_l_.data(), y_.data(), y_.size());
    }
    double value(double l) const {
        const double y = gsl_interp_eval(interp_.get(), log_l_.data(), y_.data(), clamp(l), nullptr);
        return log_values_ ? std::exp(y) : y;
    }
    double slope(double l) const {
        const double x = std::log(l);
        if (x <= log_l_.front() || x >= log_l_.back()) return 0.0;
        const double dy = gsl_interp_eval_deriv(interp_.get(), log_l_.data(), y_.data(), x, nullptr);
        return (log_values_ ? value(l) : 1.0) * dy / l;
    }

private:
    double clamp(double l) const { return std::clamp(std::log(l), log_l_.front(), log_l_.back()); }
    struct Free {
        void operator()(gsl_interp* p) const { gsl_interp_free(p); }
    };
    const std::vector<double>& log_l_;
    bool log_values_;
    std::vector<double> y_;
    std::unique_ptr<gsl_interp, Free> interp_;
};

void check_column(const std::vector<double>& v, std::size_t n, const std::string& key,
                  const std::function<bool(double)>& ok, const std::string& allowed) {
    if (v.size() != n)
        throw InputError(key, key + ": has " + std::to_string(v.size()) + " values, table.l has " +
                                  std::to_string(n) + "; every column needs one value per hop length");
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(v[i]) || !ok(v[i]))
            throw InputError(key,
                             key + "[" + std::to_string(i) + "] = " + io::show_number(v[i]) + ": " + allowed);
}

class TabulatedForm final : public TransportLaws::Form {
public:
    explicit TabulatedForm(const TransportTable& t) : t_(t) {
        const std::size_t n = t_.l.size();
        if (n < 3)
            throw InputError("table.l", "table.l: " + std::to_string(n) + " hop lengths; need at least 3");
        for (std::size_t i = 0; i < n; ++i) {
            if (!std::isfinite(t_.l[i]) || t_.l[i] <= 0)
                throw InputError("table.l", "table.l[" + std::to_string(i) +
                                                "] = " + io::show_number(t_.l[i]) +
                                                ": hop lengths must be finite and > 0 (in d)");
            if (i > 0 && !(t_.l[i] > t_.l[i - 1]))
                throw InputError("table.l", "table.l[" + std::to_string(i) +
                                                "] = " + io::show_number(t_.l[i]) +
                                                ": hop lengths must be strictly increasing");
        }
        check_column(
            t_.P0, n, "table.P0", [](double v) { return v >= 0; }, "must be >= 0");
        check_column(
            t_.n_up, n, "table.n_up", [](double v) { return v >= 0; }, "must be >= 0");
        check_column(
            t_.eps, n, "table.eps", [](double) { return true; }, "must be finite (in d)");
        check_column(
            t_.cot_theta, n, "table.cot_theta", [](double v) { return v > 0; }, "must be > 0");
        if (!t_.count.empty())
            check_column(
                t_.count, n, "table.count", [](double v) { return v >= 0; }, "must be >= 0");

        log_l_.resize(n);
        for (std::size_t i = 0; i < n; ++i) log_l_[i] = std::log(t_.l[i]);
        P0_ = std::make_unique<Column>(log_l_, t_.P0);
        n_up_ = std::make_unique<Column>(log_l_, t_.n_up);
        eps_ = std::make_unique<Column>(log_l_, t_.eps);
        cot_ = std::make_unique<Column>(log_l_, t_.cot_theta);

        p0_scale_ = 1.0;
        n_scale_ = 1.0;
        const double mass = integrate([this](double l) { return P0(l); });
        if (!(mass > 0))
            throw InputError("table.P0", "table.P0: all zero; the hop-length distribution needs mass");
        p0_scale_ = 1.0 / mass;
        const double mean_n = integrate([this](double l) { return P0(l) * n_up(l); });
        if (!(mean_n > 0))
            throw InputError("table.n_up", "table.n_up: <n_up> = 0; the replacement capacity needs ejecta");
        n_scale_ = 1.0 / mean_n;

        FlatBedMoments& m = moments;
        m.raw_mean_replacement = mean_n;
        m.mean_hop = integrate([this](double l) { return l * P0(l); });
        m.mean_lag = integrate([this](double l) { return eps(l) * P0(l); });
        m.mean_cot_theta = integrate([this](double l) { return cot_theta(l) * P0(l); });
        m.mean_cot_theta_n = integrate([this](double l) { return cot_theta(l) * n_up(l) * P0(l); });
        m.eps_theta = integrate([this](double l) { return eps(l) * cot_theta(l) * n_up(l) * P0(l); }) /
                      m.mean_cot_theta_n;
    }

    double P0(double l) const override {
        return (l < t_.l.front() || l > t_.l.back()) ? 0.0 : p0_scale_ * P0_->value(l);
    }
    double n_up(double l) const override { return n_scale_ * n_up_->value(l); }
    double n_up_slope(double l) const override { return n_scale_ * n_up_->slope(l); }
    double eps(double l) const override { return eps_->value(l); }
    double eps_slope(double l) const override { return eps_->slope(l); }
    double cot_theta(double l) const override { return cot_->value(l); }
    double lower() const override { return t_.l.front(); }
    double upper() const override { return t_.l.back(); }
    double decay() const override { return 0.0; }
    const std::vector<double>& knots() const override { return t_.l; }
    const TransportTable* table() const override { return &t_; }

private:
    // 10-point Gauss-Legendre on every knot interval: exact enough for the smooth interpolant.
    double integrate(const std::function<double(double)>& f) const {
        std::unique_ptr<gsl_integration_glfixed_table, decltype(&gsl_integration_glfixed_table_free)> table(
            gsl_integration_glfixed_table_alloc(10), &gsl_integration_glfixed_table_free);
        gsl_function F;
        F.function = [](double x, void* p) {
            return (*static_cast<const std::function<double(double)>*>(p))(x);
        };
        F.params = const_cast<std::function<double(double)>*>(&f);
        double sum = 0;
        for (std::size_t i = 0; i + 1 < t_.l.size(); ++i)
            sum += gsl_integration_glfixed(&F, t_.l[i], t_.l[i + 1], table.get());
        return sum;
    }

    TransportTable t_;
    std::vector<double> log_l_;
    std::unique_ptr<Column> P0_, n_up_, eps_, cot_;
    double p0_scale_ = 1, n_scale_ = 1;
};

}  // namespace

TransportLaws TransportLaws::tabulated(const TransportTable& t, LagShape lag) {
    math::quiet_gsl_errors();
    return TransportLaws(std::make_shared<TabulatedForm>(t), lag);
}

}  // namespace ripples
