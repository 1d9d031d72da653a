// Output conventions shared by every subcommand: a '#' header stating tool, version, units,
// parameters and seed; files written atomically (temp file, then rename); JSON summaries.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ripples::io {

std::string version();

// Lines "# key: value", in insertion order, opened by "# ripples <version> <tool>".
class Header {
public:
    explicit Header(std::string tool) : tool_(std::move(tool)) {}
    Header& add(const std::string& key, const std::string& value);
    std::string render() const;

private:
    std::string tool_;
    std::vector<std::pair<std::string, std::string>> lines_;
};

// Write to path.tmp.<pid> then rename over path, so readers never see half a file.
void write_atomically(const std::string& path, const std::string& content);

// A flat JSON object with keys in insertion order; NaN and empty optionals become null.
class JsonObject {
public:
    JsonObject& add(const std::string& key, double value);
    JsonObject& add(const std::string& key, std::optional<double> value);
    JsonObject& add(const std::string& key, const std::string& value);
    JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
    JsonObject& add(const std::string& key, long long value);
    JsonObject& add(const std::string& key, bool value) { return add_raw(key, value ? "true" : "false"); }
    JsonObject& add(const std::string& key, const JsonObject& value);
    JsonObject& add_raw(const std::string& key, const std::string& json);
    std::string str() const;

private:
    std::vector<std::pair<std::string, std::string>> items_;
};
std::string json_array(const std::vector<std::string>& items);
std::string json_string(const std::string& s);
std::string format_number(double v);  // shortest round-trip-ish, "null" for non-finite

}  // namespace ripples::io
