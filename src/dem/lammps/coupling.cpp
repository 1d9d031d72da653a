#include "coupling.hpp"

#include "mirror.hpp"

#include "ripples/dem/wind.hpp"

#define LAMMPS_LIB_MPI
#include <library.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace ripples::dem::lammps {
namespace {

constexpr int kFixedType = 2;  // the rough bottom layer (lammps_data.hpp)

template <class T>
T* per_atom(void* lmp, const char* name) {
    auto* p = static_cast<T*>(lammps_extract_atom(lmp, name));
    if (p == nullptr) throw std::runtime_error(std::string("LAMMPS has no per-atom ") + name);
    return p;
}

// The periodic image count in LAMMPS' packed image flags (imageint = int: 10 bits per axis).
int x_image(int image) { return (image & 1023) - 512; }

}  // namespace

Coupling::Coupling(void* lammps, MPI_Comm comm, Simulation& mirror, const RunOptions& o)
    : lmp_(lammps),
      comm_(comm),
      mirror_(mirror),
      o_(o),
      dt_(mirror.dt()),
      length_(o.config.bed.length),
      rho_f_(o.config.conditions.fluid_density()),
      nu_(o.config.conditions.viscosity()),
      slab_(o.config.bed.geometry == Geometry::slab),
      up_(slab_ ? 2 : 1) {
    MPI_Comm_rank(comm_, &rank_);
    fluid_force_.assign(mirror.wind().cells(), 0.0);
    plane_momentum_.assign(o.config.stress_planes.size(), 0.0);
}

void Coupling::callback(void* self, std::int64_t, int nlocal, int* ids, double** x, double** f) {
    auto& c = *static_cast<Coupling*>(self);
    const bool setup = c.setup_next_;
    c.setup_next_ = false;
    c.step(nlocal, ids, x, f, setup);
}

void Coupling::begin_transport() {
    transport_ = true;
    primed_ = false;
    time_ = 0;
    steps_ = 0;
    samples_ = 0;
    next_wind_ = ExternalEngineAccess::first_wind_interval(mirror_);
    std::fill(fluid_force_.begin(), fluid_force_.end(), 0.0);
}

// As Simulation::refresh_wind_shift: above the local surface (never below the grain's bottom), or level.
double Coupling::column_height(double x, double z, double r) const {
    if (o_.config.wind_frame != WindFrame::surface) return z;
    const Surface& s = mirror_.surface();
    return z - std::min(s.at(x) - s.mean(), z - r);
}

