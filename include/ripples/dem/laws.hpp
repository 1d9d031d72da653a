// The DEM's pointwise laws (laws_generic.inc: contact force, drag, symplectic Euler) for doubles.
#pragma once

#include <cmath>

namespace ripples::dem {

// The arithmetic of laws_generic.inc for doubles.
struct ScalarMath {
    using V = double;
    static double zero() { return 0.0; }
    static double set(double c) { return c; }
    static double max(double a, double b) { return a > b ? a : b; }
    static double min(double a, double b) { return a < b ? a : b; }
    static double abs(double a) { return std::fabs(a); }
    static double neg(double a) { return -a; }
    static double copysign(double magnitude, double sign) { return std::copysign(magnitude, sign); }
    static double sqrt(double a) { return std::sqrt(a); }
    static double if_positive(double c, double a, double b) { return c > 0 ? a : b; }
};
// the templates, defined in this namespace
#include "ripples/dem/laws_generic.inc"

}  // namespace ripples::dem
