// Cell lists on the periodic x-z plane: cells at least one largest diameter wide, so every
// contact of a grain is with a grain in its own or one of the 8 neighbouring cells. Each cell
// is a singly linked list (head, next), so resting grains stay put and only moving grains are
// relinked; rows above the top hold everything higher (free flight, rare contacts).
#pragma once

#include <cstdint>
#include <vector>

namespace ripples::dem {

class CellGrid {
public:
    CellGrid() = default;
    CellGrid(double length, double height, double min_size, std::size_t grains);

    int columns() const { return nx_; }
    int rows() const { return nz_; }
    double cell_width() const { return wx_; }
    double length() const { return length_; }
    int cell_of(double x, double z) const {
        int cx = static_cast<int>(x * inv_wx_), cz = static_cast<int>(z * inv_wz_);
        cx = cx < 0 ? 0 : (cx >= nx_ ? nx_ - 1 : cx);
        cz = z < 0 ? 0 : (cz >= nz_ ? nz_ - 1 : cz);
        return cz * nx_ + cx;
    }
    void insert(int grain, int cell);
    void remove(int grain, int cell);
    void move(int grain, int from, int to) {
        remove(grain, from);
        insert(grain, to);
    }
    int head(int cell) const { return head_[static_cast<std::size_t>(cell)]; }
    int next(int grain) const { return next_[static_cast<std::size_t>(grain)]; }
    int cell(int grain) const { return cell_[static_cast<std::size_t>(grain)]; }

    // The 9 cells around `cell` with the x shift (0, +L, -L) to add to a neighbour's x.
    struct Neighbour {
        int cell;
        double shift;
    };
    int neighbours(int cell, Neighbour (&out)[9]) const {
        const int cx = cell % nx_, cz = cell / nx_;
        const int left = cx == 0 ? nx_ - 1 : cx - 1, right = cx == nx_ - 1 ? 0 : cx + 1;
        const double ls = cx == 0 ? -length_ : 0.0, rs = cx == nx_ - 1 ? length_ : 0.0;
        int n = 0;
        for (int z = cz > 0 ? cz - 1 : 0; z <= cz + 1 && z < nz_; ++z) {
            out[n++] = {z * nx_ + left, ls};
            out[n++] = {z * nx_ + cx, 0.0};
            out[n++] = {z * nx_ + right, rs};
        }
        return n;
    }

    // The lists themselves (their order fixes the order forces are summed in), for checkpoints.
    std::vector<int>& heads() { return head_; }
    std::vector<int>& links() { return next_; }
    std::vector<int>& cells() { return cell_; }
    const std::vector<int>& heads() const { return head_; }
    const std::vector<int>& links() const { return next_; }
    const std::vector<int>& cells() const { return cell_; }

private:
    double length_ = 0, wx_ = 1, wz_ = 1, inv_wx_ = 1, inv_wz_ = 1;
    int nx_ = 0, nz_ = 0;
    std::vector<int> head_, next_, cell_;
};

}  // namespace ripples::dem
