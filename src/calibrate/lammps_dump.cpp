#include "ripples/calibrate/lammps_dump.hpp"

#include "ripples/dem/surface.hpp"
#include "ripples/error.hpp"
#include "ripples/io/output.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace ripples::calibrate {
namespace {

struct Snapshot {
    double t = 0;
    std::vector<std::uint64_t> id;
    dem::Grains g;  // x in [0, length), z (vertical), vx, vz, radius in d and sqrt(g d), bottom at 0
    std::vector<double> unwrapped;  // x as dumped (xu if present), made continuous between snapshots
    double length = 0, bottom = 0;
};

class DumpReader {
public:
    DumpReader(const std::string& path, const LammpsDumpOptions& o) : path_(path), o_(o), in_(path) {
        if (!in_) throw InputError("--events", path + ": cannot open the LAMMPS dump");
    }

    bool next(Snapshot& s) {
        std::string line;
        if (!getline(line)) return false;
        expect(line, "ITEM: TIMESTEP");
        const double step = number(read_line(), "timestep");
        expect(read_line(), "ITEM: NUMBER OF ATOMS");
        const double n = number(read_line(), "number of atoms");
        if (!(n >= 1 && n < 1e9 && n == std::floor(n)))
            fail("number of atoms " + io::format_number(n) + ": must be a positive integer");
        expect(read_line(), "ITEM: BOX BOUNDS");
        double lo[3], hi[3];
        for (int d = 0; d < 3; ++d) {
            std::istringstream b(read_line());
            if (!(b >> lo[d] >> hi[d]) || !(hi[d] > lo[d])) fail("box bounds: expected 'lo hi' with hi > lo");
        }
        const bool z_vertical = o_.vertical == "z" || (o_.vertical == "auto" && hi[2] - lo[2] > o_.diameter);
        const Columns c = columns(read_line(), z_vertical);
        s = Snapshot{};
        s.t = step * o_.timestep / o_.time_unit;
        s.length = (hi[0] - lo[0]) / o_.diameter;
        s.bottom = lo[z_vertical ? 2 : 1];
        read_atoms(static_cast<std::size_t>(n), c, lo[0], s);
        return true;
    }

private:
    // Where each needed quantity sits on an atom line (-1: absent, for the radius and diameter).
    struct Columns {
        int id, x, z, vx, vz, radius, diameter;
    };

    Columns columns(const std::string& atoms, bool z_vertical) {
        expect(atoms, "ITEM: ATOMS");
        std::istringstream cols(atoms.substr(11));
        std::map<std::string, int> at;
        std::string name;
        for (int c = 0; cols >> name; ++c) at[name] = c;
        const std::string vz = z_vertical ? "vz" : "vy", zc = z_vertical ? "z" : "y";
        if (!at.count("x") && at.count("xu")) at["x"] = at["xu"];
        for (const std::string& need : {std::string("id"), std::string("x"), zc, std::string("vx"), vz})
            if (!at.count(need))
                fail("ITEM: ATOMS has no '" + need + "' column (need id x " + zc + " vx " + vz + ")");
        return {at["id"],
                at.count("xu") ? at["xu"] : at["x"],
                at[zc],
                at["vx"],
                at[vz],
                at.count("radius") ? at["radius"] : -1,
                at.count("diameter") ? at["diameter"] : -1};
    }

    // The atoms in id order, in d and sqrt(d/g), x wrapped into the box (unwrapped kept for hops).
    void read_atoms(std::size_t count, const Columns& c, double x_lo, Snapshot& s) {
        const double L = o_.diameter, T = o_.time_unit;
        std::vector<std::pair<std::uint64_t, std::size_t>> order;
        std::vector<std::array<double, 5>> rows(count);
        std::vector<double> field;
        const int need = std::max({c.id, c.x, c.z, c.vx, c.vz, c.radius, c.diameter});
        for (std::size_t i = 0; i < count; ++i) {
            std::istringstream r(read_line());
            field.clear();
            double v;
            while (r >> v) field.push_back(v);
            if (static_cast<int>(field.size()) <= need)
                fail("atom line has " + std::to_string(field.size()) + " numbers, the header names more");
            const double radius =
                c.radius >= 0 ? field[c.radius] / L : (c.diameter >= 0 ? 0.5 * field[c.diameter] / L : 0.5);
            rows[i] = {(field[c.x] - x_lo) / L, (field[c.z] - s.bottom) / L, field[c.vx] * T / L,
                       field[c.vz] * T / L, radius};
            for (double f : rows[i])
                if (!std::isfinite(f)) fail("non-finite position, velocity or radius");
            order.emplace_back(static_cast<std::uint64_t>(field[c.id]), i);
        }
        std::sort(order.begin(), order.end());
        for (const auto& [id, i] : order) {
            s.id.push_back(id);
            const double wrapped = rows[i][0] - s.length * std::floor(rows[i][0] / s.length);
            s.g.add(wrapped, rows[i][1], rows[i][4], dem::Motion::awake);
            s.unwrapped.push_back(rows[i][0]);
            s.g.vx.back() = rows[i][2];
            s.g.vz.back() = rows[i][3];
        }
    }

