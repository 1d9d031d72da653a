// The branching model of declustered linking (measure.hpp): each lift-off that is not a rebound
// came from one of the impacts in its window or from a background, with probabilities refitted
// by expectation-maximisation. Internal to the calibration.
#pragma once

#include "ripples/calibrate/measure.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace ripples::calibrate {

struct Candidate {
    std::size_t impact;  // index into the impacts of the window (all impacts, complete hops or not)
    double lag, delay;
};

// Expectation-maximisation of the branching model: a lift-off (not a rebound) at lag eps and delay
// tau after impact i came from it at rate n(b_i) g_b(eps) h(tau), or from the background at rate
// mu; b_i the hop-length bin of the impact (one more bin for impacts that end no complete hop),
// g_b (one per bin: the lag depends on the hop) and h histograms over the window.
class BranchingModel {
public:
    BranchingModel(const std::vector<int>& bin_of, std::size_t bins, const LinkWindow& w, double area,
                   std::size_t liftoffs)
        : bin_of_(bin_of),
          bins_(bins),
          w_(w),
          area_(area),
          u_max_(std::asinh(w.dx / kA)),
          du_(2 * u_max_ / kLagBins),
          width_(kLagBins),
          n_(bins, 1.0),
          h_(kDelayBins, 1.0 / w.dt),
          g_(bins, std::vector<double>(kLagBins, 1.0 / (2 * w.dx))),
          per_bin_(bins, 0.0),
          mu_(static_cast<double>(liftoffs) / area) {
        for (int i = 0; i < kLagBins; ++i)
            width_[i] = kA * (std::sinh(-u_max_ + (i + 1) * du_) - std::sinh(-u_max_ + i * du_));
        for (const int b : bin_of) per_bin_[static_cast<std::size_t>(b)] += 1;
    }

    // A resample's record is `factor` times as long as the measured one (the background's area).
    void scale_area(double factor) { area_ *= factor; }

    // Count impact i weight[i] times in the rates per bin (a bootstrap resample); null: once.
    void weigh_impacts(const std::vector<double>* weight) {
        std::fill(per_bin_.begin(), per_bin_.end(), 0.0);
        for (std::size_t i = 0; i < bin_of_.size(); ++i)
            per_bin_[static_cast<std::size_t>(bin_of_[i])] += weight ? (*weight)[i] : 1.0;
    }

    // One iteration, lift-off j counted weight[j] times (null: once); with `ejecta`, each impact's
    // expected ejecta and lag sum under the model as it stood (every lift-off counted once).
    void iterate(const std::vector<std::vector<Candidate>>& parents, const std::vector<double>* weight,
                 std::vector<double>* ejecta, std::vector<double>* lag_sum) {
        std::vector<double> n_new(bins_, 0.0), h_new(kDelayBins, 0.0);
        std::vector<std::vector<double>> g_new(bins_, std::vector<double>(kLagBins, 0.0));
        double background = 0;
        for (std::size_t j = 0; j < parents.size(); ++j) {
            const auto& cands = parents[j];
            const double wj = weight ? (*weight)[j] : 1.0;
            if (wj == 0 && !ejecta) continue;
            prob_.resize(cands.size());
            double total = mu_;
            for (std::size_t c = 0; c < cands.size(); ++c) {
                const Candidate& k = cands[c];
                const auto b = static_cast<std::size_t>(bin_of_[k.impact]);
                prob_[c] = n_[b] * g_[b][lag_bin(k.lag)] * h_[delay_bin(k.delay)];
                total += prob_[c];
            }
            background += wj * mu_ / total;
            for (std::size_t c = 0; c < cands.size(); ++c) {
                const Candidate& k = cands[c];
                const double p = prob_[c] / total;
                const auto b = static_cast<std::size_t>(bin_of_[k.impact]);
                n_new[b] += wj * p;
                g_new[b][lag_bin(k.lag)] += wj * p;
                h_new[delay_bin(k.delay)] += wj * p;
                if (ejecta) {
                    (*ejecta)[k.impact] += p;
                    (*lag_sum)[k.impact] += p * k.lag;
                }
            }
        }
        update(n_new, g_new, h_new, background);
    }

private:
    // Lag bins uniform in asinh(lag / a): a tenth of a d wide near zero, where the ejecta land
    // (a lag density resolved more coarsely than eps(l) varies cannot tell an impact's own ejecta
    // from a neighbour's, and shares them out, flattening eps(l)), wider towards the window's edge.
    static constexpr int kLagBins = 40, kDelayBins = 20;
    static constexpr double kA = 0.25;

    std::size_t lag_bin(double lag) const {
        return static_cast<std::size_t>(
            std::clamp(static_cast<int>((std::asinh(lag / kA) + u_max_) / du_), 0, kLagBins - 1));
    }
    std::size_t delay_bin(double delay) const {
        return static_cast<std::size_t>(
            std::min(kDelayBins - 1, static_cast<int>(delay / w_.dt * kDelayBins)));
    }

    void update(const std::vector<double>& n_new, const std::vector<std::vector<double>>& g_new,
                const std::vector<double>& h_new, double background) {
        double hs = 0;
        for (double v : h_new) hs += v;
        for (std::size_t b = 0; b < bins_; ++b) {
            n_[b] = per_bin_[b] > 0 ? n_new[b] / per_bin_[b] : 0.0;
            double gs = 0;
            for (double v : g_new[b]) gs += v;
            for (int i = 0; i < kLagBins; ++i) g_[b][i] = gs > 0 ? g_new[b][i] / gs / width_[i] : 0.0;
        }
        for (int i = 0; i < kDelayBins; ++i) h_[i] = hs > 0 ? h_new[i] / hs * kDelayBins / w_.dt : 0.0;
        mu_ = std::max(background, 1e-9) / area_;
    }

    const std::vector<int>& bin_of_;
    const std::size_t bins_;
    const LinkWindow& w_;
    double area_;
    const double u_max_, du_;
    std::vector<double> width_, n_, h_;
    std::vector<std::vector<double>> g_;
    std::vector<double> per_bin_, prob_;
    double mu_;
};

// The declustered linking as measured, kept so that a bootstrap resample refits the model with its
// own lift-offs and impacts (the attribution's uncertainty is then part of the errors).
struct Declustering::State {
    std::vector<int> bin_of;  // per impact in time order: its hop bin
    std::size_t bins = 0;
    std::vector<std::vector<Candidate>> parents;  // per non-rebound lift-off: the impacts in its window
    std::vector<double> liftoff_time, impact_time;
    std::vector<long> impact_index;  // per impact in time order: index into impacts (-1: none)
    std::vector<double> rebound_linked, rebound_lag;  // per measured impact: its rebound, known exactly
    LinkWindow window;
    double area = 0;
    std::unique_ptr<BranchingModel> fitted;  // on all the events, after decluster()
};

// Fits the model (60 iterations) and gives each impact in time order its expected ejecta and lag sum.
void decluster(Declustering::State& s, std::vector<double>& ejecta, std::vector<double>& lag_sum);

}  // namespace ripples::calibrate
