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

}  // namespace

Rows run(const Grid& grid, const io::Params& base, std::size_t result_columns, const Engine& engine,
         const RunOptions& options) {
    const std::size_t n = grid.size();
    Rows rows;
    rows.text.assign(n, "");
    std::vector<char> done(n, 0);
    std::size_t mine = 0;
    for (std::size_t i = 0; i < n; ++i) mine += (i % options.ranks == static_cast<std::size_t>(options.rank));

    // Every point is validated before any work, so bad input fails fast with exit status 2.
    if (options.progress && n > 100000) std::fprintf(stderr, "sweep: checking the params of %zu points\n", n);
    for (std::size_t i = 0; i < n; ++i) {
        if (i % options.ranks != static_cast<std::size_t>(options.rank)) continue;
        try {
            point_params(grid, base, i).laws();
        } catch (const InputError& e) {
            std::string where;
            const auto c = grid.coordinates(i);
            for (std::size_t j = 0; j < c.size(); ++j) {
                if (j) where += ", ";
                where += grid.axes()[j].key + "=" + csv_number(c[j]);
            }
            throw InputError("sweep point " + std::to_string(i) + " (" + where + "): " + e.what());
        }
    }

    std::size_t resumed = 0;
    io::Journal journal(options.checkpoint, options.fingerprint, options.force);
    for (const auto& [i, text] : journal.completed())
        if (i < n && !done[i]) {
            rows.text[i] = text;
            done[i] = 1;
            ++resumed;
        }
    if (resumed && options.progress) std::cerr << "sweep: resumed " << resumed << " points from " << options.checkpoint << "\n";

    std::mutex lock;
    std::atomic<std::size_t> next{0};
    std::size_t finished = resumed, fresh = 0;
    const auto t0 = std::chrono::steady_clock::now();
    auto last_report = t0;
    std::exception_ptr failure;

    auto worker = [&] {
        for (std::size_t i; (i = next.fetch_add(1)) < n;) {
            if (done[i] || i % options.ranks != static_cast<std::size_t>(options.rank)) continue;
            std::string text;
            try {
                const std::vector<double> coords = grid.coordinates(i);
                const std::vector<double> values = engine(point_params(grid, base, i), i);
                if (values.size() != result_columns) throw std::logic_error("sweep engine returned the wrong number of values");
                for (double c : coords) text += csv_number(c) + ",";
                for (std::size_t j = 0; j < values.size(); ++j) {
                    if (j) text += ',';
                    text += csv_number(values[j]);
                }
            } catch (...) {
                std::lock_guard<std::mutex> g(lock);
                if (!failure) failure = std::current_exception();
                next = n;
                return;
            }
            std::lock_guard<std::mutex> g(lock);
            rows.text[i] = text;
            journal.append(i, text);
            ++finished;
            ++fresh;
            if (options.stop_after && fresh >= options.stop_after) std::_Exit(3);  // as if killed
            const auto now = std::chrono::steady_clock::now();
            if (options.progress && (now - last_report > std::chrono::seconds(1) || finished == mine)) {
                last_report = now;
                const double secs = std::chrono::duration<double>(now - t0).count();
                const double rate = fresh / std::max(secs, 1e-9);
                std::fprintf(stderr, "sweep: %zu/%zu points, %.1f/s, ETA %.0f s\n", finished, mine, rate,
                             (mine - finished) / std::max(rate, 1e-9));
            }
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
