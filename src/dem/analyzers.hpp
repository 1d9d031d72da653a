// The measurements of a DEM run (run.cpp's loop calls them; internal to src/dem), each with its
// own trigger, state, checkpoint section and writer, in the manner of HOOMD-blue's analyzers:
//   CrossingLog       after every chunk of steps: the crossings since the last call  -> events.csv
//   SurfaceSnapshots  every snapshot_interval: the coarse-grained Z(x)               -> surface.nc
//   TransportSampler  every surface_interval from average_after: grains in flight, mass flux,
//                     the load above each stress plane, u, tau_fluid, phi            -> wind.csv, stress.csv
//   ModeMeasurement   with the snapshots, on a sinusoidal bed: the bed mode Z^ at k, 2k, 3k and the
//                     impact and lift-off fluxes' components at k since the last snapshot -> mode.csv
//   ProgressReport    every 2 s of wall clock: done/total, rate, ETA on stderr
// A new measurement is one more of these: a trigger, fields(io) for the checkpoint, write().
#pragma once

#include "ripples/dem/run.hpp"
#include "ripples/dem/transport_load.hpp"
#include "ripples/io/output.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ripples::dem::analysis {

// What every writer needs: the run, the simulation at its end, the staging folder.
struct RunContext {
    const RunOptions& options;
    const Simulation& sim;
    std::string stage;
    io::Header header(
        const std::string& what) const;  // units, conditions, bed, contacts, wind, seed, command
};

// Fires on the steps that are multiples of `period` (the loop stops at each of them).
struct Every {
    std::uint64_t period = 1;
    bool operator()(std::uint64_t step) const { return step % period == 0; }
    std::uint64_t steps_to_next(std::uint64_t step) const { return period - step % period; }
};
Every every(double interval, double dt);  // at least one step

class CrossingLog {
public:
    void collect(Simulation& sim);
    const std::vector<calibrate::Crossing>& events() const { return events_; }
    template <class IO>
    void fields(IO& io) {
        io.array(events_);
    }
    void write(const RunContext& run) const;

private:
    std::vector<calibrate::Crossing> events_;
};

class SurfaceSnapshots {
public:
    explicit SurfaceSnapshots(Every trigger) : trigger_(trigger) {}
    Every trigger() const { return trigger_; }
    void sample(const Simulation& sim);
    template <class IO>
    void fields(IO& io) {
        io.array(t_);
        io.array(z_);
    }
    void write(const RunContext& run) const;

private:
    Every trigger_;
    std::vector<double> t_;
    std::vector<float> z_;
};

class TransportSampler {
public:
    TransportSampler(Every trigger, std::uint64_t first_step, std::size_t planes);
    Every trigger() const { return trigger_; }
    bool due(std::uint64_t step) const { return step >= first_step_ && trigger_(step); }
    void sample(const Simulation& sim, const RunOptions& o);
    template <class IO>
    void fields(IO& io) {
        io.scalar(samples_);
        io.scalar(in_flight_);
        io.scalar(flux_);
        io.scalar(start_);
        io.array(u_);
        io.array(tau_);
        io.array(phi_);
        io.array(plane_start_);
        io.array(contact_start_);
        io.array(weight_above_);
        io.scalar(surface_sum_);
        io.array(u_start_);
        io.array(phi_start_);
        io.array(grains_start_);
    }
    void summarise(RunSummary& s, double length) const;  // moving grains, mass flux, mean surface
    void write_wind(const RunContext& run) const;
    struct StressBalance {
        double max_deviation = 0;             // of the stress balance over the planes
        std::optional<TransportLayer> layer;  // the transport layer's base and load (transport_load.hpp)
    };
    StressBalance write_stress(const RunContext& run) const;

private:
    double mean(double sum) const { return sum / std::max(1.0, samples_); }
    Every trigger_;
    std::uint64_t first_step_;
    double samples_ = 0, in_flight_ = 0, flux_ = 0, start_ = -1, surface_sum_ = 0;
    std::vector<double> u_, tau_, phi_, plane_start_,
        contact_start_;  // *_start: plane momenta when averaging began
    std::vector<double>
        weight_above_;  // per stress plane: buoyant weight of the grains above it, summed over samples
    std::vector<double> u_start_,
        phi_start_;  // the wind column when averaging began: the fluid's momentum storage above each plane
    std::vector<double> grains_start_;  // per stress plane: x-momentum per area of the grains above it then
};

// Bed-height fluxes through the crossing plane: a grain of volume V counts V / (phi_b W) d per d of
// bed (W = 1 d, the width), the height it adds to or takes from a bed of packing phi_b, like
// the coarse-grained surface's Z.
struct ImpactFlux {
    double value = 0, err = 0;  // d per sqrt(d/g); err: batch means over 10 equal time blocks
};
ImpactFlux impact_flux(const std::vector<calibrate::Crossing>& events, const Simulation& sim, double t_begin,
                       double t_end);

// On a bed started as A cos(k x) (k = 2 pi / lambda): per snapshot the mode Z^(t) = (2/N) sum Z_i
// e^{-i k x_i} of the coarse-grained surface, |Z^| at 2k and 3k, and over the interval since the
// previous snapshot the impact (down) and lift-off (up) bed-height fluxes phi_0 = (1/(L dt)) sum v_j
// and their components phi^ = (2/(L dt)) sum v_j e^{-i k x_j} (SI: phi^ = phi0 F k Z^).
class ModeMeasurement {
public:
    ModeMeasurement(Every trigger, double length, double wavelength);
    bool active() const { return k_ > 0; }
    Every trigger() const { return trigger_; }
    void count(const std::vector<calibrate::Crossing>& fresh,
               const Simulation& sim);  // before CrossingLog::collect
    void sample(const Simulation& sim);
    template <class IO>
    void fields(IO& io) {
        io.array(rows_);
        io.array(pending_);
        io.scalar(since_);
    }
    void write(const RunContext& run, const ImpactFlux& phi0, double t_begin) const;
    static constexpr std::size_t kColumns = 14;

private:
    Every trigger_;
    double length_, k_;
    std::vector<double> rows_;     // kColumns per snapshot
    std::vector<double> pending_;  // impacts, their sum v, Re, Im of sum v e^{-ikx}; the same for lift-offs
    double since_ = -1;            // time of the previous snapshot (-1: none yet)
};

// Progress on stderr every 2 s of wall clock: time done of the phase's total, rate, ETA. The
// settling phase may end early (when at most 1 % of the grains are awake), so its ETA is a bound.
class ProgressReport {
public:
    enum class Phase { settling, transport };
    ProgressReport(bool on, double time, std::uint64_t first_step, Phase phase = Phase::transport)
        : on_(on), phase_(phase), time_(time), first_(first_step) {}
    void maybe_report(const Simulation& sim, std::uint64_t total, std::size_t events);

private:
    bool on_;
    Phase phase_;
    double time_;
    std::uint64_t first_;
    std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now(), last_ = started_;
};

}  // namespace ripples::dem::analysis
