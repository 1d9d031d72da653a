// The staged half of the splash automaton's event loop: for the next n events of a bed-refresh
// interval (whose landings all see the same refreshed bed and f), the flat-bed hop l0 ~ P0, the
// self-consistent landing (Methods eq. Dl), the Poisson number of ejecta with mean f n_up(l) and
// the first two lags, each computed over arrays: exp and log vectorised by Eigen, the Poisson
// inversion without data-dependent branches for the usual counts. automaton_run.hpp commits them.
#include "ripples/splash/automaton.hpp"

#include <atomic>
#include <cstdlib>
#include <cstring>

#define RIPPLES_STAGE_NAME stage_portable
#define RIPPLES_STAGE_ATTRIBUTES
#include "automaton_stage.inc"

namespace ripples::splash {

namespace {
// RIPPLES_SPLASH_ISA=portable in the environment, or Automaton::use_portable_stage(true), asks for
// the baseline build of the stage (tests compare the two bit for bit).
std::atomic<bool> portable_requested{[] {
    const char* isa = std::getenv("RIPPLES_SPLASH_ISA");
    return isa != nullptr && std::strcmp(isa, "portable") == 0;
}()};
}  // namespace

void Automaton::use_portable_stage(bool portable) { portable_requested = portable; }

// The AVX2 build of the stage where the CPU has it (bench/RESULTS.md).
bool Automaton::stage_uses_avx2() {
#ifdef RIPPLES_HAVE_AVX2_STAGE
    static const bool cpu = __builtin_cpu_supports("avx2");
    return cpu && !portable_requested;
#else
    return false;
#endif
}

void Automaton::stage(std::size_t n) {
#ifdef RIPPLES_HAVE_AVX2_STAGE
    if (stage_uses_avx2()) return stage_avx2(n);
#endif
    stage_portable(n);
}

}  // namespace ripples::splash
