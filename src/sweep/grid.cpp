#include "ripples/sweep/grid.hpp"

#include "ripples/error.hpp"

#include <cmath>
#include <cstdlib>
#include <sstream>

namespace ripples::sweep {

std::vector<double> Axis::values() const {
    std::vector<double> v(count);
    for (int i = 0; i < count; ++i) {
        const double f = count == 1 ? 0.0 : double(i) / (count - 1);
        v[i] = log ? start * std::pow(stop / start, f) : start + (stop - start) * f;
    }
    return v;
}

Axis parse_axis(const std::string& spec) {
    const auto fail = [&](const std::string& why) -> Axis {
        throw InputError("--vary", "--vary " + spec + ": " + why +
                                       " (form KEY=START:STOP[:log]:N, e.g. transport.mu=20:5000:log:40)");
    };
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) return fail("no KEY=");
    Axis a;
    a.key = spec.substr(0, eq);
    std::vector<std::string> parts;
    std::stringstream rest(spec.substr(eq + 1));
    for (std::string p; std::getline(rest, p, ':');) parts.push_back(p);
    if (parts.size() == 4) {
        if (parts[2] != "log" && parts[2] != "lin") return fail("third field must be log or lin");
        a.log = parts[2] == "log";
        parts.erase(parts.begin() + 2);
    }
    if (parts.size() != 3) return fail("need START:STOP:N");
    auto number = [&](const std::string& s, const char* what) {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0' || !std::isfinite(v))
            fail(std::string(what) + " '" + s + "' is not a finite number");
        return v;
    };
    a.start = number(parts[0], "START");
    a.stop = number(parts[1], "STOP");
    const double n = number(parts[2], "N");
    if (n < 1 || n > 1e6 || n != std::floor(n)) return fail("N must be a whole number in [1, 1e6]");
    a.count = static_cast<int>(n);
    if (a.log && !(a.start > 0 && a.stop > 0)) return fail("a log axis needs START > 0 and STOP > 0");
    return a;
}

Grid::Grid(std::vector<Axis> axes) : axes_(std::move(axes)) {
    if (axes_.empty()) throw InputError("--vary", "--vary: give at least one axis");
    for (const Axis& a : axes_) {
        values_.push_back(a.values());
        size_ *= values_.back().size();
    }
    if (size_ > 100000000) throw InputError("--vary", "--vary: more than 1e8 points");
}

std::vector<double> Grid::coordinates(std::size_t index) const {
    std::vector<double> c(axes_.size());
    for (std::size_t j = axes_.size(); j-- > 0;) {
        const std::size_t n = values_[j].size();
        c[j] = values_[j][index % n];
        index /= n;
    }
    return c;
}

}  // namespace ripples::sweep