void Coupling::step(int nlocal, int* ids, double** x, double** f, bool setup) {
    double** v = per_atom<double*>(lmp_, "v");
    const double* radius = per_atom<double>(lmp_, "radius");
    const double* mass = per_atom<double>(lmp_, "rmass");
    const int* type = per_atom<int>(lmp_, "type");
    const int* image = per_atom<int>(lmp_, "image");
    double* x_prev = per_atom<double>(lmp_, "d_xprev");
    double* z_prev = per_atom<double>(lmp_, "d_zprev");
    const bool wind = transport_ && o_.config.wind;
    const WindColumn& column = mirror_.wind();
    const Surface& surface = mirror_.surface();
    const double h = o_.config.crossing_height, dz = column.dz(), t = time_ + dt_;
    const std::size_t planes = plane_momentum_.size();
    for (int i = 0; i < nlocal; ++i) {
        f[i][0] = f[i][1] = f[i][2] = 0.0;
        if (type[i] == kFixedType) continue;
        double xi = x[i][0] - length_ * std::floor(x[i][0] / length_);
        if (!(xi < length_)) xi = 0;
        const double zi = x[i][up_], vx = v[i][0], vz = v[i][up_], r = radius[i];
        double path_x = x[i][0] + length_ * x_image(image[i]);  // unwrapped x: the first step's from LAMMPS' image
        // Drag (wind.hpp): the fluid moves along x (at rest without wind); the slab's cross-wind motion too
        const double zc = column_height(xi, zi, r);
        const double rx = (wind ? column.at(zc) : 0.0) - vx, rz = -vz, ry = slab_ ? -v[i][1] : 0.0;
        const double cd = drag_coefficient(rho_f_, nu_, 2.0 * r, std::sqrt(rx * rx + ry * ry + rz * rz));
        f[i][0] = cd * rx;
        f[i][up_] = cd * rz;
        if (slab_) f[i][1] = cd * ry;
        if (setup) continue;
        if (wind) spread_over_column(fluid_force_, zc, r, cd * rx, dz);
        if (transport_ && primed_) {
            double x0 = x_prev[i] - length_ * std::floor(x_prev[i] / length_);
            if (!(x0 < length_)) x0 = 0;
            // along the grain's path: the previous unwrapped x plus this step's minimum-image move
            double move = x[i][0] - x_prev[i];
            move -= length_ * std::round(move / length_);
            path_x = x_prev[i] + move;
            const double z0 = z_prev[i];
            const bool above_before = z0 > surface.at(x0) + h, above_now = zi > surface.at(xi) + h;
            if (above_before != above_now)
                crossings_.push_back({static_cast<std::uint64_t>(ids[i] - 1), t, path_x, zi, vx, vz,
                                      above_now ? 1 : -1});
            for (std::size_t p = 0; p < planes; ++p) {
                const double zp = surface.mean() + o_.config.stress_planes[p];
                if ((z0 > zp) != (zi > zp)) plane_momentum_[p] += (zi < zp ? 1.0 : -1.0) * mass[i] * vx;
            }
        }
        x_prev[i] = path_x;
        z_prev[i] = zi;
    }
    if (!transport_ || setup) return;
    primed_ = true;
    ++steps_;
    time_ = static_cast<double>(steps_) * dt_;
    ++samples_;
    if (wind && steps_ >= next_wind_) update_wind(nlocal, x);
    if (after_step_) after_step_();
}

// Simulation::update_wind over the ranks: each sums its grains' loads on the column (volume
// fraction; drag coefficients of moving grains and, implicitly, of the fixed layer), rank 0 steps
// the column with the drag fed back since the last update and broadcasts it with the next interval.
void Coupling::update_wind(int nlocal, double** x) {
    double** v = per_atom<double*>(lmp_, "v");
    const double* radius = per_atom<double>(lmp_, "radius");
    const int* type = per_atom<int>(lmp_, "type");
    WindColumn& column = mirror_.wind();
    const std::size_t n = column.cells();
    const double dz = column.dz(), area = length_ * 1.0;  // cross-wind width 1 d
    // four columns of n: fluid force, phi, awake beta, resting beta
    std::vector<double> local(4 * n, 0.0), total(rank_ == 0 ? 4 * n : 0);
    std::copy(fluid_force_.begin(), fluid_force_.end(), local.begin());
    std::vector<double> phi(n, 0.0), awake(n, 0.0), resting(n, 0.0);
    for (int i = 0; i < nlocal; ++i) {
        double xi = x[i][0] - length_ * std::floor(x[i][0] / length_);
        if (!(xi < length_)) xi = 0;
        const double r = radius[i], zc = column_height(xi, x[i][up_], r), u = column.at(zc);
        const bool fixed = type[i] == kFixedType;
        const double vy = slab_ ? v[i][1] : 0.0, vz = v[i][up_];
        const double speed = fixed   ? std::abs(u)
                             : slab_ ? std::sqrt((u - v[i][0]) * (u - v[i][0]) + vy * vy + vz * vz)
                                     : std::hypot(u - v[i][0], vz);  // as Simulation::load_wind_column
        add_to_column(zc, r, drag_coefficient(rho_f_, nu_, 2.0 * r, speed), dz, area, phi,
                      fixed ? resting : awake);
    }
    std::copy(phi.begin(), phi.end(), local.begin() + static_cast<std::ptrdiff_t>(n));
    std::copy(awake.begin(), awake.end(), local.begin() + static_cast<std::ptrdiff_t>(2 * n));
    std::copy(resting.begin(), resting.end(), local.begin() + static_cast<std::ptrdiff_t>(3 * n));
    MPI_Reduce(local.data(), total.data(), static_cast<int>(4 * n), MPI_DOUBLE, MPI_SUM, 0, comm_);
    std::vector<double> message(n + 1);
    if (rank_ == 0) {
        std::vector<double>& mirror_phi = ExternalEngineAccess::phi(mirror_);
        mirror_phi.assign(total.begin() + static_cast<std::ptrdiff_t>(n), total.begin() + static_cast<std::ptrdiff_t>(2 * n));
        std::vector<double> force(total.begin(), total.begin() + static_cast<std::ptrdiff_t>(n));
        const double samples = static_cast<double>(std::max<std::uint64_t>(1, samples_));
        for (double& value : force) value /= samples * area * dz;
        const std::vector<double> awake_beta(total.begin() + static_cast<std::ptrdiff_t>(2 * n),
                                             total.begin() + static_cast<std::ptrdiff_t>(3 * n));
        const std::vector<double> resting_beta(total.begin() + static_cast<std::ptrdiff_t>(3 * n), total.end());
        column.step(dt_ * samples, mirror_.surface().mean(), mirror_phi, force, resting_beta);
        std::copy(column.velocity().begin(), column.velocity().end(), message.begin());
        message[n] = static_cast<double>(ExternalEngineAccess::stable_wind_interval(mirror_, awake_beta));
    }
    MPI_Bcast(message.data(), static_cast<int>(n + 1), MPI_DOUBLE, 0, comm_);
    std::copy(message.begin(), message.begin() + static_cast<std::ptrdiff_t>(n), column.velocity().begin());
    next_wind_ = steps_ + static_cast<std::uint64_t>(message[n]);
    std::fill(fluid_force_.begin(), fluid_force_.end(), 0.0);
    samples_ = 0;
}

