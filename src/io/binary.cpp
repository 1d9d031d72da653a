#include "ripples/io/binary.hpp"

#include "ripples/io/journal.hpp"
#include "ripples/io/output.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

namespace ripples::io {

// The first line: "<tag> <fingerprint> v2 <payload bytes> <FNV-1a of the payload>".
void write_checkpoint(const std::string& path, const std::string& tag, const std::string& fingerprint,
                      const std::vector<char>& payload) {
    const std::string bytes(payload.begin(), payload.end());
    std::string out =
        tag + " " + fingerprint + " v2 " + std::to_string(payload.size()) + " " + fnv1a_hex(bytes) + "\n";
    out += bytes;
    write_atomically(path, out);
}

void refuse_foreign(const std::string& path, const std::string& head) {
    throw InputError("--force", path + " holds the progress of another command or version (" +
                                    head.substr(0, 60) +
                                    "); rerun that command to resume it, or add --force to discard it");
}

std::optional<std::vector<char>> read_checkpoint(const std::string& path, const std::string& tag,
                                                 const std::string& fingerprint, bool discard_foreign) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string mine = tag + " " + fingerprint + " v2 ";
    const std::size_t nl = all.find('\n');
    if (nl == std::string::npos || all.compare(0, mine.size(), mine) != 0) {
        if (!discard_foreign) refuse_foreign(path, all.substr(0, std::min(nl, all.size())));
        std::fprintf(stderr, "ripples: --force: discarding %s (another command's checkpoint)\n",
                     path.c_str());
        return std::nullopt;
    }
    std::istringstream rest(all.substr(mine.size(), nl - mine.size()));
    std::size_t size = 0;
    std::string sum;
    rest >> size >> sum;
    const std::string bytes = all.substr(nl + 1);
    if (bytes.size() != size || fnv1a_hex(bytes) != sum)
        throw InputError(path + ": corrupt checkpoint (" + (bytes.size() != size ? "length" : "checksum") +
                         " does not match); delete it to start the run afresh");
    return std::vector<char>(bytes.begin(), bytes.end());
}

}  // namespace ripples::io
