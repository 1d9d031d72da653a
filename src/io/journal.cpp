#include "ripples/io/journal.hpp"

#include "ripples/io/output.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>

namespace ripples::io {

std::string fnv1a_hex(const std::string& text) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[20];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

Journal::Journal(const std::string& path, const std::string& fingerprint) : path_(path) {
    if (path_.empty()) return;
    const std::string head = "# fingerprint " + fingerprint;
    if (std::ifstream in{path_, std::ios::binary}) {
        const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::size_t pos = 0;
        bool first = true;
        for (std::size_t nl; (nl = all.find('\n', pos)) != std::string::npos; pos = nl + 1) {
            const std::string line = all.substr(pos, nl - pos);
            if (first) {
                first = false;
                if (line != head) break;  // another command's journal: start afresh
                continue;
            }
            const std::size_t comma = line.find(',');
            if (comma != std::string::npos) completed_[std::strtoull(line.c_str(), nullptr, 10)] = line.substr(comma + 1);
        }
    }
    std::string clean = head + "\n";
    for (const auto& [i, text] : completed_) clean += std::to_string(i) + "," + text + "\n";
    write_atomically(path_, clean);
    out_.open(path_, std::ios::app | std::ios::binary);
}

void Journal::append(std::size_t index, const std::string& text) {
    if (path_.empty()) return;
    std::lock_guard<std::mutex> g(lock_);
    out_ << index << ',' << text << '\n' << std::flush;
}

void Journal::remove() {
    if (path_.empty()) return;
    out_.close();
    std::remove(path_.c_str());
}

}  // namespace ripples::io