    bool getline(std::string& line) {
        while (std::getline(in_, line)) {
            ++line_no_;
            if (!line.empty() && line.back() == '\r') line.pop_back();
            if (!line.empty()) return true;
        }
        return false;
    }
    std::string read_line() {
        std::string line;
        if (!getline(line)) fail("unexpected end of file");
        return line;
    }
    void expect(const std::string& line, const std::string& what) {
        if (line.compare(0, what.size(), what) != 0)
            fail("expected '" + what + "', found '" + line.substr(0, 40) + "'");
    }
    double number(const std::string& line, const std::string& what) {
        std::istringstream r(line);
        double v;
        if (!(r >> v) || !std::isfinite(v)) fail(what + ": '" + line.substr(0, 40) + "' is not a number");
        return v;
    }
    [[noreturn]] void fail(const std::string& what) {
        throw InputError("--events", path_ + ":" + std::to_string(line_no_) + ": " + what);
    }

    std::string path_;
    LammpsDumpOptions o_;
    std::ifstream in_;
    std::size_t line_no_ = 0;
};

dem::Surface surface_of(const Snapshot& s, double bin) {
    dem::Surface surface(s.length, bin);
    double top = 0;
    for (double z : s.g.z) top = std::max(top, z);
    surface.set_flat(top);
    const double packing = dem::Surface::measure_packing(s.g, s.length);
    surface.update(s.g, packing);
    surface.update(s.g, packing);  // the second pass leaves grains in flight out
    return surface;
}

}  // namespace

EventLog read_lammps_dump(const std::string& path, const LammpsDumpOptions& o) {
    if (o.vertical != "auto" && o.vertical != "y" && o.vertical != "z")
        throw InputError("--vertical", "--vertical " + o.vertical + ": allowed are auto, y, z");
    for (const auto& [key, v] : {std::pair{"--lammps-dt", o.timestep},
                                 {"--lammps-time-unit", o.time_unit},
                                 {"--diameter", o.diameter}})
        io::require(key, v, v > 0 && std::isfinite(v), "> 0");
    DumpReader reader(path, o);
    EventLog log;
    log.source = path;
    Snapshot prev, cur;
    if (!reader.next(prev)) throw InputError("--events", path + ": no snapshot in the LAMMPS dump");
    log.length = prev.length;
    dem::Surface s_prev = surface_of(prev, o.surface_bin);
    const double h = o.crossing_height, L = prev.length;
    while (reader.next(cur)) {
        if (!(cur.t > prev.t))
            throw InputError("--events", path + ": timesteps must increase (" + io::show_number(cur.t) +
                                             " after " + io::show_number(prev.t) + ")");
        const dem::Surface s_cur = surface_of(cur, o.surface_bin);
        std::size_t a = 0, b = 0;
        while (a < prev.id.size() && b < cur.id.size()) {  // merge on the sorted ids
            if (prev.id[a] < cur.id[b]) {
                ++a;
                continue;
            }
            if (cur.id[b] < prev.id[a]) {
                ++b;
                continue;
            }
            const double x0 = prev.g.x[a], z0 = prev.g.z[a];
            double dx = cur.g.x[b] - x0;
            dx -= L * std::round(dx / L);  // snapshots closer than L/2 of travel
            cur.unwrapped[b] = prev.unwrapped[a] + dx;
            const double s0 = z0 - (s_prev.at(x0) + h), s1 = cur.g.z[b] - (s_cur.at(cur.g.x[b]) + h);
            if ((s0 > 0) != (s1 > 0)) {
                const double f = s0 / (s0 - s1);
                Crossing c;
                c.grain = prev.id[a];
                c.t = prev.t + f * (cur.t - prev.t);
                c.x = prev.unwrapped[a] + f * dx;
                c.z = z0 + f * (cur.g.z[b] - z0);
                c.vx = prev.g.vx[a] + f * (cur.g.vx[b] - prev.g.vx[a]);
                c.vz = prev.g.vz[a] + f * (cur.g.vz[b] - prev.g.vz[a]);
                c.direction = s1 > 0 ? 1 : -1;
                log.crossings.push_back(c);
            }
            ++a;
            ++b;
        }
        prev = std::move(cur);
        s_prev = s_cur;
    }
    std::stable_sort(log.crossings.begin(), log.crossings.end(),
                     [](const Crossing& p, const Crossing& q) { return p.t < q.t; });
    return log;
}

}  // namespace ripples::calibrate
