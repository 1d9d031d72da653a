// Runs an engine over every point of a grid on a pool of threads, with a checkpoint file so
// that a killed sweep, rerun with the same command, continues where it stopped and ends with
// the same CSV byte for byte. Rows are formatted once, when computed, and never re-derived.
#pragma once

#include "ripples/io/params.hpp"
#include "ripples/sweep/grid.hpp"

#include <functional>
#include <string>
#include <vector>

namespace ripples::sweep {

// Evaluates one point: params with the grid coordinates applied, and the point's index (for
// per-point RNG streams). Returns one value per result column; NaN where undefined.
using Engine = std::function<std::vector<double>(const io::Params& point, std::size_t index)>;

struct RunOptions {
    int threads = 1;
    std::string checkpoint;      // path of the checkpoint file
    std::string fingerprint;     // identifies the command; a checkpoint of another command is refused
    bool force = false;          // ... unless this is set: then it is discarded
    bool progress = true;        // done/total, rate, ETA on stderr
    std::size_t stop_after = 0;  // testing: die (as if killed) after this many new points
    // Restrict to points with index % ranks == rank (MPI); rows of other points stay empty.
    int rank = 0, ranks = 1;
};

struct Rows {
    std::vector<std::string> text;            // formatted CSV row per point (coordinates, then results)
    std::vector<std::vector<double>> values;  // the same, parsed back from the text
};

Rows run(const Grid& grid, const io::Params& base, std::size_t result_columns, const Engine& engine,
         const RunOptions& options);

// Fill rows.values from rows.text (after rows were gathered from other processes).
void parse_values(Rows& rows);

// Apply point index's coordinates to a copy of base (throws InputError for invalid values).
io::Params point_params(const Grid& grid, const io::Params& base, std::size_t index);

std::string csv_number(double v);  // %.10g, "nan" for undefined

}  // namespace ripples::sweep