std::vector<calibrate::Crossing> Coupling::drain_crossings() {
    int size = 1;
    MPI_Comm_size(comm_, &size);
    const int bytes = static_cast<int>(crossings_.size() * sizeof(calibrate::Crossing));
    std::vector<int> counts(size), offsets(size);
    MPI_Gather(&bytes, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm_);
    std::vector<calibrate::Crossing> all;
    if (rank_ == 0) {
        int sum = 0;
        for (int r = 0; r < size; ++r) {
            offsets[r] = sum;
            sum += counts[r];
        }
        all.resize(static_cast<std::size_t>(sum) / sizeof(calibrate::Crossing));
    }
    MPI_Gatherv(crossings_.data(), bytes, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, 0, comm_);
    crossings_.clear();
    // the order of the single-process run: by time, then by grain
    std::sort(all.begin(), all.end(), [](const calibrate::Crossing& a, const calibrate::Crossing& b) {
        return a.t < b.t || (a.t == b.t && a.grain < b.grain);
    });
    return all;
}

void Coupling::clear_sums() {
    std::fill(fluid_force_.begin(), fluid_force_.end(), 0.0);
    std::fill(plane_momentum_.begin(), plane_momentum_.end(), 0.0);
}

void Coupling::gather_on_root() {
    for (std::vector<double>* sums : {&fluid_force_, &plane_momentum_}) {
        std::vector<double> total(sums->size(), 0.0);
        MPI_Reduce(sums->data(), total.data(), static_cast<int>(total.size()), MPI_DOUBLE, MPI_SUM, 0, comm_);
        if (rank_ == 0) *sums = total;
    }
    if (rank_ != 0) clear_sums();
}

std::vector<double> Coupling::plane_momentum() const {
    std::vector<double> total(plane_momentum_.size(), 0.0);
    MPI_Reduce(plane_momentum_.data(), total.data(), static_cast<int>(total.size()), MPI_DOUBLE, MPI_SUM, 0,
               comm_);
    return total;
}

}  // namespace ripples::dem::lammps
