#!/usr/bin/env python3
"""What the hop sampler's old tail did to sigma and c: the SI formula (tests/reference/dispersion_reference.py)
evaluated with the law's P0 and with the P0 the old sampler drew (the last of 16384 quantiles spread uniformly
up to l_min + 45 mu), n_up renormalised to <n_up> = 1 as the automaton's regulation does.
  /usr/bin/python3 validation/splash_convergence/sampler_tail.py earth   (or mars, venus)
"""
import math
import os
import sys

from scipy.integrate import quad
from scipy.optimize import brentq

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tests", "reference"))
import dispersion_reference as d  # noqa: E402

planet = sys.argv[1] if len(sys.argv) > 1 else "earth"
path = os.path.join(ROOT, "params", f"{planet}.toml")
laws = d.Laws(path)
mu, hi = laws.mu, laws.lmin + 45 * laws.mu
tail = lambda l: quad(laws.p0, l, 80 * mu, epsabs=0, epsrel=1e-10, limit=500)[0]
q = brentq(lambda l: tail(l) - 1 / 16384, mu, 40 * mu)
old = d.Laws(path)
density = (1 / 16384) / (hi - q)
law_p0 = old.p0
old.p0 = lambda l: law_p0(l) if l < q else (density if l < hi else 0.0)
old.n_norm = 1.0
old.n_norm = old.plain(lambda l: l ** old.gn)
print(f"{planet}: last quantile from {q:.0f} d; <l> {laws.plain(lambda l: l):.3f} (law) vs {old.plain(lambda l: l):.3f} (old sampler)")
for lam in (150, 200, 250, 300, 1000, 3000):
    k = 2 * math.pi / lam
    s0, c0 = d.omega(laws, k, "exponential")
    s1, c1 = d.omega(old, k, "exponential")
    print(f"lambda {lam:5d} d: sigma {s0:+.4e} -> {s1:+.4e} ({(s1 - s0) / abs(s0):+.2%}), c {c0:+.5f} -> {c1:+.5f} (dc {c1 - c0:+.5f})")
