#include "ripples/splash/automaton.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <cmath>
#include <cstring>
#include <numeric>
#include <utility>

namespace ripples::splash {

Surface surface_from_string(const std::string& s) {
    if (s == "linear") return Surface::linear;
    if (s == "cell") return Surface::cell;
    if (s == "smoothed") return Surface::smoothed;
    throw InputError("--surface", "--surface " + s + ": allowed are linear, cell, smoothed");
}
void check_bed_refresh(int events) {
    if (events < 1 || events > 64)
        throw InputError("--bed-refresh",
                         "--bed-refresh " + std::to_string(events) + ": allowed are 1 to 64 events");
}

std::string to_string(Surface s) {
    switch (s) {
        case Surface::linear:
            return "linear";
        case Surface::cell:
            return "cell";
        case Surface::smoothed:
            return "smoothed";
    }
    return "?";
}

Automaton::Automaton(const TransportLaws& laws, const Settings& s)
    : Automaton(std::make_shared<const LawTables>(laws), s) {}

Automaton::Automaton(std::shared_ptr<const LawTables> tables, const Settings& s)
    : tables_(std::move(tables)),
      stream_(s.seed, s.member),
      surface_(s.resolution.surface),
      window_(s.resolution.window),
      frozen_(s.frozen_bed) {
    const Resolution& r = s.resolution;
    if (!(r.dx > 0) || !std::isfinite(r.dx))
        throw InputError("--dx", "--dx: the lattice spacing must be > 0 (d)");
    if (!(r.quantum > 0) || !std::isfinite(r.quantum))
        throw InputError("--quantum", "--quantum: the grain quantum must be > 0 (d)");
    if (!(s.length >= 4 * r.dx) || !std::isfinite(s.length))
        throw InputError("--length", "--length: the domain must be at least 4 cells long (d)");
    if (!(s.flight_density > 0))
        throw InputError("--flight-density", "--flight-density must be > 0 (grains per d)");
    if (r.window < 1) throw InputError("--window", "--window must be >= 1 cell");
    const double cells = s.length / r.dx;
    if (!(cells <= 1e9))
        throw InputError("--length", "--length / --dx = " + io::show_number(cells) + " cells: at most 1e9");
    // Per cell: grain count and refreshed height (16 B); per grain in flight: its place in the queue.
    io::require_memory("--length", 16.0 * cells + 16.0 * s.flight_density * s.length,
                       "a lattice of " + io::show_number(cells) + " cells");
    cells_ = static_cast<int>(std::lround(s.length / r.dx));
    dx_ = s.length / cells_;
    inv_dx_ = 1.0 / dx_;
    length_ = s.length;
    inv_length_ = 1.0 / length_;
    quantum_ = r.quantum;
    dt_ = quantum_ * dx_ / length_;
    if (!(s.repose_slope >= 0))
        throw InputError("--repose-slope", "--repose-slope must be >= 0 (0 = no avalanches)");
    if (s.repose_slope > 0)
        repose_quanta_ =
            std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(s.repose_slope * dx_ / quantum_)));
    check_bed_refresh(s.bed_refresh);
    refresh_ = static_cast<std::uint64_t>(s.bed_refresh);
    target_ = std::max<std::size_t>(16, static_cast<std::size_t>(std::lround(s.flight_density * length_)));
    count_.assign(cells_, 0);
    queue_.assign(64, 0.0);
    // The first generation in flight: target_ grains lifted from random places.
    for (std::size_t i = 0; i < target_; ++i) {
        const double x = to_unit(stream_.block(i, 9)[0]) * length_;
        erode(cell_of(x));
        push(x);
    }
    seen_.assign(cells_ + 2 * kPad + 1, 0.0);
    changed_.reserve(8 * kBatch);
    refresh_all();
}

void Automaton::refresh_all() {
    for (int c = 0; c < cells_; ++c) refresh_seen(c);
    refresh_ghosts();
    changed_.clear();
}

void Automaton::begin_interval() {
    for (const int c : changed_) refresh_seen(c);
    refresh_ghosts();
    changed_.clear();
    f_ = static_cast<double>(target_) / static_cast<double>(std::max<std::size_t>(queue_size_, 1));
}

void Automaton::set_bed(const std::vector<double>& heights) {
    if (static_cast<int>(heights.size()) != cells_) throw InputError("bed", "bed: need one height per cell");
    for (int i = 0; i < cells_; ++i) {
        const double n = std::round(heights[i] / quantum_);
        if (!(std::abs(n) < 1e9))
            throw InputError("bed", "bed: height " + std::to_string(heights[i]) + " d at cell " +
                                        std::to_string(i) + " is not finite or exceeds 1e9 grain quanta");
        count_[i] = static_cast<std::int32_t>(n);
    }
    refresh_all();
    if (tracking_) {
        mode_sum_ = 0;
        for (int i = 0; i < cells_; ++i) mode_sum_ += static_cast<double>(count_[i]) * phase_[i];
    }
}

