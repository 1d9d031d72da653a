// The kinetic splash automaton: a reduced Monte Carlo surface model.
//
// A periodic lattice of bed heights Z_i = q n_i (n_i integer grain counts, q the grain quantum)
// and a queue of grains in flight. One event: the oldest grain in flight lands. Its flat-bed hop
// l0 ~ P0 is changed by the bed, dl = cot theta(l0) [Z(x_up) - Z(x_down)] (Methods eq. Dl), with
// x_down solved self-consistently as the first crossing of the descending ray with the bed; it
// deposits one grain, and N ~ Poisson(f n_up(l)) grains (ejecta plus rebound, l the actual hop)
// leave the bed at x_down + eps, eps drawn from the lag distribution of mean eps(l). The bed
// obeys exact mass conservation (Methods eq. dZ/dt = phi_down - phi_up): bed plus grains in
// flight is an invariant integer.
//
// Regulation: f = M_target / M is one number for the whole bed, standing in for the wind's
// feedback that holds the flat bed at threshold (<n_up> = 1 makes the bare process a critical
// branching process that would die out or explode). Being x-independent it acts on the k = 0
// mode only; its mean is 1 in steady state, so at linear order the modes k != 0 see n_up itself,
// up to the O(1/M) correlation of its fluctuations with the impacts (Settings::flight_density).
//
// Time: each landing advances t by q dx / L, so that the impact flux is phi0 = 1 and t is in
// d/phi0 (surface-model time).
//
// Bed refresh: landings see the bed as it was at the last multiple of Settings::bed_refresh events
// (and f as it was then), so that the landings of one refresh interval are independent of each
// other and are computed in stages over arrays (vectorised exp and log, no data-dependent
// branches in the Poisson draw) before their deposits and ejections are committed in order. The
// delay, bed_refresh q dx / L in d/phi0, is bed_refresh / M of a flight (M grains in flight: 0.4 %
// at the default 16 per d and L = 1000 d) and 3e-5 d/phi0 at the default q and dx, below 1e-6 of a
// growth time. bed_refresh = 1 is the strictly sequential automaton; validation/splash_refresh
// compares the two.
#pragma once

#include "ripples/splash/law_tables.hpp"
#include "ripples/splash/rng.hpp"
#include "ripples/transport_laws.hpp"

#include <bit>
#include <complex>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace ripples::splash {

enum class Surface {
    linear,    // Z linear between cell centres (default)
    cell,      // Z constant over each cell
    smoothed,  // linear, averaged over a window of cells
};
Surface surface_from_string(const std::string&);  // throws InputError
void check_bed_refresh(int events);               // Settings::bed_refresh in 1..64, else InputError (exit 2)
std::string to_string(Surface);

struct Resolution {
    // Lattice spacing (d). At Venus (many hops shorter than 1 d: P0 ~ l^-0.62 from l = 0) dx = 1 d
    // biases sigma at 1000 d by -10 % (-9 standard errors); 0.5 d is within 1.2 standard errors of
    // the theory with the default flight density (validation/splash_convergence/venus_knobs.txt).
    double dx = 0.5;
    // Bed-height change per grain, q (d). The bed's grain-scale roughness per cell grows as q/dx, and
    // landings on a rough bed slow the modes shorter than <l>: Mars at 150 d, c is -3.8 % (-5 standard
    // errors) at q = 0.0025 and dx = 0.5 d, -0.4 % at q = 0.001 (validation/splash_convergence/knobs).
    // Events per unit time scale as 1/q; the noise variance of Z as q.
    double quantum = 0.001;
    Surface surface = Surface::linear;
    int window = 1;  // cells averaged for Surface::smoothed
};

