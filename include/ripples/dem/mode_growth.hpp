// Growth rate sigma(k) and speed c(k) of a bed mode measured in DEM runs started from a
// sinusoidal bed (Methods: "simulations with the initial bed modulated as a sine wave ... to
// directly simulate the linear instability"). The coarse-grained surface snapshots Z(x, t) give
// the complex amplitude Z^_n(t) = (2/N) sum_i Z_i e^{-i k x_i} (FFTW), and the linear regime
// Z^ ~ e^{(sigma - i k c) t} gives sigma as the slope of ln|Z^| and c as -1/k times the slope
// of arg Z^.
//
// Fit window: from t_skip (the start-up transient: the flux modulation settling on the new
// bed while the wind adjusts) to the first snapshot where the slope k|Z^| exceeds max_slope
// (the end of the linear regime). Errors: each run's least-squares slope error, inflated for
// the serial correlation of its residuals (n_eff = n (1 - r1) / (1 + r1), r1 the lag-1
// autocorrelation); across runs (independent seeds), the standard error of their mean.
#pragma once

#include "ripples/calibrate/events.hpp"
#include "ripples/io/netcdf.hpp"

#include <complex>
#include <string>
#include <vector>

namespace ripples::dem {

struct ModeSeries {
    std::vector<double> t;                   // snapshot times (sqrt(d/g))
    std::vector<std::complex<double>> mode;  // Z^_n(t) (d)
};

// Z^_n(t) for mode n (k = 2 pi n / L) of every snapshot; the x grid must be uniform and periodic.
ModeSeries mode_series(const io::SpaceTime& surface, int mode_number);

// The series a `ripples dem --wavelength` run wrote to its mode.csv; the file's mode must be
// `wavelength` (d); |Z^| at 2k and 3k into abs_2k, abs_3k if given. Bad rows are InputErrors naming
// the file and line.
ModeSeries read_mode_csv(const std::string& path, double wavelength, std::vector<double>* abs_2k = nullptr,
                         std::vector<double>* abs_3k = nullptr);

// The Fourier amplitudes Z^_n = (2/N) sum_i Z_i e^{-i k_n x_i} (n = 0 .. N/2) of heights on N cells
// of width dx centred at x_i = x0 + i dx, the phase referred to x = 0 (FFTW, real to complex).
class SurfaceModes {
public:
    SurfaceModes(std::size_t cells, double dx, double x0);
    ~SurfaceModes();
    SurfaceModes(const SurfaceModes&) = delete;
    SurfaceModes& operator=(const SurfaceModes&) = delete;
    template <class Real>
    const std::vector<std::complex<double>>& of(const Real* heights) {
        for (std::size_t i = 0; i < cells_; ++i) in_[i] = static_cast<double>(heights[i]);
        return transform();
    }

private:
    const std::vector<std::complex<double>>& transform();
    std::size_t cells_;
    double dx_, x0_;
    std::vector<double> in_;
    std::vector<std::complex<double>> out_;
    void* plan_;
};

struct FitWindow {
    double skip_time = -1;   // sqrt(d/g); < 0: the larger of 20 sqrt(d/g) and 10 % of the series
    double max_slope = 0.1;  // k |Z^| at which the linear regime is taken to end
    double min_slope = 0;    // k |Z^| below which a decaying mode is lost in the bed's noise (0: never)
};

struct ModeFit {
    double sigma = 0, sigma_err = 0;  // 1/sqrt(d/g)
    double c = 0, c_err = 0;          // sqrt(g d)
    double t_begin = 0, t_end = 0;    // the window fitted
    std::size_t points = 0;
};

// One run's fit (throws InputError with fewer than 4 snapshots in the window).
ModeFit fit_mode(const ModeSeries& series, double k, const FitWindow& window = {});

struct EnsembleFit {
    std::vector<ModeFit> runs;
    double sigma = 0, sigma_err = 0, c = 0, c_err = 0;  // mean over runs; errors: scatter of the runs /
                                                        // sqrt(n) (n >= 2), else the single run's own error
    bool errors_from_runs = false;
};

EnsembleFit combine(std::vector<ModeFit> runs);

// Flux modulation rates of a run (SI eq. "def of F mod rates"): phi^_down = phi0 F_down k Z^,
// phi^_up = phi0 F_up k Z^, and per hop length psi^(l) = psi0(l) A(l) k Z^ with A = R + iS. From
// the crossing events in [t_begin, t_end]: F = (2/N) sum_j e^{-i k x_j} / (k Z^(t_j)) over the N
// impacts (lift-offs), Z^ interpolated between snapshots; A(l) the same over the impacts that end
// a hop of length in each log bin. Errors: the standard error of the mean of the N terms.
struct Modulation {
    std::complex<double> value;
    double err = 0;  // of each component
    std::size_t events = 0;
};
struct FluxModulations {
    Modulation impacts, liftoffs;
    std::vector<double> hop_lo, hop_hi;  // bin edges (d)
    std::vector<Modulation> by_hop;      // A(l) per bin
};
FluxModulations flux_modulations(const calibrate::EventLog& log, const ModeSeries& series, double k,
                                 double t_begin, double t_end, int hop_bins = 12);

// The mean over runs of one modulation (which = &FluxModulations::impacts or ::liftoffs); its error
// from the runs' scatter (the larger component's) / sqrt(n) with >= 2 runs, else the run's own.
Modulation mean_modulation(const std::vector<FluxModulations>& runs, Modulation FluxModulations::*which);

}  // namespace ripples::dem
