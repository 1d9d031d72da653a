// The sweep's grid and runner: axes as written, the point order, and a killed sweep that resumes
// to the same rows as one run straight through.
#include "ripples/error.hpp"
#include "ripples/io/params.hpp"
#include "ripples/sweep/grid.hpp"
#include "ripples/sweep/runner.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unistd.h>

namespace ripples::sweep {
namespace {

TEST(SweepGrid, AxesAsWrittenAndTheLastVaryingFastest) {
    const Axis lin = parse_axis("transport.mu=10:50:5");
    EXPECT_EQ(lin.key, "transport.mu");
    EXPECT_EQ(lin.values(), (std::vector<double>{10, 20, 30, 40, 50}));
    const std::vector<double> lg = parse_axis("transport.mu=10:1000:log:3").values();
    ASSERT_EQ(lg.size(), 3u);
    EXPECT_NEAR(lg[1], 100, 1e-9);
    EXPECT_NEAR(lg[2], 1000, 1e-9);
    for (const char* bad : {"transport.mu", "transport.mu=1:2", "transport.mu=1:2:0",
                            "transport.mu=0:10:log:4", "transport.mu=a:2:3", "=1:2:3"})
        EXPECT_THROW(parse_axis(bad), InputError) << bad;
    const Grid g({parse_axis("transport.mu=1:2:2"), parse_axis("transport.gamma_n=0.1:0.3:3")});
    ASSERT_EQ(g.size(), 6u);
    EXPECT_EQ(g.coordinates(0), (std::vector<double>{1, 0.1}));
    EXPECT_EQ(g.coordinates(1)[0], 1);
    EXPECT_NEAR(g.coordinates(1)[1], 0.2, 1e-12);
    EXPECT_EQ(g.coordinates(3)[0], 2);
}

TEST(SweepRunner, AKilledSweepResumesToTheSameRows) {
    const io::Params base = io::load_params(test::params_path("earth.toml"));
    const Grid g({parse_axis("transport.mu=100:1000:log:7"), parse_axis("transport.gamma_n=0.2:0.5:3")});
    // A deterministic engine of the point's params and index.
    const Engine engine = [](const io::Params& p, std::size_t i) {
        return std::vector<double>{std::log(p.get_number("transport.mu")) * p.get_number("transport.gamma_n"),
                                   double(i)};
    };
    RunOptions o;
    o.progress = false;
    o.threads = 2;
    const Rows straight = run(g, base, 2, engine, o);

    const std::string checkpoint = (std::filesystem::temp_directory_path() /
                                    ("ripples_test_sweep_" + std::to_string(::getpid()) + ".journal"))
                                       .string();
    o.checkpoint = checkpoint;
    o.fingerprint = "sweep-test";
    o.stop_after = 5;
    EXPECT_EXIT(run(g, base, 2, engine, o), ::testing::ExitedWithCode(3), "");
    ASSERT_TRUE(std::filesystem::exists(checkpoint));
    o.stop_after = 0;
    std::size_t calls = 0;
    const Engine counting = [&](const io::Params& p, std::size_t i) {
        ++calls;
        return engine(p, i);
    };
    o.threads = 1;
    const Rows resumed = run(g, base, 2, counting, o);
    EXPECT_EQ(resumed.text, straight.text);
    EXPECT_LE(calls, g.size() - 5);  // the points the killed run finished are not recomputed

    o.fingerprint = "another-command";
    EXPECT_THROW(run(g, base, 2, engine, o), InputError);
    std::remove(checkpoint.c_str());
}

}  // namespace
}  // namespace ripples::sweep
