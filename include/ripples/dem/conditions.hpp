// Flow conditions of a DEM run in the model's units: lengths in the mean grain diameter d,
// time in sqrt(d/g), mass in rho_p d^3 (a grain of diameter D has mass pi D^3 / 6).
// The three controls of Methods "DEM Simulations" fix everything else:
//   density_ratio  rho_p/rho_f
//   galileo        Ga = sqrt((rho_p/rho_f - 1) g d^3) / nu
//   shields        Theta = u*^2 / ((rho_p/rho_f - 1) g d)
#pragma once

#include <string>

namespace ripples::io {
struct Params;
}

namespace ripples::dem {

struct Conditions {
    double density_ratio = 2000, galileo = 10, shields = 0.017;

    double fluid_density() const { return 1.0 / density_ratio; }          // rho_f / rho_p
    double reduced_gravity() const { return 1.0 - 1.0 / density_ratio; }  // buoyancy: g (1 - rho_f/rho_p)
    double viscosity() const;                                             // nu, d sqrt(g d)
    double shear_velocity() const;                                        // u*, sqrt(g d)
    double top_stress() const { return fluid_density() * shear_velocity() * shear_velocity(); }  // rho_f u*^2

    void validate() const;  // throws InputError naming the key, value and allowed range
};

// [planet] density_ratio, galileo, shields of a params file; missing keys are reported.
Conditions conditions_from_params(const io::Params& params);

}  // namespace ripples::dem
