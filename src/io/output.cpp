#include "ripples/io/output.hpp"

#include "ripples/error.hpp"
#include "ripples/version.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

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
        if (!out) throw InputError(path + ": write failed (" + std::strerror(errno) + ")");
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

std::string json_string(const std::string& s) {
    std::string o = "\"";
    for (char c : s) {
        switch (c) {
            case '"': o += "\\\""; break;
            case '\\': o += "\\\\"; break;
            case '\n': o += "\\n"; break;
            case '\t': o += "\\t"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) {
                    char b[8];
                    std::snprintf(b, sizeof b, "\\u%04x", c);
                    o += b;
                } else {
                    o += c;
                }
        }
    }
    return o + "\"";
}

JsonObject& JsonObject::add(const std::string& key, double value) { return add_raw(key, format_number(value)); }
JsonObject& JsonObject::add(const std::string& key, std::optional<double> value) {
    return add_raw(key, value ? format_number(*value) : "null");
}
JsonObject& JsonObject::add(const std::string& key, const std::string& value) { return add_raw(key, json_string(value)); }
JsonObject& JsonObject::add(const std::string& key, long long value) { return add_raw(key, std::to_string(value)); }
JsonObject& JsonObject::add(const std::string& key, const JsonObject& value) { return add_raw(key, value.str()); }
JsonObject& JsonObject::add_raw(const std::string& key, const std::string& json) {
    items_.emplace_back(key, json);
    return *this;
}

std::string JsonObject::str() const {
    std::string s = "{";
    for (std::size_t i = 0; i < items_.size(); ++i)
        s += (i ? ", " : "") + json_string(items_[i].first) + ": " + items_[i].second;
    return s + "}";
}

std::string json_array(const std::vector<std::string>& items) {
    std::string s = "[";
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
    return s + "]";
}

}  // namespace ripples::io