struct Settings {
    double length = 1000;  // domain length L (d), periodic; rounded to whole cells
    Resolution resolution;
    // Target grains in flight per d of bed (M_target = flight_density L). f = M_target/M correlates with
    // where the current impacts are at order 1/M: with M ~ 50 this biased Venus' F_up by ~1 % and its
    // sigma by 40 %; at Venus 1000 d, c is +0.005 phi0 off (+15 standard errors) at density 1,
    // +0.004 at 4 and within 1.2 standard errors at 16 (validation/splash_convergence/venus_knobs.txt).
    // The grains in flight cost memory only (8 bytes each), not time: each landing is one event.
    double flight_density = 16.0;
    bool frozen_bed = false;  // no bed update: for the flux-modulation test
    // Angle-of-repose relaxation: where the slope between neighbouring cells exceeds this, grains
    // roll downhill until it does not (0 = off). tan 31 deg ~ 0.6. Far steeper than any slope of
    // the linear regime, it only stops the grain-scale pits that ejections dig where landing
    // grains, flying over a narrow hole, never fill it.
    double repose_slope = 0.6;
    // Events between refreshes of the bed (and of f) seen by landings; 1..64, 1 = strictly sequential.
    int bed_refresh = 64;
    std::uint64_t seed = 1;
    std::uint32_t member = 0;  // ensemble member: its own random stream
};

// Optional per-event hooks, inlined through a template parameter (HOOMD-style analyzers).
struct NoObserver {
    // a grain hopped l0 (flat bed) / l (actual) from x_up and ejected N grains (Poisson mean f n_up(l))
    void landed(double /*x_up*/, double /*l0*/, double /*l*/, int /*ejecta*/, double /*mean_ejecta*/) {}
    // one of them left the bed at x_new = x_down + eps, eps drawn with mean eps_mean
    void ejected(double /*x_down*/, double /*eps*/, double /*eps_mean*/) {}
};

class Automaton {
public:
    Automaton(const TransportLaws& laws, const Settings& settings);
    // On lookup tables made once for several automata (an antithetic pair: half the cache footprint).
    Automaton(std::shared_ptr<const LawTables> tables, const Settings& settings);

    // Bed from heights (d) at cell centres, rounded to whole quanta (the grains in flight stay in
    // flight: conserved_grains() is a new constant from here on).
    void set_bed(const std::vector<double>& heights);
    std::vector<double> heights() const;
    double height_at(double x) const;  // the surface used for dl (the bed as last refreshed)
    // Actual hop of a grain leaving x_up with flat-bed hop l0 and impact angle cot: the fast
    // path used in run(), and the generic node walk it must agree with (for tests).
    double hop_on_bed(double x_up, double l0, double cot) const {
        if (surface_ != Surface::linear) return land(x_up, l0, cot);
        double l;
        return land_near(x_up, l0, cot, l) ? l : land_linear(x_up, l0, cot);
    }
    double hop_on_bed_reference(double x_up, double l0, double cot) const { return land(x_up, l0, cot); }

    template <class Observer = NoObserver>
    void run(std::uint64_t events, Observer&& observer = Observer{});

    // Fourier amplitude Z^(k) = (2/N) sum_i Z_i e^{-i k x_i} for the mode tracked with track_mode.
    void track_mode(double k);
    std::complex<double> mode() const { return mode_sum_ * (2.0 * quantum_ / cells_); }

    double time() const { return time_; }             // d/phi0
    std::uint64_t events() const { return events_; }  // landings so far
    std::size_t in_flight() const { return queue_size_; }
    std::int64_t conserved_grains() const;                   // bed grains + grains in flight
    std::uint64_t steep_landings() const { return steep_; }  // landings where the ray search hit its cap
    std::uint64_t avalanche_moves() const { return avalanches_; }  // grains moved by relaxation
    int cells() const { return cells_; }
    double dx() const { return dx_; }
    double length() const { return length_; }

