// params/*.toml: the transport laws and their context, in a fixed schema that other tools
// (calibration, other DEMs) can write. Only [transport] is required:
//
//   [transport]  mu, alpha, l_min, gamma_n, gamma_eps, eps_1d, gamma_theta, cot_theta_1d  (lengths in d)
//   [lag]        shape = "exponential" | "fixed"
//   [planet]     name, density_ratio (rho_p/rho_f), galileo (Ga), shields (Theta), mean_cot_theta
//   [fit]        sigma_dem_over_pred; from calibration: <key>_stderr, mean_replacement, phi0, impacts,
//   mean_hop, mean_lag [table]      l, P0, n_up, eps, cot_theta, count  (arrays on a hop-length grid, d)
//   [replicates] mu, alpha, gamma_n, gamma_eps, eps_1d, gamma_theta, cot_theta_1d  (arrays of equal length:
//                the calibration's bootstrap refits; l_min is [transport]'s)
//   [provenance] source, command, version, date, note
//
// Unknown tables and keys are errors; every error names file:line:column, key and value.
#pragma once

#include "ripples/transport_laws.hpp"

#include <map>
#include <optional>
#include <string>
#include <string_view>

namespace ripples::io {

struct Planet {
    std::string name;
    std::optional<double> density_ratio, galileo, shields, mean_cot_theta;
};

enum class LawsForm { power_law, table };
LawsForm laws_form_from_string(const std::string&);  // "power-law" | "table"

struct Params {
    std::string source;  // file name, for messages and headers
    PowerLawTransport transport;
    std::optional<TransportTable> table;
    LagShape lag = LagShape::exponential;
    std::optional<Planet> planet;
    std::optional<double> sigma_dem_over_pred;
    std::map<std::string, double>
        fit_statistics;  // [fit] *_stderr, mean_replacement, phi0, ... from calibration
    std::vector<PowerLawTransport> replicates;  // [replicates]: bootstrap refits of [transport]
    std::map<std::string, std::string> provenance;
    std::map<std::string, std::string> locations;  // dotted key -> "file:line:col"

    // Build (and validate) the laws; errors carry the file position of the offending key.
    TransportLaws laws(LawsForm form = LawsForm::power_law) const;
    // Set a numeric key ("transport.mu", "planet.shields", "fit.sigma_dem_over_pred").
    void set_number(const std::string& key, double value);
    double get_number(const std::string& key) const;
};

Params load_params(const std::string& path);
Params parse_params(std::string_view text, const std::string& source);

}  // namespace ripples::io
