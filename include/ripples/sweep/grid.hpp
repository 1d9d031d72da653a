// The grid of a sweep: one axis per varied params key, "KEY=START:STOP[:log]:N".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ripples::sweep {

struct Axis {
    std::string key;  // dotted params key, e.g. "transport.mu"
    double start = 0, stop = 0;
    bool log = false;
    int count = 1;
    std::vector<double> values() const;
};

Axis parse_axis(const std::string& spec);  // throws InputError

// Cartesian product of the axes; point i has the last axis varying fastest.
class Grid {
public:
    explicit Grid(std::vector<Axis> axes);
    std::size_t size() const { return size_; }
    const std::vector<Axis>& axes() const { return axes_; }
    std::vector<double> coordinates(std::size_t index) const;

private:
    std::vector<Axis> axes_;
    std::vector<std::vector<double>> values_;
    std::size_t size_ = 1;
};

}  // namespace ripples::sweep