    // Complete state, for checkpoints: restoring it continues the run exactly.
    std::vector<char> save() const;
    void restore(const std::vector<char>& state);

private:
    double land(double x_up, double l0, double cot) const;
    double land_linear(double x_up, double l0, double cot) const;
    // land_linear where the root lies within the two lattice intervals next to the flat-bed landing
    // point, on its side (|dl| below about dx: nearly every landing of the linear regime), without
    // data-dependent branches; false (l undefined) otherwise.
    bool land_near(double x_up, double l0, double cot, double& l) const {
        const double* z = seen_.data() + kPad;  // z[c]: cell c, periodic images for c in [-kPad, N + kPad]
        const double yu = x_up * inv_dx_ - 0.5;
        const auto iu = fast_floor(yu);
        const double fu = yu - static_cast<double>(iu);
        const double z_up = (1.0 - fu) * z[iu] + fu * z[iu + 1];
        double flat = x_up + l0;
        flat -= length_ *
                static_cast<double>(fast_floor(flat * inv_length_));  // within rounding of [0, L): images
        const double y = flat * inv_dx_ - 0.5;
        const auto i = fast_floor(y);
        const double f = y - static_cast<double>(i);
        const double h0 = -cot * (z_up - ((1.0 - f) * z[i] + f * z[i + 1]));
        // 1 where the grain is above the bed at the flat-bed landing point (the hop lengthens, the
        // root lies beyond the next nodes), 0 below it; arithmetic on the sign bit, because a
        // comparison here compiles to a branch that fails half the time
        const std::uint64_t sign = std::bit_cast<std::uint64_t>(h0) >> 63;
        const double longer = static_cast<double>(sign), step = (2.0 * longer - 1.0) * dx_;
        const auto next = i + static_cast<std::int64_t>(sign);  // the first node on that side
        const double t1 = (longer - f) * dx_, t2 = t1 + step;
        const double h1 = t1 - cot * (z_up - z[next]);
        const double h2 = t2 - cot * (z_up - z[next + 2 * static_cast<std::int64_t>(sign) - 1]);
        // h is linear between nodes: the root in the first interval, else in the second
        const double first = l0 + t1 * h0 / (h0 - h1), second = l0 + t1 + step * h1 / (h1 - h2);
        const bool in_first = (h1 * step >= 0) & (l0 + t1 > 0) & (h0 != h1);
        const bool in_second = (h2 * step >= 0) & (l0 + t2 > 0) & (h1 != h2);
        const std::uint64_t pick = 0 - static_cast<std::uint64_t>(in_first);
        l = std::bit_cast<double>((std::bit_cast<std::uint64_t>(first) & pick) |
                                  (std::bit_cast<std::uint64_t>(second) & ~pick));
        return in_first | in_second;
    }
    double surface(double x) const;
    static constexpr int kWindow = 16;    // nodes the vector landing search looks at (landing_simd.hpp)
    static constexpr int kPad = kWindow;  // periodic images on each side of seen_ (its reach)
    double node_height(int i) const {
        return seen_[(i < 0 ? i + cells_ : (i >= cells_ ? i - cells_ : i)) + kPad];
    }
    void refresh_seen(int cell) { seen_[cell + kPad] = quantum_ * static_cast<double>(count_[cell]); }
    void refresh_ghosts() {
        // cells -kPad .. -1 and N .. N + kPad, from the interior
        if (cells_ > kPad) {
            for (int c = 0; c < kPad; ++c) seen_[c] = seen_[cells_ + c];
            for (int c = 0; c <= kPad; ++c) seen_[cells_ + kPad + c] = seen_[kPad + c];
        } else {  // a lattice shorter than the images: wrap more than once
            for (int c = 0; c < kPad; ++c) seen_[c] = seen_[kPad + ((c - kPad) % cells_ + cells_) % cells_];
            for (int c = 0; c <= kPad; ++c) seen_[cells_ + kPad + c] = seen_[kPad + c % cells_];
        }
    }
    void refresh_all();                  // the bed seen by landings := the bed
    void begin_interval();               // refresh the bed seen by landings and f
    void stage(std::size_t n);           // landings and draws of the next n events (n <= queue size)
    void stage_portable(std::size_t n);  // the same, for the x86-64 baseline and for AVX2 with the
    void stage_avx2(std::size_t n);      // vector landing search: src/splash/automaton_stage.inc, bit-identical
public:
    // The stage in use: "portable", "avx2" (the AVX2 stage, four landings per vector) or "avx512" (the
    // AVX2 stage with eight landings per vector); the widest the CPU runs unless capped by
    // RIPPLES_SPLASH_ISA or request_stage_isa. All give the same bits.
    static const char* stage_isa();
    // Caps the stage at "portable", "avx2" or "avx512"; true if that is the one now in use.
    static bool request_stage_isa(const std::string& widest);
private:
    void deposit(int cell) {
        if (frozen_) return;
        ++count_[cell];
        changed_.push_back(cell);
        if (tracking_) mode_sum_ += phase_[cell];
        if (repose_quanta_ && steeper_than_repose(cell)) relax(cell);
    }
    void erode(int cell) {
        if (frozen_) return;
        --count_[cell];
        changed_.push_back(cell);
        if (tracking_) mode_sum_ -= phase_[cell];
        if (repose_quanta_ && steeper_than_repose(cell)) relax(cell);
    }
    bool steeper_than_repose(int c) const {
        const std::int64_t z = count_[c];
        const std::int64_t left = count_[c == 0 ? cells_ - 1 : c - 1],
                           right = count_[c + 1 == cells_ ? 0 : c + 1];
        return z - left > repose_quanta_ || left - z > repose_quanta_ || z - right > repose_quanta_ ||
               right - z > repose_quanta_;
    }
    void relax(int cell);  // avalanches around a changed cell
    void move_grain(int from, int to);
    // the queue of grains in flight, a ring buffer of take-off positions (inline: the commit calls
    // them per event)
    void push(double x) {
        if (queue_size_ == queue_.size()) grow_queue();
        queue_[(head_ + queue_size_) & (queue_.size() - 1)] = x;
        ++queue_size_;
    }
    double pop() {
        const double x = queue_[head_];
        head_ = (head_ + 1) & (queue_.size() - 1);
        --queue_size_;
        return x;
    }
    void grow_queue();
    // floor without a libm call (the portable x86-64 baseline has no roundsd)
    static std::int64_t fast_floor(double y) {
        const auto i = static_cast<std::int64_t>(y);
        return i - (y < static_cast<double>(i));
    }
    int cell_of(double x) const {
        const int c = static_cast<int>(x * inv_dx_);
        return c >= cells_ ? c - cells_ : c;
    }
    double wrap(double x) const {
        if (x >= 0 && x < length_) return x;
        x -= length_ * static_cast<double>(fast_floor(x * inv_length_));
        return x >= length_ ? x - length_ : (x < 0 ? x + length_ : x);
    }

