// What a sweep evaluates at each point: the analytic dispersion relation, or the splash
// automaton. Both report mean_hop, lambda_max, sigma_max, c_at_lambda_max, lambda_marginal,
// eps_theta; the splash engine adds their standard errors.
#pragma once

#include "ripples/dispersion/dispersion_relation.hpp"
#include "ripples/dispersion/summary.hpp"
#include "ripples/io/params.hpp"
#include "ripples/splash/automaton.hpp"
#include "ripples/sweep/runner.hpp"

#include <string>
#include <vector>

namespace ripples::sweep {

struct EngineSpec {
    std::vector<std::string> columns;
    Engine evaluate;
};

EngineSpec analytic_engine(io::LawsForm form, dispersion::Options options, dispersion::SearchRange range);

// The automaton grows modes at lambda_max of the analytic relation (exponential lag) times
// 0.7, 1 and 1.4; lambda_max and sigma_max come from the parabola through ln lambda, c from
// its interpolation, lambda_marginal from a sign change if one is bracketed; standard errors
// by propagating the ensemble errors (Monte Carlo, 400 draws).
struct SplashSweep {
    int members = 8;
    double slope = 0.02;
    splash::Settings settings;  // resolution and seed; the point index decorrelates points
};
EngineSpec splash_engine(io::LawsForm form, SplashSweep options);

}  // namespace ripples::sweep
