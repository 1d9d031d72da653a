#include "branching_model.hpp"

namespace ripples::calibrate {

void decluster(Declustering::State& s, std::vector<double>& ejecta, std::vector<double>& lag_sum) {
    s.fitted = std::make_unique<BranchingModel>(s.bin_of, s.bins, s.window, s.area, s.parents.size());
    for (int iteration = 0; iteration < 59; ++iteration)
        s.fitted->iterate(s.parents, nullptr, nullptr, nullptr);
    ejecta.assign(s.bin_of.size(), 0.0);
    lag_sum.assign(s.bin_of.size(), 0.0);
    s.fitted->iterate(s.parents, nullptr, &ejecta, &lag_sum);
}

// A resample moves the fitted model little: 10 iterations from it (the change after them is below
// the resamples' spread).
void Declustering::relink(const std::function<double(double)>& weight, std::vector<double>& linked,
                          std::vector<double>& lag_sum) const {
    const State& s = *state_;
    std::vector<double> impact_weight(s.impact_time.size()), liftoff_weight(s.liftoff_time.size());
    for (std::size_t i = 0; i < impact_weight.size(); ++i) impact_weight[i] = weight(s.impact_time[i]);
    double total = 0;
    for (std::size_t j = 0; j < liftoff_weight.size(); ++j)
        total += liftoff_weight[j] = weight(s.liftoff_time[j]);
    BranchingModel model = *s.fitted;
    model.weigh_impacts(&impact_weight);
    model.scale_area(liftoff_weight.empty() ? 1.0 : total / static_cast<double>(liftoff_weight.size()));
    for (int iteration = 0; iteration < 10; ++iteration)
        model.iterate(s.parents, &liftoff_weight, nullptr, nullptr);
    std::vector<double> ejecta(s.bin_of.size(), 0.0), lags(s.bin_of.size(), 0.0);
    model.iterate(s.parents, nullptr, &ejecta, &lags);
    linked = s.rebound_linked;
    lag_sum = s.rebound_lag;
    for (std::size_t i = 0; i < s.impact_index.size(); ++i) {
        if (s.impact_index[i] < 0) continue;
        const auto k = static_cast<std::size_t>(s.impact_index[i]);
        linked[k] += ejecta[i];
        lag_sum[k] += lags[i];
    }
}

}  // namespace ripples::calibrate
