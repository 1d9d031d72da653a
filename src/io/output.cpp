#include "ripples/io/output.hpp"

#include "ripples/error.hpp"
#include "ripples/version.hpp"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

namespace ripples::io {

std::string version() { return RIPPLES_VERSION; }

Header& Header::add(const std::string& key, const std::string& value) {
    lines_.emplace_back(key, value);
    return *this;
}

std::string Header::render() const {
    std::string s = "# ripples " + version() + " " + tool_ + "\n";
    for (const auto& [k, v] : lines_) s += "# " + k + ": " + v + "\n";
    return s;
}

void write_atomically(const std::string& path, const std::string& content) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw InputError(path + ": cannot write (" + std::strerror(errno) + ")");
        out << content;
        out.flush();
        if (!out) {
            const std::string why = std::strerror(errno);
            out.close();
            std::remove(tmp.c_str());  // a failed write (a full disk) leaves nothing behind
            throw InputError(path + ": write failed (" + why + ")");
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        throw InputError(path + ": cannot rename the finished file into place (" + why + ")");
    }
}

std::string format_number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

std::string format_exact(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string show_number(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", v);
    return buf;
}

void reject(const std::string& key, double value, const std::string& allowed) {
    throw InputError(key, key + " = " + show_number(value) + ": must be " + allowed);
}

void require_memory(const std::string& key, double bytes, const std::string& what) {
    const double machine =
        static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE));
    if (std::isfinite(bytes) && bytes <= 0.8 * machine) return;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s needs about %.3g GiB of memory; this machine has %.3g GiB",
                  what.c_str(), bytes / 1073741824.0, machine / 1073741824.0);
    throw InputError(key, buf);
}

OutputLock& OutputLock::operator=(OutputLock&& o) noexcept {
    std::swap(fd_, o.fd_);
    return *this;
}

OutputLock::~OutputLock() {
    if (fd_ >= 0) close(fd_);  // closing releases the flock
}

namespace {
// Temp files "NAME.tmp.PID" of writes killed midway, whose process is gone.
void remove_stale_temp_files(const std::string& path) {
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
        const std::string name = entry.path().filename().string();
        const std::size_t at = name.rfind(".tmp.");
        if (at == std::string::npos) continue;
        const std::string digits = name.substr(at + 5);
        if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
        const long owner = std::strtol(digits.c_str(), nullptr, 10);
        if (owner != getpid() && kill(static_cast<pid_t>(owner), 0) != 0 && errno == ESRCH)
            std::filesystem::remove(entry.path(), ec);
    }
}
}  // namespace

OutputLock prepare_output_directory(const std::string& path) {
    if (path.empty()) throw InputError("--out", "--out: the output directory must not be empty");
    std::error_code ec;
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec))
        throw InputError("--out", "--out " + path + ": exists and is not a directory");
    std::filesystem::create_directories(path, ec);
    if (ec) throw InputError("--out", "--out " + path + ": cannot create the directory: " + ec.message());
    if (access(path.c_str(), W_OK | X_OK) != 0)
        throw InputError("--out",
                         "--out " + path + ": cannot write in the directory: " + std::strerror(errno));
    const std::string file = path + "/.ripples.lock";
    const int fd = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
        throw InputError("--out", "--out " + path + ": cannot create " + file + ": " + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        char holder[32] = {};
        const ssize_t n = pread(fd, holder, sizeof holder - 1, 0);
        close(fd);
        throw InputError("--out", "--out " + path + ": another ripples run (PID " +
                                      std::string(holder, n > 0 ? static_cast<std::size_t>(n) : 0) +
                                      ") is writing there; wait for it or choose another directory");
    }
    remove_stale_temp_files(path);
    const std::string pid = std::to_string(getpid());
    // Without the PID the lock still holds; only a refused second run's message is poorer.
    [[maybe_unused]] const bool recorded =
        ftruncate(fd, 0) == 0 && pwrite(fd, pid.data(), pid.size(), 0) >= 0;
    return OutputLock(fd);
}

struct JsonObject::Value {
    nlohmann::ordered_json json = nlohmann::ordered_json::object();
};

namespace {
nlohmann::ordered_json number(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}
}  // namespace

JsonObject::JsonObject() : v_(std::make_unique<Value>()) {}
JsonObject::JsonObject(const JsonObject& o) : v_(std::make_unique<Value>(*o.v_)) {}
JsonObject::JsonObject(JsonObject&& o) noexcept : v_(std::move(o.v_)) {}
JsonObject& JsonObject::operator=(JsonObject o) noexcept {
    v_.swap(o.v_);
    return *this;
}
JsonObject::~JsonObject() = default;

JsonObject& JsonObject::add(const std::string& key, double value) {
    v_->json[key] = number(value);
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, std::optional<double> value) {
    return add(key, value.value_or(NAN));
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
    v_->json[key] = value;
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, long long value) {
    v_->json[key] = value;
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, bool value) {
    v_->json[key] = value;
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const JsonObject& value) {
    v_->json[key] = value.v_->json;
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::optional<JsonObject>& value) {
    if (value) return add(key, *value);
    v_->json[key] = nullptr;
    return *this;
}
JsonObject& JsonObject::add(const std::string& key, const std::vector<double>& values) {
    auto array = nlohmann::ordered_json::array();
    for (double v : values) array.push_back(number(v));
    v_->json[key] = std::move(array);
    return *this;
}

JsonObject& JsonObject::merge(const JsonObject& other) {
    for (const auto& [key, value] : other.v_->json.items()) v_->json[key] = value;
    return *this;
}

// Invalid UTF-8 (a path in a foreign encoding) is replaced, not thrown.
std::string JsonObject::str() const {
    return v_->json.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

}  // namespace ripples::io