std::vector<double> Automaton::heights() const {
    std::vector<double> h(cells_);
    for (int i = 0; i < cells_; ++i) h[i] = quantum_ * count_[i];
    return h;
}

void Automaton::track_mode(double k) {
    tracking_ = true;
    phase_.resize(cells_);
    mode_sum_ = 0;
    for (int i = 0; i < cells_; ++i) {
        phase_[i] = std::polar(1.0, -k * (i + 0.5) * dx_);
        mode_sum_ += static_cast<double>(count_[i]) * phase_[i];
    }
}

std::int64_t Automaton::conserved_grains() const {
    return std::accumulate(count_.begin(), count_.end(), std::int64_t{0}) +
           static_cast<std::int64_t>(queue_size_);
}

double Automaton::height_at(double x) const { return surface(x); }

double Automaton::surface(double x) const {
    x -= length_ * std::floor(x / length_);
    if (surface_ == Surface::cell) return seen_[cell_of(x) + kPad];
    auto linear = [this](double y) {
        y = y * inv_dx_ - 0.5;
        const double fl = std::floor(y);
        const double f = y - fl;
        int i = static_cast<int>(fl);
        i = i < 0 ? i + cells_ : (i >= cells_ ? i - cells_ : i);
        const int j = i + 1 == cells_ ? 0 : i + 1;
        return (1.0 - f) * seen_[i + kPad] + f * seen_[j + kPad];
    };
    if (surface_ == Surface::linear || window_ == 1) return linear(x);
    double sum = 0;
    for (int w = 0; w < window_; ++w) {
        double y = x + (w - 0.5 * (window_ - 1)) * dx_;
        y -= length_ * std::floor(y / length_);
        sum += linear(y);
    }
    return sum / window_;
}

// First crossing of the descending ray with the bed near the flat-bed landing point:
// h(s) = s - l0 - cot (Z(x_up) - Z(x_up + s)) = 0, walked node by node (h is linear between
// lattice nodes for the linear surface), so that the hop change dl = s - l0 is self-consistent.
double Automaton::land(double x_up, double l0, double cot) const {
    const double z_up = surface(x_up);
    auto h = [&](double s) { return s - l0 - cot * (z_up - surface(x_up + s)); };
    double s = l0, hs = h(s);
    if (hs == 0.0) return s;
    const double dir = hs < 0 ? 1.0 : -1.0;
    // nodes at (i + 1/2) dx in absolute position
    double node = (std::floor((x_up + s) * inv_dx_ - 0.5) + (dir > 0 ? 1.0 : 0.0) + 0.5) * dx_ - x_up;
    if (node == s) node += dir * dx_;
    for (int step = 0; step < 4096; ++step) {
        if (dir < 0 && node <= 0) return s * l0 / (hs + l0);  // root between s = 0 (h = -l0) and s
        const double hn = h(node);
        if ((hn >= 0) == (dir > 0)) return s + (node - s) * hs / (hs - hn);
        s = node;
        hs = hn;
        node += dir * dx_;
    }
    ++steep_;
    return s;
}

// The same search for the linear surface, on lattice indices: t = s - l0 is the hop change,
// h(t) = t - cot (Z(x_up) - Z(x_flat + t)) is linear between nodes, so each root is exact.
double Automaton::land_linear(double x_up, double l0, double cot) const {
    auto at = [this](double x, int& i, double& f) {  // x in [0, L): Z(x) and its node bracket
        const double y = x * inv_dx_ - 0.5;
        i = static_cast<int>(fast_floor(y));
        f = y - i;
        return (1.0 - f) * node_height(i) + f * node_height(i + 1);
    };
    int i;
    double f;
    const double z_up = at(x_up, i, f);
    const double flat = wrap(x_up + l0);
    const double h0 = -cot * (z_up - at(flat, i, f));
    if (h0 == 0.0) return l0;
    double t0 = 0, ha = h0;
    if (h0 < 0) {  // above the bed at the flat-bed landing point: the hop lengthens
        double t1 = (1.0 - f) * dx_;
        for (int step = 1; step <= 4096; ++step, t1 += dx_) {
            const double h1 =
                t1 - cot * (z_up - node_height(i + step > cells_ ? (i + step) % cells_ : i + step));
            if (h1 >= 0) return l0 + t0 + (t1 - t0) * ha / (ha - h1);
            t0 = t1;
            ha = h1;
        }
    } else {  // below it: the hop shortens
        double t1 = -f * dx_;
        for (int step = 0; step < 4096; ++step, t1 -= dx_) {
            // the node lies behind the take-off point: the root is between s = 0, where
            // h = -l0 exactly (Z(x_up + 0) = Z(x_up)), and s = l0 + t0
            if (l0 + t1 <= 0) return (l0 + t0) * l0 / (ha + l0);
            int j = (i - step) % cells_;
            const double h1 = t1 - cot * (z_up - node_height(j < -cells_ ? j + cells_ : j));
            if (h1 <= 0) return l0 + t0 + (t1 - t0) * ha / (ha - h1);
            t0 = t1;
            ha = h1;
        }
    }
    ++steep_;
    return l0 + t0;
}

