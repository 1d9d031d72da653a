// Counter-based random numbers (Philox4x32-10, Salmon et al., SC11): a pure function of a
// 128-bit counter and a 64-bit key. Streams are keyed by (seed, ensemble member) and counted
// by event, so a result never depends on thread count or on where a run was resumed.
#pragma once

#include <array>
#include <cstdint>

namespace ripples::splash {

using Block = std::array<std::uint32_t, 4>;

constexpr Block philox4x32_10(Block ctr, std::array<std::uint32_t, 2> key) {
    constexpr std::uint32_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u, W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;
    for (int round = 0; round < 10; ++round) {
        if (round > 0) {
            key[0] += W0;
            key[1] += W1;
        }
        const std::uint64_t p0 = static_cast<std::uint64_t>(M0) * ctr[0];
        const std::uint64_t p1 = static_cast<std::uint64_t>(M1) * ctr[2];
        ctr = {static_cast<std::uint32_t>(p1 >> 32) ^ ctr[1] ^ key[0], static_cast<std::uint32_t>(p1),
               static_cast<std::uint32_t>(p0 >> 32) ^ ctr[3] ^ key[1], static_cast<std::uint32_t>(p0)};
    }
    return ctr;
}

// Uniform in the open interval (0, 1), so that log(u) is always finite.
constexpr double to_unit(std::uint32_t x) { return (static_cast<double>(x) + 0.5) * (1.0 / 4294967296.0); }

// Blocks for `lanes` consecutive events (same word) at once, in structure-of-arrays form so
// that the compiler vectorises the 32x32->64-bit products across events.
template <int lanes>
void philox_lanes(std::uint64_t first_event, std::uint32_t word, std::uint32_t member,
                  std::array<std::uint32_t, 2> key, std::uint32_t (&out)[4][lanes]) {
    constexpr std::uint32_t M0 = 0xD2511F53u, M1 = 0xCD9E8D57u, W0 = 0x9E3779B9u, W1 = 0xBB67AE85u;
    std::uint32_t c0[lanes], c1[lanes], c2[lanes], c3[lanes];
    for (int i = 0; i < lanes; ++i) {
        const std::uint64_t e = first_event + i;
        c0[i] = static_cast<std::uint32_t>(e);
        c1[i] = static_cast<std::uint32_t>(e >> 32);
        c2[i] = word;
        c3[i] = member;
    }
    for (int round = 0; round < 10; ++round) {
        const std::uint32_t k0 = key[0] + round * W0, k1 = key[1] + round * W1;
        for (int i = 0; i < lanes; ++i) {
            const std::uint64_t p0 = static_cast<std::uint64_t>(M0) * c0[i];
            const std::uint64_t p1 = static_cast<std::uint64_t>(M1) * c2[i];
            const std::uint32_t n0 = static_cast<std::uint32_t>(p1 >> 32) ^ c1[i] ^ k0;
            const std::uint32_t n2 = static_cast<std::uint32_t>(p0 >> 32) ^ c3[i] ^ k1;
            c1[i] = static_cast<std::uint32_t>(p1);
            c3[i] = static_cast<std::uint32_t>(p0);
            c0[i] = n0;
            c2[i] = n2;
        }
    }
    for (int i = 0; i < lanes; ++i) {
        out[0][i] = c0[i];
        out[1][i] = c1[i];
        out[2][i] = c2[i];
        out[3][i] = c3[i];
    }
}

// The stream of one simulation: block(event, word) is the event's word-th block of 4 numbers.
class Stream {
public:
    Stream(std::uint64_t seed, std::uint32_t member)
        : key_{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32)}, member_(member) {}
    Block block(std::uint64_t event, std::uint32_t word) const {
        return philox4x32_10(
            {static_cast<std::uint32_t>(event), static_cast<std::uint32_t>(event >> 32), word, member_},
            key_);
    }

    template <int lanes>
    void blocks(std::uint64_t first_event, std::uint32_t word, std::uint32_t (&out)[4][lanes]) const {
        philox_lanes<lanes>(first_event, word, member_, key_, out);
    }

private:
    std::array<std::uint32_t, 2> key_;
    std::uint32_t member_;
};

}  // namespace ripples::splash
