#include "ripples/splash/event_draws.hpp"

#include "ripples/splash/fast_math.hpp"

#include <algorithm>

namespace ripples::splash {

// Compiled with -ffp-contract=off (src/CMakeLists.txt): no clone may fuse a multiply-add that
// another does not.
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default"))) void draw_events(const Stream& stream, const LawTables& tables,
                                                                               std::uint64_t first_event, EventDraws& out) {
    constexpr int n = EventDraws::size;
    std::uint32_t words[4][n];
    for (int i = 0; i < n; ++i) {  // one block per event: the form the SIMD clones vectorise best
        const Block b = stream.block(first_event + i, 0);
        for (int w = 0; w < 4; ++w) words[w][i] = b[w];
    }
    const Hop* hops = tables.quantile_table();
    const int q = tables.quantiles();
#pragma omp simd
    for (int i = 0; i < n; ++i) {  // LawTables::sample_hop, written for vectorisation
        const double x = to_unit(words[0][i]) * q;
        const int j = std::min(static_cast<int>(x), q - 1);
        const double f = x - j;
        out.hop_length[i] = hops[j].length + f * (hops[j + 1].length - hops[j].length);
        out.cot_theta[i] = hops[j].cot_theta + f * (hops[j + 1].cot_theta - hops[j].cot_theta);
        out.poisson_u[i] = to_unit(words[1][i]);
    }
    for (int w = 0; w < 2; ++w) {
#pragma omp simd
        for (int i = 0; i < n; ++i) out.unit_lag[w][i] = fast::neg_log_unit(to_unit(words[2 + w][i]));
    }
}

}  // namespace ripples::splash