    std::shared_ptr<const LawTables> tables_;  // shared by automata on the same laws (one copy in cache)
    Stream stream_;
    int cells_;
    double dx_, inv_dx_, length_, inv_length_, quantum_, dt_;
    Surface surface_;
    int window_;
    bool frozen_;
    std::int64_t repose_quanta_ = 0;  // largest neighbour difference in grains (0 = no relaxation)
    std::uint64_t avalanches_ = 0;
    std::size_t target_;
    std::vector<std::int32_t> count_;  // grains per cell (relative; 32 bits: half the cache footprint)
    // Heights q count_ as at the last refresh, what landings see; cell c at c + kPad, with the
    // periodic images of cells -2, -1 and N, N + 1, N + 2 around them.
    std::vector<double> seen_;
    std::vector<int> changed_;  // cells changed since then
    std::uint64_t refresh_;
    double f_ = 1;               // regulation factor as at the last refresh
    std::vector<double> queue_;  // ring buffer of take-off positions
    std::size_t head_ = 0, queue_size_ = 0;
    double time_ = 0;
    std::uint64_t events_ = 0;
    mutable std::uint64_t steep_ = 0;  // counted inside the const landing search
    static constexpr int kBatch =
        64;  // random blocks generated at once, the largest stage (check_bed_refresh bound)
    std::uint32_t batch_[4][kBatch] = {};
    std::uint64_t batch_base_ = ~std::uint64_t{0};
    // The staged events (index j = event - events_): take-off, flat-bed hop, actual hop, landing
    // point, Poisson mean f n_up(l), mean lag, the first two lags in units of the mean, ejecta.
    struct Staged {
        double x_up[kBatch], l0[kBatch], l[kBatch], x_down[kBatch], mean[kBatch], eps_mean[kBatch];
        double lag[2][kBatch];
        int ejecta[kBatch];
    } staged_{};
    bool tracking_ = false;
    std::vector<std::complex<double>> phase_;  // e^{-ikx_i}
    std::complex<double> mode_sum_ = 0;
};

}  // namespace ripples::splash

#include "ripples/splash/automaton_run.hpp"
