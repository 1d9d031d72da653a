// The staged half of the splash automaton's event loop: for the next n events of a bed-refresh
// interval (whose landings all see the same refreshed bed and f), the flat-bed hop l0 ~ P0, the
// self-consistent landing (Methods eq. Dl), the Poisson number of ejecta with mean f n_up(l) and
// the first two lags, each computed over arrays: exp and log vectorised by Eigen, the Poisson
// inversion without data-dependent branches for the usual counts. automaton_run.hpp commits them.
#include "ripples/splash/automaton.hpp"

#include "landing_simd.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>

#define RIPPLES_STAGE_NAME stage_portable
#define RIPPLES_STAGE_ATTRIBUTES
#include "automaton_stage.inc"

namespace ripples::splash {

namespace {
using landing::Isa;
// RIPPLES_SPLASH_ISA=portable|avx2|avx512 in the environment, or Automaton::request_stage_isa,
// caps the stage (tests compare the builds bit for bit).
std::atomic<Isa> requested_isa{simd_isa_from_string(std::getenv("RIPPLES_SPLASH_ISA"))};
}  // namespace

Isa landing::in_use() {
#ifdef RIPPLES_HAVE_AVX2_STAGE
    static const Isa cpu = widest_simd_isa();
    return std::min(cpu, requested_isa.load());
#else
    return Isa::portable;
#endif
}

const char* Automaton::stage_isa() { return to_string(landing::in_use()); }

bool Automaton::request_stage_isa(const std::string& widest) {
    requested_isa = simd_isa_from_string(widest.c_str());
    return stage_isa() == widest;
}

void Automaton::stage(std::size_t n) {
#ifdef RIPPLES_HAVE_AVX2_STAGE
    if (landing::in_use() != Isa::portable) return stage_avx2(n);
#endif
    stage_portable(n);
}

}  // namespace ripples::splash
