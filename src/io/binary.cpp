#include "ripples/io/binary.hpp"

#include "ripples/io/output.hpp"

#include <fstream>
#include <iterator>

namespace ripples::io {

void write_checkpoint(const std::string& path, const std::string& tag, const std::string& fingerprint, const std::vector<char>& payload) {
    std::string out = tag + " " + fingerprint + "\n";
    out.append(payload.data(), payload.size());
    write_atomically(path, out);
}

std::optional<std::vector<char>> read_checkpoint(const std::string& path, const std::string& tag, const std::string& fingerprint,
                                                 bool* foreign) {
    if (foreign) *foreign = false;
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    const std::vector<char> all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string head = tag + " " + fingerprint + "\n";
    if (all.size() < head.size() || std::memcmp(all.data(), head.data(), head.size()) != 0) {
        if (foreign) *foreign = true;
        return std::nullopt;
    }
    return std::vector<char>(all.begin() + static_cast<std::ptrdiff_t>(head.size()), all.end());
}

}  // namespace ripples::io
