#include "ripples/dem/bed.hpp"

#include "ripples/error.hpp"
#include "ripples/io/output.hpp"
#include "ripples/splash/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <numbers>

namespace ripples::dem {

void Grains::resize(std::size_t n) {
    for (auto* v : {&x, &z, &vx, &vz, &spin, &y, &vy, &spin_x, &spin_z, &radius, &mass, &inertia})
        v->resize(n, 0.0);
    motion.resize(n, Motion::awake);
    image.resize(n, 0);
    calm_time.resize(n, 0.0f);
}

void Grains::add(double x0, double z0, double r, Motion m, double y0) {
    const std::size_t i = size();
    resize(i + 1);
    x[i] = x0;
    y[i] = y0;
    z[i] = z0;
    radius[i] = r;
    mass[i] = std::numbers::pi / 6.0 * 8.0 * r * r * r;
    inertia[i] = 0.4 * mass[i] * r * r;  // solid sphere
    motion[i] = m;
}

const char* to_string(Geometry g) { return g == Geometry::slab ? "slab" : "plane"; }

Geometry parse_geometry(const std::string& name) {
    if (name == "plane") return Geometry::plane;
    if (name == "slab") return Geometry::slab;
    throw InputError(
        "geometry",
        "geometry = '" + name + "': expected plane (x-z only) or slab (quasi-3-D, periodic in y over 1 d)");
}

void BedSpec::validate() const {
    if (!(length >= 20 && length <= 1e6)) io::reject("length", length, "in [20, 1e6] d");
    if (!(depth >= 2 && depth <= 200)) io::reject("bed-depth", depth, "in [2, 200] d");
    if (!(polydispersity >= 0 && polydispersity <= 0.3))
        io::reject("polydispersity", polydispersity, "in [0, 0.3] d");
    if (!(wavelength == 0 || (wavelength >= 10 && wavelength <= length)))
        io::reject("wavelength", wavelength, "0 (flat) or in [10 d, length]");
    if (wavelength > 0) {
        const double n = length / wavelength;
        if (std::abs(n - std::round(n)) > 1e-9)
            io::reject("wavelength", wavelength, "a divisor of the length (periodic bed)");
    }
    if (!(amplitude >= 0 && amplitude < depth - 1))
        io::reject("amplitude", amplitude, "in [0, bed depth - 1) d");
}

double bed_top(const BedSpec& s, double x) {
    double top = 1.0 + s.depth;  // fixed layer centred at 0.5 d, loose layers above it
    if (s.wavelength > 0) top += s.amplitude * std::cos(2.0 * std::numbers::pi * x / s.wavelength);
    return top;
}

Grains make_bed(const BedSpec& s) {
    s.validate();
    const splash::Stream rng(s.seed, 0x0DE3u);
    std::uint64_t draw = 0;
    auto uniform = [&]() { return splash::to_unit(rng.block(draw++, 0)[0]); };
    const double dmax = 1.0 + s.polydispersity;
    Grains g;
    // Rough bottom: touching fixed grains of random size, centres jittered by 0.1 d.
    const int n_fixed = static_cast<int>(std::floor(s.length));
    // In the slab they alternate between y = 0 and y = 1/2 (plus 0.1 d of jitter): with their
    // periodic images they tile the bottom with holes smaller than the smallest grain.
    const bool slab = s.geometry == Geometry::slab;
    for (int i = 0; i < n_fixed; ++i) {
        const double r = 0.5 * (1.0 + s.polydispersity * (2.0 * uniform() - 1.0));
        const double z = 0.5 + 0.1 * (2.0 * uniform() - 1.0);
        const double y =
            slab ? std::fmod(0.5 * (i % 2) + 0.1 * (2.0 * uniform() - 1.0) + kSlabWidth, kSlabWidth) : 0.0;
        g.add((i + 0.5) * s.length / n_fixed, z, r, Motion::fixed, y);
    }
    // Loose grains on a staggered lattice with spacing dmax: no overlaps whatever the sizes.
    const int per_row = static_cast<int>(std::floor(s.length / (dmax * 1.01)));
    const double dx = s.length / per_row, dz = std::sqrt(dx * dx - 0.25 * dx * dx) * 1.01;
    const double p = s.polydispersity;
    const double settled = slab ? kSlabPacking : kPlanePacking;
    const double fill = settled / (std::numbers::pi / 6.0 * (1.0 + p * p)) * dx * dz;  // <D^3> = 1 + p^2
    auto top = [&](double x) { return 1.0 + fill * (bed_top(s, x) - 1.0); };
    for (int row = 0;; ++row) {
        const double zc = 0.65 + dmax + row * dz;  // clear of the fixed layer (centres <= 0.6 d)
        bool any = false;
        for (int i = 0; i < per_row; ++i) {
            const double xc = (i + 0.5 * (row % 2)) * dx;
            if (zc + 0.5 > top(xc)) continue;
            const double r = 0.5 * (1.0 + p * (2.0 * uniform() - 1.0));
            const double y = slab ? kSlabWidth * uniform() : 0.0;
            g.add(std::fmod(xc + 0.25 * dx, s.length), zc, r, Motion::awake, y);
            any = true;
        }
        if (!any && zc > 1.0 + fill * (s.depth + s.amplitude)) break;
    }
    // Memory order: columns kBedColumn wide, bottom to top in each. A grain's neighbours then sit
    // within a few dozen indices (the same or the next column) instead of a whole row apart,
    // and the threads' index ranges are strips along x.
    std::vector<std::size_t> order(g.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    auto column = [&](std::size_t i) { return static_cast<long>(std::floor(g.x[i] / kBedColumn)); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const long ca = column(a), cb = column(b);
        return ca != cb ? ca < cb : g.z[a] < g.z[b];
    });
    Grains sorted;
    for (const std::size_t i : order) sorted.add(g.x[i], g.z[i], g.radius[i], g.motion[i], g.y[i]);
    return sorted;
}

}  // namespace ripples::dem
