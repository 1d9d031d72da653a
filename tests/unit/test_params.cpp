// params/*.toml: the shipped files load, and every kind of bad input names file:line:col.
#include "ripples/error.hpp"
#include "ripples/io/params.hpp"
#include "test_helpers.hpp"

#include <gtest/gtest.h>

using namespace ripples;

namespace {
const char* kValid = R"([transport]
mu = 750
alpha = 0
l_min = 0.1
gamma_n = 0.4
gamma_eps = 0.25
eps_1d = 1
gamma_theta = 0.24
cot_theta_1d = 0.95
)";

std::string error_of(const std::string& text) {
    try {
        io::parse_params(text, "test.toml");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

std::string replace(std::string s, const std::string& from, const std::string& to) {
    s.replace(s.find(from), from.size(), to);
    return s;
}
}  // namespace

TEST(Params, ShippedFilesLoad) {
    for (const char* name : {"mars.toml", "earth.toml", "titan.toml", "venus.toml", "extended-data.toml"}) {
        const io::Params p = io::load_params(test::params_path(name));
        EXPECT_GT(p.transport.mu, 0) << name;
    }
    const io::Params venus = io::load_params(test::params_path("venus.toml"));
    EXPECT_EQ(venus.planet->name, "Venus");
    EXPECT_DOUBLE_EQ(*venus.planet->density_ratio, 50);
    EXPECT_DOUBLE_EQ(*venus.sigma_dem_over_pred, 0.29);
    EXPECT_DOUBLE_EQ(venus.transport.alpha, 0.38);
    EXPECT_EQ(venus.lag, LagShape::exponential);
}

TEST(Params, TransportOnlyIsValid) { EXPECT_EQ(error_of(kValid), ""); }

TEST(Params, MalformedTomlNamesLineAndColumn) {
    const std::string e = error_of(replace(kValid, "mu = 750", "mu = = 750"));
    EXPECT_NE(e.find("test.toml:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("malformed TOML"), std::string::npos) << e;
}

TEST(Params, UnknownKeysAreErrors) {
    const std::string e = error_of(replace(kValid, "mu = 750", "mu = 750\nmuu = 3"));
    EXPECT_NE(e.find("test.toml:3:"), std::string::npos) << e;
    EXPECT_NE(e.find("unknown key transport.muu"), std::string::npos) << e;
    EXPECT_NE(error_of(std::string(kValid) + "[wind]\nu = 1\n").find("unknown key"), std::string::npos);
}

TEST(Params, MissingKeysAreErrors) {
    const std::string e = error_of(replace(kValid, "gamma_n = 0.4\n", ""));
    EXPECT_NE(e.find("missing key gamma_n"), std::string::npos) << e;
    EXPECT_NE(error_of("[planet]\nname = \"x\"\n").find("missing table [transport]"), std::string::npos);
}

TEST(Params, BadValuesNameKeyValueAndAllowed) {
    std::string e = error_of(replace(kValid, "mu = 750", "mu = nan"));
    EXPECT_NE(e.find("test.toml:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("finite"), std::string::npos) << e;
    e = error_of(replace(kValid, "mu = 750", "mu = -750"));
    EXPECT_NE(e.find("test.toml:2:"), std::string::npos) << e;
    EXPECT_NE(e.find("transport.mu = -750"), std::string::npos) << e;
    e = error_of(replace(kValid, "mu = 750", "mu = \"big\""));
    EXPECT_NE(e.find("must be a number"), std::string::npos) << e;
    e = error_of(replace(kValid, "l_min = 0.1", "l_min = 0"));
    EXPECT_NE(e.find("transport.l_min = 0"), std::string::npos) << e;
    EXPECT_NE(e.find("test.toml:4:"), std::string::npos) << e;
    e = error_of(
        replace(replace(replace(kValid, "alpha = 0", "alpha = 0.2"), "gamma_n = 0.4", "gamma_n = -0.3"),
                "l_min = 0.1", "l_min = 0"));
    EXPECT_NE(e.find("diverges"), std::string::npos) << e;
    e = error_of(std::string(kValid) + "[lag]\nshape = \"gaussian\"\n");
    EXPECT_NE(e.find("allowed are \"exponential\" and \"fixed\""), std::string::npos) << e;
}

TEST(Params, TablesAreReadAndChecked) {
    const std::string table =
        std::string(kValid) +
        "[table]\nl = [1, 2, 4]\nP0 = [1, 0.5, 0.25]\nn_up = [0.5, 1, 2]\neps = [1, 1.2, 1.4]\n"
        "cot_theta = [1, 1, 1]\n";
    const io::Params p = io::parse_params(table, "t.toml");
    ASSERT_TRUE(p.table.has_value());
    EXPECT_EQ(p.table->l.size(), 3u);
    EXPECT_NO_THROW(p.laws(io::LawsForm::table));
    const std::string e = error_of(replace(table, "P0 = [1, 0.5, 0.25]", "P0 = [1, -0.5, 0.25]"));
    EXPECT_NE(e.find("table.P0[1] = -0.5"), std::string::npos) << e;
    EXPECT_NE(e.find("test.toml:"), std::string::npos) << e;
}

// [replicates]: one array per fitted parameter, replicate j of each building replicate j of the
// laws (l_min from [transport]); unequal lengths, missing keys and unknown keys are errors.
TEST(Params, ReplicatesAreReadAndChecked) {
    const std::string text = std::string(kValid) +
                             "[replicates]\nmu = [700, 800]\nalpha = [0.01, -0.01]\ngamma_n = [0.38, "
                             "0.42]\ngamma_eps = [0.2, 0.3]\n"
                             "eps_1d = [0.9, 1.1]\ngamma_theta = [0.2, 0.28]\ncot_theta_1d = [0.9, 1.0]\n";
    const io::Params p = io::parse_params(text, "r.toml");
    ASSERT_EQ(p.replicates.size(), 2u);
    EXPECT_EQ(p.replicates[1].mu, 800);
    EXPECT_EQ(p.replicates[0].alpha, 0.01);
    EXPECT_EQ(p.replicates[1].cot_theta_1d, 1.0);
    EXPECT_EQ(p.replicates[0].l_min, 0.1);
    std::string e = error_of(replace(text, "mu = [700, 800]", "mu = [700, 800, 900]"));
    EXPECT_NE(e.find("replicates.mu has 3 values, the other keys 2"), std::string::npos) << e;
    e = error_of(replace(text, "mu = [700, 800]\n", ""));
    EXPECT_NE(e.find("[replicates] is missing key mu"), std::string::npos) << e;
    e = error_of(text + "l_min = [0.1, 0.1]\n");
    EXPECT_NE(e.find("unknown key replicates.l_min"), std::string::npos) << e;
}

TEST(Params, SetNumberForSweeps) {
    io::Params p = io::parse_params(kValid, "x.toml");
    p.set_number("transport.mu", 100);
    EXPECT_DOUBLE_EQ(p.transport.mu, 100);
    EXPECT_DOUBLE_EQ(p.get_number("transport.mu"), 100);
    EXPECT_THROW(p.set_number("transport.nope", 1), InputError);
}
