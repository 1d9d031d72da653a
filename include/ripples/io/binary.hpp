// Checkpoint payloads: scalars and vectors of trivially copyable values appended to a byte
// buffer and read back in the same order, each vector prefixed by its length; and the
// checkpoint file around a payload: a line "<tag> <fingerprint> v2 <size> <checksum>" (the
// command that made it, the payload's length and FNV-1a), then the bytes, written atomically. A
// file of another command is not resumed; a file whose bytes do not match is refused (InputError).
#pragma once

#include "ripples/error.hpp"

#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace ripples::io {

class BinaryWriter {
public:
    template <class T>
    void scalar(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        raw(&v, sizeof v);
    }
    template <class T>
    void array(const std::vector<T>& v) {
        scalar<std::uint64_t>(v.size());
        raw(v.data(), v.size() * sizeof(T));
    }
    const std::vector<char>& bytes() const { return out_; }

private:
    void raw(const void* p, std::size_t n) {
        const std::size_t at = out_.size();
        out_.resize(at + n);
        if (n) std::memcpy(out_.data() + at, p, n);
    }
    std::vector<char> out_;
};

class BinaryReader {
public:
    BinaryReader(const std::vector<char>& in, std::string source) : in_(in), source_(std::move(source)) {}
    template <class T>
    void scalar(T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        raw(&v, sizeof v);
    }
    template <class T>
    void array(std::vector<T>& v) {
        std::uint64_t n = 0;
        scalar(n);
        if (n > (in_.size() - pos_) / sizeof(T))
            throw InputError(source_ + ": corrupt checkpoint (array length); delete it to start afresh");
        v.resize(n);
        raw(v.data(), n * sizeof(T));
    }

    // Everything not read yet (a payload's unprefixed tail).
    std::vector<char> rest() {
        std::vector<char> tail(in_.begin() + static_cast<std::ptrdiff_t>(pos_), in_.end());
        pos_ = in_.size();
        return tail;
    }

private:
    void raw(void* p, std::size_t n) {
        if (pos_ + n > in_.size())
            throw InputError(source_ + ": truncated checkpoint; delete it to start afresh");
        if (n) std::memcpy(p, in_.data() + pos_, n);
        pos_ += n;
    }
    const std::vector<char>& in_;
    std::string source_;
    std::size_t pos_ = 0;
};

void write_checkpoint(const std::string& path, const std::string& tag, const std::string& fingerprint,
                      const std::vector<char>& payload);
// The payload, or nothing if there is no such file. A file of another command (or layout) is
// refused with InputError unless `discard_foreign`: another run's work is never lost silently.
std::optional<std::vector<char>> read_checkpoint(const std::string& path, const std::string& tag,
                                                 const std::string& fingerprint,
                                                 bool discard_foreign = false);

// The InputError for another command's progress file at `path` (first line `head`).
[[noreturn]] void refuse_foreign(const std::string& path, const std::string& head);

}  // namespace ripples::io
