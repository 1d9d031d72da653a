// GSL aborts the process on a domain error by default; ripples reports bad input instead,
// so every entry point that calls GSL first switches its handler off (idempotent).
#pragma once

namespace ripples::math {
void quiet_gsl_errors();
}
