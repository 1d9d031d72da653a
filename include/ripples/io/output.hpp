// Output conventions shared by every subcommand: a '#' header stating tool, version, units,
// parameters and seed; files written atomically (temp file, then rename); JSON summaries.
#pragma once

#include <memory>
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

// A JSON object with keys in insertion order (nlohmann::ordered_json underneath); NaN, infinities
// and empty optionals become null.
class JsonObject {
public:
    JsonObject();
    JsonObject(const JsonObject& o);
    JsonObject(JsonObject&& o) noexcept;
    JsonObject& operator=(JsonObject o) noexcept;
    ~JsonObject();
    JsonObject& add(const std::string& key, double value);
    JsonObject& add(const std::string& key, std::optional<double> value);
    JsonObject& add(const std::string& key, const std::string& value);
    JsonObject& add(const std::string& key, const char* value) { return add(key, std::string(value)); }
    JsonObject& add(const std::string& key, long long value);
    JsonObject& add(const std::string& key, bool value);
    JsonObject& add(const std::string& key, const JsonObject& value);
    JsonObject& add(const std::string& key, const std::optional<JsonObject>& value);  // null when empty
    JsonObject& add(const std::string& key, const std::vector<double>& values);
    JsonObject& merge(const JsonObject& other);  // other's keys appended (or replaced) in its order
    std::string str() const;                     // one line

private:
    struct Value;
    std::unique_ptr<Value> v_;
};
std::string format_number(double v);  // shortest round-trip-ish, "null" for non-finite
std::string format_exact(double v);   // 17 significant digits: read back, the same double
std::string show_number(double v);    // for messages: %.10g, and nan, inf, -inf as such
// InputError(key): "key = value: must be <allowed>", the one form of every range check's message.
[[noreturn]] void reject(const std::string& key, double value, const std::string& allowed);
// The range check itself: reject(key, value, allowed) unless `ok` (write `ok` so that NaN fails it).
inline void require(const std::string& key, double value, bool ok, const std::string& allowed) {
    if (!ok) reject(key, value, allowed);
}

// Refuse, before any allocation, a request whose estimated memory exceeds 80 % of this
// machine's physical memory: InputError(key) saying how much it needs and what the machine has.
void require_memory(const std::string& key, double bytes, const std::string& what);

// An exclusive lock on an output directory (the file .ripples.lock in it, holding the PID of the
// run), released when the object goes. A second run on the same directory is refused.
class OutputLock {
public:
    OutputLock() = default;
    explicit OutputLock(int fd) : fd_(fd) {}
    OutputLock(OutputLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
    OutputLock& operator=(OutputLock&& o) noexcept;
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;
    ~OutputLock();

private:
    int fd_ = -1;
};

// The output directory of a run: created if missing, locked for this run. InputError("--out")
// naming the path and the reason when it is empty, a file, cannot be created or written, or is
// being written by another run (named by its PID).
[[nodiscard]] OutputLock prepare_output_directory(const std::string& path);

}  // namespace ripples::io
