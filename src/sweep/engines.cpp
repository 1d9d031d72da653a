#include "ripples/sweep/engines.hpp"

#include "ripples/splash/growth.hpp"
#include "ripples/splash/theory.hpp"
#include "ripples/splash/rng.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace ripples::sweep {
namespace {
const std::vector<std::string> kColumns = {"mean_hop",        "lambda_max",      "sigma_max",
                                           "c_at_lambda_max", "lambda_marginal", "eps_theta"};
double value(std::optional<double> x) { return x ? *x : NAN; }

// Vertex of the parabola through (x_i, y_i), i = 0..2, and its value; c interpolated at it.
struct Peak {
    double x = NAN, y = NAN, c = NAN, root = NAN;
};
Peak parabola(const double x[3], const double y[3], const double c[3]) {
    // Lagrange form; vertex from the derivative.
    const double d0 = (x[0] - x[1]) * (x[0] - x[2]), d1 = (x[1] - x[0]) * (x[1] - x[2]),
                 d2 = (x[2] - x[0]) * (x[2] - x[1]);
    const double a = y[0] / d0 + y[1] / d1 + y[2] / d2;
    const double b = -(y[0] * (x[1] + x[2]) / d0 + y[1] * (x[0] + x[2]) / d1 + y[2] * (x[0] + x[1]) / d2);
    const double e = y[0] * x[1] * x[2] / d0 + y[1] * x[0] * x[2] / d1 + y[2] * x[0] * x[1] / d2;
    Peak p;
    if (!(a < 0)) return p;  // no maximum
    p.x = -b / (2 * a);
    p.y = e - b * b / (4 * a);
    auto lagrange = [&](const double v[3], double t) {
        return v[0] * (t - x[1]) * (t - x[2]) / d0 + v[1] * (t - x[0]) * (t - x[2]) / d1 +
               v[2] * (t - x[0]) * (t - x[1]) / d2;
    };
    p.c = lagrange(c, p.x);
    if (y[0] < 0 && y[1] > 0)
        p.root = x[0] + (x[1] - x[0]) * y[0] / (y[0] - y[1]);  // shortest unstable, bracketed
    return p;
}
}  // namespace

EngineSpec analytic_engine(io::LawsForm form, dispersion::Options options, dispersion::SearchRange range) {
    EngineSpec e;
    e.columns = kColumns;
    e.evaluate = [=](const io::Params& p, std::size_t) {
        const dispersion::DispersionRelation rel(p.laws(form), options);
        const dispersion::Summary s = dispersion::summarize(rel, range);
        return std::vector<double>{s.mean_hop,
                                   value(s.lambda_max),
                                   value(s.sigma_max),
                                   value(s.c_at_lambda_max),
                                   value(s.lambda_marginal),
                                   s.eps_theta};
    };
    return e;
}

namespace {
// Standard errors of the parabola's lambda_max, sigma_max, c(lambda_max) and lambda_marginal: the
// fit redone 400 times with the three measurements drawn from their (Gaussian) errors.
std::array<double, 4> peak_errors(const double x[3], const double s[3], const double se[3], const double c[3],
                                  const double ce[3], const splash::Stream& stream) {
    double acc[4] = {}, acc2[4] = {};
    int n[4] = {};
    for (int draw = 0; draw < 400; ++draw) {
        double ys[3], cs[3];
        for (int j = 0; j < 3; ++j) {
            const splash::Block b = stream.block(static_cast<std::uint64_t>(draw), 100 + j);
            const double r = std::sqrt(-2 * std::log(splash::to_unit(b[0])));
            ys[j] = s[j] + se[j] * r * std::cos(2 * M_PI * splash::to_unit(b[1]));
            cs[j] = c[j] + ce[j] * r * std::sin(2 * M_PI * splash::to_unit(b[1]));
        }
        const Peak q = parabola(x, ys, cs);
        const double v[4] = {std::exp(q.x), q.y, q.c, std::exp(q.root)};
        for (int k = 0; k < 4; ++k)
            if (std::isfinite(v[k])) {
                acc[k] += v[k];
                acc2[k] += v[k] * v[k];
                ++n[k];
            }
    }
    std::array<double, 4> err;
    for (int k = 0; k < 4; ++k)
        err[k] =
            n[k] > 10 ? std::sqrt(std::max(0.0, acc2[k] / n[k] - (acc[k] / n[k]) * (acc[k] / n[k]))) : NAN;
    return err;
}
}  // namespace

EngineSpec splash_engine(io::LawsForm form, SplashSweep o) {
    EngineSpec e;
    e.columns = kColumns;
    for (const char* c : {"lambda_max_err", "sigma_max_err", "c_at_lambda_max_err", "lambda_marginal_err"})
        e.columns.push_back(c);
    e.evaluate = [=](const io::Params& p, std::size_t index) {
        const TransportLaws laws = p.laws(form);
        const dispersion::Summary guide = dispersion::summarize(splash::matching_theory(laws));
        std::vector<double> out{laws.moments().mean_hop,  NAN, NAN, NAN, NAN,
                                laws.moments().eps_theta, NAN, NAN, NAN, NAN};
        if (!guide.lambda_max) return out;
        double x[3], s[3], se[3], c[3], ce[3];
        const double factors[3] = {0.7, 1.0, 1.4};
        for (int j = 0; j < 3; ++j) {
            splash::GrowthOptions g;
            g.lambda = *guide.lambda_max * factors[j];
            g.members = o.members;
            g.max_members = o.members;
            g.target_error = 0;  // a fixed ensemble per point: sweep costs stay predictable
            g.slope = o.slope;
            g.settings = o.settings;
            g.settings.seed =
                o.settings.seed ^ (0x9E3779B97F4A7C15ull * (index + 1)) ^ (std::uint64_t(j) << 56);
            g.threads = 1;  // the sweep runner parallelises over points
            const splash::GrowthResult r = splash::measure_growth(laws, g);
            x[j] = std::log(g.lambda);
            s[j] = r.sigma;
            se[j] = r.sigma_err;
            c[j] = r.c;
            ce[j] = r.c_err;
        }
        const Peak best = parabola(x, s, c);
        out[1] = std::exp(best.x);
        out[2] = best.y;
        out[3] = best.c;
        out[4] = std::exp(best.root);
        const std::array<double, 4> err =
            peak_errors(x, s, se, c, ce, splash::Stream(o.settings.seed, static_cast<std::uint32_t>(index)));
        std::copy(err.begin(), err.end(), out.begin() + 6);
        return out;
    };
    return e;
}

}  // namespace ripples::sweep
