#include "ripples/dem/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ripples::dem {

CellGrid::CellGrid(double length, double height, double min_size, std::size_t grains) : length_(length) {
    nx_ = std::max(3, static_cast<int>(std::floor(length / min_size)));
    nz_ = std::max(3, static_cast<int>(std::ceil(height / min_size)));
    wx_ = length / nx_;
    wz_ = min_size;
    inv_wx_ = 1.0 / wx_;
    inv_wz_ = 1.0 / wz_;
    head_.assign(static_cast<std::size_t>(nx_) * nz_, -1);
    next_.assign(grains, -1);
    cell_.assign(grains, -1);
}

void CellGrid::insert(int grain, int c) {
    next_[static_cast<std::size_t>(grain)] = head_[static_cast<std::size_t>(c)];
    head_[static_cast<std::size_t>(c)] = grain;
    cell_[static_cast<std::size_t>(grain)] = c;
}

void CellGrid::remove(int grain, int c) {
    int* link = &head_[static_cast<std::size_t>(c)];
    while (*link != grain) {
        if (*link < 0) throw std::logic_error("CellGrid::remove: grain not in its cell");
        link = &next_[static_cast<std::size_t>(*link)];
    }
    *link = next_[static_cast<std::size_t>(grain)];
    cell_[static_cast<std::size_t>(grain)] = -1;
}

}  // namespace ripples::dem
