#include "ripples/io/journal.hpp"

#include "ripples/error.hpp"
#include "ripples/io/binary.hpp"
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

namespace {
// Each line is "index,text<TAB>checksum", the checksum the FNV-1a of "index,text": a line changed
// on disk is refused, a line cut short by a kill (no newline) is dropped.
std::string line_checksum(const std::string& body) { return fnv1a_hex(body).substr(0, 8); }
}  // namespace

Journal::Journal(const std::string& path, const std::string& fingerprint, bool discard_foreign)
    : path_(path) {
    if (path_.empty()) return;
    const std::string head = "# ripples journal v2, fingerprint " + fingerprint;
    if (std::ifstream in{path_, std::ios::binary}) {
        const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::size_t pos = 0, number = 0;
        for (std::size_t nl; (nl = all.find('\n', pos)) != std::string::npos; pos = nl + 1) {
            const std::string line = all.substr(pos, nl - pos);
            if (++number == 1) {
                if (line == head) continue;
                if (!discard_foreign) refuse_foreign(path_, line);
                std::fprintf(stderr, "ripples: --force: discarding %s (another command's journal)\n",
                             path_.c_str());
                break;
            }
            const std::size_t tab = line.rfind('\t'), comma = line.find(',');
            if (tab == std::string::npos || comma == std::string::npos || comma > tab ||
                line.substr(tab + 1) != line_checksum(line.substr(0, tab)))
                throw InputError(
                    path_ + ":" + std::to_string(number) +
                    ": corrupt journal line (checksum); delete the file to start the run afresh");
            completed_[std::strtoull(line.c_str(), nullptr, 10)] = line.substr(comma + 1, tab - comma - 1);
        }
    }
    std::string clean = head + "\n";
    for (const auto& [i, text] : completed_) {
        const std::string body = std::to_string(i) + "," + text;
        clean += body + "\t" + line_checksum(body) + "\n";
    }
    write_atomically(path_, clean);
    out_.open(path_, std::ios::app | std::ios::binary);
}

void Journal::append(std::size_t index, const std::string& text) {
    if (path_.empty()) return;
    const std::string body = std::to_string(index) + "," + text;
    std::lock_guard<std::mutex> g(lock_);
    out_ << body << '\t' << line_checksum(body) << '\n' << std::flush;
}

void Journal::remove() {
    if (path_.empty()) return;
    out_.close();
    std::remove(path_.c_str());
}

}  // namespace ripples::io
