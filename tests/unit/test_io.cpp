// The files that carry a run across a kill: the journal of finished items, the checkpoint
// container and its payload codec, the space-time NetCDF; the JSON of every --summary.
#include "ripples/error.hpp"
#include "ripples/io/binary.hpp"
#include "ripples/io/journal.hpp"
#include "ripples/io/netcdf.hpp"
#include "ripples/io/output.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>

namespace ripples::io {
namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("ripples_test_io_" + std::to_string(::getpid()) + "_" + name))
        .string();
}

std::string read_all(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

TEST(Journal, ResumesFinishedItemsAndDropsALineCutShort) {
    const std::string path = temp_path("journal");
    {
        Journal j(path, "cmd-A");
        j.append(3, "0x1p-2,7");
        j.append(0, "first");
    }
    write_all(path, read_all(path) + "5,half a li");  // killed mid-line: no newline
    Journal again(path, "cmd-A");
    ASSERT_EQ(again.completed().size(), 2u);
    EXPECT_EQ(again.completed().at(3), "0x1p-2,7");
    EXPECT_EQ(again.completed().at(0), "first");
    again.remove();
    EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Journal, RefusesAnotherCommandsJournalAndAChangedLine) {
    const std::string path = temp_path("journal_foreign");
    { Journal(path, "cmd-A").append(1, "done"); }
    EXPECT_THROW(Journal(path, "cmd-B"), InputError);
    { Journal(path, "cmd-A").append(2, "more"); }
    std::string text = read_all(path);
    text.replace(text.find("done"), 4, "DONE");
    write_all(path, text);
    EXPECT_THROW(Journal(path, "cmd-A"), InputError);
    Journal forced(path, "cmd-B", true);  // --force: another command's journal discarded
    EXPECT_TRUE(forced.completed().empty());
    forced.remove();
}

TEST(Checkpoint, RoundTripsAPayloadAndRefusesCorruptOrForeignFiles) {
    const std::string path = temp_path("checkpoint");
    BinaryWriter w;
    w.scalar(42.5);
    w.array(std::vector<int>{1, 2, 3});
    w.scalar<std::uint8_t>(7);
    write_checkpoint(path, "RIPPLES-TEST", "print-1", w.bytes());

    const auto payload = read_checkpoint(path, "RIPPLES-TEST", "print-1");
    ASSERT_TRUE(payload.has_value());
    BinaryReader r(*payload, path);
    double x = 0;
    std::vector<int> v;
    std::uint8_t b = 0;
    r.scalar(x);
    r.array(v);
    r.scalar(b);
    EXPECT_EQ(x, 42.5);
    EXPECT_EQ(v, (std::vector<int>{1, 2, 3}));
    EXPECT_EQ(b, 7);
    EXPECT_THROW(r.scalar(x), InputError);  // reading past the end

    EXPECT_FALSE(read_checkpoint(temp_path("absent"), "RIPPLES-TEST", "print-1").has_value());
    EXPECT_THROW(read_checkpoint(path, "RIPPLES-TEST", "print-2"), InputError);        // another command
    EXPECT_THROW(read_checkpoint(path, "RIPPLES-OTHER", "print-1"), InputError);       // another layout
    EXPECT_FALSE(read_checkpoint(path, "RIPPLES-TEST", "print-2", true).has_value());  // --force discards it

    std::string bytes = read_all(path);
    bytes[bytes.size() - 3] ^= 0x5A;  // one flipped byte of the payload
    write_all(path, bytes);
    EXPECT_THROW(read_checkpoint(path, "RIPPLES-TEST", "print-1"), InputError);
    write_all(path, bytes.substr(0, bytes.size() - 4));  // truncated
    EXPECT_THROW(read_checkpoint(path, "RIPPLES-TEST", "print-1"), InputError);
    std::remove(path.c_str());
}

TEST(Checkpoint, RefusesAnArrayLengthBeyondThePayload) {
    BinaryWriter w;
    w.scalar<std::uint64_t>(1000000);  // claims a million doubles, holds none
    BinaryReader r(w.bytes(), "test");
    std::vector<double> v;
    EXPECT_THROW(r.array(v), InputError);
}

TEST(NetCdf, SpaceTimeRoundTrips) {
    const std::string path = temp_path("spacetime.nc");
    SpaceTime s;
    s.x = {0.5, 1.5, 2.5};
    s.t = {0, 10};
    s.z = {0.f, 1.5f, -2.25f, 3.f, 4.f, 5.f};
    s.attributes["seed"] = "17";
    s.attributes["units_note"] = "x and z in d";
    write_spacetime(path, s);
    const SpaceTime back = read_spacetime(path);
    EXPECT_EQ(back.x, s.x);
    EXPECT_EQ(back.t, s.t);
    EXPECT_EQ(back.z, s.z);
    EXPECT_EQ(back.attributes.at("seed"), "17");
    EXPECT_EQ(back.attributes.at("units_note"), "x and z in d");
    write_all(path, "not a NetCDF file");
    EXPECT_THROW(read_spacetime(path), InputError);
    std::remove(path.c_str());
    EXPECT_THROW(read_spacetime(path), InputError);
}

// Scripts read --summary by key; a key out of order, an unescaped quote or a NaN printed as such
// breaks json.loads and jq.
TEST(Json, KeysInOrderNonFiniteAsNullNestedAndEscaped) {
    JsonObject inner;
    inner.add("p95", std::vector<double>{1.5, NAN}).add("n", 3LL);
    JsonObject j;
    j.add("zeta", 0.25).add("alpha", INFINITY).add("empty", std::optional<double>()).add("ok", true);
    j.add("path", "a \"quoted\" \\ name\n").add("inner", inner).add("none", std::optional<JsonObject>());
    EXPECT_EQ(j.str(), R"({"zeta":0.25,"alpha":null,"empty":null,"ok":true,"path":"a \"quoted\" \\ name\n",)"
                       R"("inner":{"p95":[1.5,null],"n":3},"none":null})");
    JsonObject copy = j;
    copy.add("zeta", 1e-300);  // a repeated key replaces the value in place
    EXPECT_EQ(copy.str().substr(0, 18), R"({"zeta":1e-300,"al)");
    EXPECT_EQ(j.str().substr(0, 13), R"({"zeta":0.25,)");
    JsonObject tail;
    tail.add("ok", false).add("last", 2.0);
    j.merge(tail);
    EXPECT_NE(j.str().find(R"("ok":false,"path")"), std::string::npos);
    EXPECT_EQ(j.str().substr(j.str().size() - 23), R"("none":null,"last":2.0})");
}

}  // namespace
}  // namespace ripples::io
