#!/usr/bin/env python3
"""Reference rows of the DEM contact law (tests/unit/test_dem.cpp, ForceLawMatchesReferenceFile),
from the law as the literature states it (Duran, Andreotti & Claudin 2012): normal force
F_n = max(0, k delta - gamma v_n) (a dashpot does not pull grains together), tangential force
-sign(v_t) min(gamma |v_t|, mu F_n) with v_t the sliding speed of the contact point.
Rerun to regenerate: python3 tests/reference/dem_contact_force.py > tests/reference/dem_contact_force.csv
"""
import math

K, MU = 7.1e5, 0.5
ROWS = [  # nx, nz, delta, vrx, vrz, spin_i, spin_j, gamma
    (0.0, 1.0, 0.001, 0.0, -2.0, 0.0, 0.0, 28.0),    # approaching: spring plus dashpot
    (0.0, 1.0, 0.001, 0.0, 2.0, 0.0, 0.0, 28.0),     # separating slowly: spring minus dashpot
    (0.6, 0.8, 0.0005, 1.0, -0.5, 0.1, -0.2, 28.0),  # oblique, viscous tangential force
    (0.6, 0.8, 0.0005, 30.0, -0.5, 0.0, 0.0, 28.0),  # separating fast: the dashpot would pull, F_n = 0
    (-0.8, 0.6, 0.02, -5.0, -20.0, 1.0, 2.0, 14.0),  # deep overlap, Coulomb-capped
    (1.0, 0.0, 1e-06, 0.0, 0.0, 0.5, 0.0, 28.0),     # pure spin, Coulomb-capped
    (0.0, 1.0, 0.0002, 0.0, 6.0, 0.0, 0.0, 28.0),    # at the end of a collision: no tension
]
print("# ripples DEM contact law reference (tests/unit/test_dem.cpp): k = 7.1e5, mu = 0.5; "
      "written by tests/reference/dem_contact_force.py")
print("nx,nz,delta,vrx,vrz,spin_i,spin_j,gamma,fx,fz,ft,fn")
for nx, nz, delta, vrx, vrz, si, sj, gamma in ROWS:
    fn = max(0.0, K * delta - gamma * (vrx * nx + vrz * nz))
    vt = -vrx * nz + vrz * nx - si - sj          # tangent t = (-n_z, n_x)
    ft = -math.copysign(min(gamma * abs(vt), MU * fn), vt)
    print(",".join(repr(float(v)) for v in (nx, nz, delta, vrx, vrz, si, sj, gamma,
                                            fn * nx - ft * nz, fn * nz + ft * nx, ft, fn)))