void Automaton::move_grain(int from, int to) {
    --count_[from];
    ++count_[to];
    changed_.push_back(from);
    changed_.push_back(to);
    if (tracking_) mode_sum_ += phase_[to] - phase_[from];
    ++avalanches_;
}

// One grain at a time rolls to the lower neighbour while a neighbour difference exceeds the
// repose limit; each move can only unsettle the two cells it touched, so a small stack suffices.
void Automaton::relax(int cell) {
    int stack[64];
    int top = 0;
    stack[top++] = cell;
    while (top > 0) {
        const int c = stack[--top];
        for (int side : {-1, 1}) {
            int nb = c + side;
            nb = nb < 0 ? nb + cells_ : (nb >= cells_ ? nb - cells_ : nb);
            const std::int64_t diff = count_[c] - count_[nb];
            if (diff > repose_quanta_) {
                move_grain(c, nb);
            } else if (-diff > repose_quanta_) {
                move_grain(nb, c);
            } else {
                continue;
            }
            if (top + 2 <= 64) {
                stack[top++] = c;
                stack[top++] = nb;
            }
            break;
        }
    }
}

void Automaton::grow_queue() {  // double the ring, keeping order
    std::vector<double> bigger(queue_.size() * 2);
    for (std::size_t i = 0; i < queue_size_; ++i) bigger[i] = queue_[(head_ + i) & (queue_.size() - 1)];
    queue_.swap(bigger);
    head_ = 0;
}

namespace {
template <class T>
void put(std::vector<char>& out, const T& v) {
    const std::size_t at = out.size();
    out.resize(at + sizeof(T));
    std::memcpy(out.data() + at, &v, sizeof(T));
}
template <class T>
T take(const std::vector<char>& in, std::size_t& pos) {
    if (pos + sizeof(T) > in.size()) throw InputError("checkpoint", "splash checkpoint: truncated state");
    T v;
    std::memcpy(&v, in.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
}
constexpr std::uint64_t kStateTag = 0x52495050534c4132ull;  // "RIPPSLA2"
}  // namespace

std::vector<char> Automaton::save() const {
    std::vector<char> out;
    put(out, kStateTag);
    put(out, static_cast<std::int64_t>(cells_));
    for (auto c : count_) put(out, static_cast<std::int64_t>(c));
    for (int c = 0; c < cells_; ++c) put(out, seen_[c + kPad]);
    put(out, f_);
    put(out, static_cast<std::uint64_t>(queue_size_));
    for (std::size_t i = 0; i < queue_size_; ++i) put(out, queue_[(head_ + i) & (queue_.size() - 1)]);
    put(out, time_);
    put(out, events_);
    put(out, steep_);
    put(out, avalanches_);
    return out;
}

void Automaton::restore(const std::vector<char>& in) {
    std::size_t pos = 0;
    if (take<std::uint64_t>(in, pos) != kStateTag)
        throw InputError("checkpoint", "splash checkpoint: not an automaton state");
    if (take<std::int64_t>(in, pos) != cells_)
        throw InputError("checkpoint", "splash checkpoint: lattice size differs");
    for (auto& c : count_) {
        const auto n = take<std::int64_t>(in, pos);
        if (n < -(std::int64_t{1} << 30) || n > (std::int64_t{1} << 30))
            throw InputError("checkpoint", "splash checkpoint: bed count out of range");
        c = static_cast<std::int32_t>(n);
    }
    changed_.clear();
    for (int c = 0; c < cells_; ++c) {
        seen_[c + kPad] = take<double>(in, pos);
        if (seen_[c + kPad] != quantum_ * static_cast<double>(count_[c])) changed_.push_back(c);
    }
    refresh_ghosts();
    f_ = take<double>(in, pos);
    const auto n = take<std::uint64_t>(in, pos);
    std::size_t cap = 64;
    while (cap < n + 1) cap *= 2;
    queue_.assign(cap, 0.0);
    head_ = 0;
    queue_size_ = 0;
    for (std::uint64_t i = 0; i < n; ++i) push(take<double>(in, pos));
    time_ = take<double>(in, pos);
    events_ = take<std::uint64_t>(in, pos);
    steep_ = take<std::uint64_t>(in, pos);
    avalanches_ = take<std::uint64_t>(in, pos);
    if (tracking_) {
        mode_sum_ = 0;
        for (int i = 0; i < cells_; ++i) mode_sum_ += static_cast<double>(count_[i]) * phase_[i];
    }
}

}  // namespace ripples::splash
