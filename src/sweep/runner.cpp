#include "ripples/sweep/runner.hpp"

#include "ripples/error.hpp"
#include "ripples/parallel.hpp"
#include "ripples/io/journal.hpp"
#include "ripples/io/output.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

namespace ripples::sweep {

std::string csv_number(double v) {
    if (!std::isfinite(v)) return "nan";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

io::Params point_params(const Grid& grid, const io::Params& base, std::size_t index) {
    io::Params p = base;
    const std::vector<double> c = grid.coordinates(index);
    for (std::size_t j = 0; j < c.size(); ++j) p.set_number(grid.axes()[j].key, c[j]);
    return p;
}

namespace {

std::vector<double> parse_row(const std::string& row) {
    std::vector<double> v;
    std::stringstream s(row);
    for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::strtod(cell.c_str(), nullptr));
    return v;
}

bool is_mine(std::size_t i, const RunOptions& o) { return i % o.ranks == static_cast<std::size_t>(o.rank); }

// Every point is validated before any work, so bad input fails fast with exit status 2.
void validate_points(const Grid& grid, const io::Params& base, const RunOptions& options) {
    const std::size_t n = grid.size();
    if (options.progress && n > 100000) std::fprintf(stderr, "sweep: checking the params of %zu points\n", n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!is_mine(i, options)) continue;
        try {
            point_params(grid, base, i).laws();
        } catch (const InputError& e) {
            std::string where;
            const auto c = grid.coordinates(i);
            for (std::size_t j = 0; j < c.size(); ++j)
                where += (j ? ", " : "") + grid.axes()[j].key + "=" + csv_number(c[j]);
            throw InputError("sweep point " + std::to_string(i) + " (" + where + "): " + e.what());
        }
    }
}

// One point's CSV row: its coordinates, then the engine's values.
std::string row_text(const Grid& grid, const io::Params& base, const Engine& engine, std::size_t i,
                     std::size_t result_columns) {
    const std::vector<double> values = engine(point_params(grid, base, i), i);
    if (values.size() != result_columns)
        throw std::logic_error("sweep engine returned the wrong number of values");
    std::string text;
    for (double c : grid.coordinates(i)) text += csv_number(c) + ",";
    for (std::size_t j = 0; j < values.size(); ++j) {
        if (j) text += ',';
        text += csv_number(values[j]);
    }
    return text;
}

// done/total, rate and ETA on stderr, at most once a second (and at the end).
class Progress {
public:
    Progress(std::size_t resumed, std::size_t mine, bool on) : finished_(resumed), mine_(mine), on_(on) {}
    std::size_t fresh() const { return fresh_; }
    void point_done() {
        ++finished_;
        ++fresh_;
        const auto now = std::chrono::steady_clock::now();
        if (!on_ || !(now - last_ > std::chrono::seconds(1) || finished_ == mine_)) return;
        last_ = now;
        const double rate = fresh_ / std::max(std::chrono::duration<double>(now - t0_).count(), 1e-9);
        std::fprintf(stderr, "sweep: %zu/%zu points, %.1f/s, ETA %.0f s\n", finished_, mine_, rate,
                     (mine_ - finished_) / std::max(rate, 1e-9));
    }

private:
    std::size_t finished_, fresh_ = 0, mine_;
    bool on_;
    const std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last_ = t0_;
};

}  // namespace

Rows run(const Grid& grid, const io::Params& base, std::size_t result_columns, const Engine& engine,
         const RunOptions& options) {
    const std::size_t n = grid.size();
    Rows rows;
    rows.text.assign(n, "");
    std::vector<char> done(n, 0);
    std::size_t mine = 0;
    for (std::size_t i = 0; i < n; ++i) mine += is_mine(i, options);
    validate_points(grid, base, options);

    std::size_t resumed = 0;
    io::Journal journal(options.checkpoint, options.fingerprint, options.force);
    for (const auto& [i, text] : journal.completed())
        if (i < n && !done[i]) {
            rows.text[i] = text;
            done[i] = 1;
            ++resumed;
        }
    if (resumed && options.progress)
        std::cerr << "sweep: resumed " << resumed << " points from " << options.checkpoint << "\n";

    std::mutex lock;
    std::atomic<std::size_t> next{0};
    Progress progress(resumed, mine, options.progress);
    std::exception_ptr failure;
    auto worker = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < n;) {
            if (done[i] || !is_mine(i, options)) continue;
            std::string text;
            try {
                text = row_text(grid, base, engine, i, result_columns);
            } catch (...) {
                std::lock_guard<std::mutex> g(lock);
                if (!failure) failure = std::current_exception();
                next = n;
                return;
            }
            std::lock_guard<std::mutex> g(lock);
            rows.text[i] = text;
            journal.append(i, text);
            progress.point_done();
            if (options.stop_after && progress.fresh() >= options.stop_after) std::_Exit(3);  // as if killed
        }
    };
    run_on_threads(options.threads, worker);
    if (failure) std::rethrow_exception(failure);
    parse_values(rows);
    return rows;
}

void parse_values(Rows& rows) {
    rows.values.assign(rows.text.size(), {});
    for (std::size_t i = 0; i < rows.text.size(); ++i)
        if (!rows.text[i].empty()) rows.values[i] = parse_row(rows.text[i]);
}

}  // namespace ripples::sweep
