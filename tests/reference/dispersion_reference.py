#!/usr/bin/env python3
"""Reference values of the dispersion relation, evaluated independently of the C++ code.

The SI formula, written out here from the paper (not from libripples):
  Omega/(k phi0) = (P0~ - 1) F_up - i <L>                      SI eq. Omega(k)
  rho_n F_up = -i int n~ L P0 dl + k^-1 int n~' L P0 dl         SI eq. Fup
  rho_n = 1 - int n~ P0 e^{-ikl} dl,  L = cot theta (e^{-ikl} - 1)
with the power laws of Methods (P0 ~ l^(alpha-1) e^(-l/mu) on l > l_min, n_up = l^gamma_n / <l^gamma_n>,
eps = eps_1d l^gamma_eps, cot theta = cot_theta_1d l^gamma_theta) and the lag transform
n~ = n_up (1 - i k eps) (first order) or n_up / (1 + i k eps) (exponential lag distribution).

Integrals by QUADPACK (scipy.integrate.quad): Fourier integrals by QAWO up to l = 80 mu (the rest is
e^-80 of the tail), or, where the support starts at 0, in the variable u = l^alpha that removes
the l^(alpha-1) singularity.

  python3 tests/reference/dispersion_reference.py           writes tests/reference/dispersion_*.csv
  python3 tests/reference/dispersion_reference.py --check   compares them, exit 1 on a difference
"""
import math
import os
import sys
import tomllib

from scipy.integrate import quad

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
LAMBDAS = [10, 20, 50, 100, 150, 200, 300, 500, 1000, 3000, 10000, 1e5]
CASES = [("mars", "first-order"), ("earth", "first-order"), ("titan", "first-order"), ("venus", "first-order"),
         ("earth", "exponential"), ("venus", "exponential")]
SPLIT = 1.0  # d: below it the integrands are smooth in u = l^alpha (or plain l for l_min > 0)
OPTS = dict(epsabs=0.0, epsrel=1e-11, limit=1000)


class Laws:
    def __init__(self, path):
        with open(path, "rb") as f:
            t = tomllib.load(f)["transport"]
        self.mu, self.alpha, self.lmin = t["mu"], t["alpha"], t["l_min"]
        self.gn, self.ge, self.e1 = t["gamma_n"], t["gamma_eps"], t["eps_1d"]
        self.gt, self.c1 = t["gamma_theta"], t["cot_theta_1d"]
        self.norm = 1.0
        self.norm = self.plain(lambda l: 1.0)                   # int l^(alpha-1) e^(-l/mu)
        self.n_norm = self.plain(lambda l: l ** self.gn)       # <l^gamma_n>

    def p0(self, l):
        return l ** (self.alpha - 1) * math.exp(-l / self.mu) / self.norm

    def n_up(self, l):
        return l ** self.gn / self.n_norm

    def plain(self, g):
        """int g(l) P0(l) dl over the support, g real."""
        return self.lower(g, lambda l: 1.0).real + quad(lambda l: g(l) * self.p0(l), SPLIT, math.inf, **OPTS)[0]

    def lower(self, g, factor):
        """int_{l_min}^{SPLIT} g(l) factor(l) P0(l) dl; g real, factor complex and smooth there (k l < 1)."""
        if self.lmin > 0:
            f = lambda l, part: (g(l) * factor(l) * self.p0(l)).real if part == 0 else (g(l) * factor(l) * self.p0(l)).imag
            lo, hi = self.lmin, SPLIT
        else:  # l = u^(1/alpha): P0 dl = e^(-l/mu) du / (alpha norm), no singularity at u = 0
            def f(u, part):
                l = u ** (1 / self.alpha)
                w = g(l) * factor(l) * math.exp(-l / self.mu) / (self.alpha * self.norm)
                return w.real if part == 0 else w.imag
            lo, hi = 0.0, SPLIT ** self.alpha
        return complex(quad(f, lo, hi, args=(0,), **OPTS)[0], quad(f, lo, hi, args=(1,), **OPTS)[0])

    def tail_fourier(self, g, k):
        """int_{SPLIT}^{80 mu} g(l) P0(l) e^{-ikl} dl by QAWO, g real (the rest is e^-80 of the tail)."""
        f = lambda l: g(l) * self.p0(l)
        end = SPLIT + 80 * self.mu
        return complex(quad(f, SPLIT, end, weight="cos", wvar=k, **OPTS)[0],
                       -quad(f, SPLIT, end, weight="sin", wvar=k, **OPTS)[0])

    def fourier(self, h, k):
        """int h(l) P0(l) e^{-ikl} dl, h complex."""
        return sum(part * (self.lower(g, lambda l: complex(math.cos(k * l), -math.sin(k * l))) + self.tail_fourier(g, k))
                   for part, g in ((1, lambda l: h(l).real), (1j, lambda l: h(l).imag)))

    def shifted(self, h, k):
        """int h(l) P0(l) (e^{-ikl} - 1) dl, h complex: the factor of L, written so that it stays
        small where k l is (the two halves diverge separately where the support starts at 0)."""
        factor = lambda l: complex(-2 * math.sin(0.5 * k * l) ** 2, -math.sin(k * l))
        total = 0
        for part, g in ((1, lambda l: h(l).real), (1j, lambda l: h(l).imag)):
            tail = self.tail_fourier(g, k) - quad(lambda l: g(l) * self.p0(l), SPLIT, math.inf, **OPTS)[0]
            total += part * (self.lower(g, factor) + tail)
        return total


def omega(laws, k, lag):
    eps = lambda l: laws.e1 * l ** laws.ge
    cot = lambda l: laws.c1 * l ** laws.gt
    if lag == "first-order":
        n_t = lambda l: laws.n_up(l) * (1 - 1j * k * eps(l))
        dn_t = lambda l: (laws.gn * laws.n_up(l) / l) * (1 - 1j * k * eps(l)) - laws.n_up(l) * 1j * k * laws.ge * eps(l) / l
    else:
        n_t = lambda l: laws.n_up(l) / (1 + 1j * k * eps(l))
        dn_t = lambda l: ((laws.gn * laws.n_up(l) / l) / (1 + 1j * k * eps(l))
                          - laws.n_up(l) * 1j * k * laws.ge * eps(l) / l / (1 + 1j * k * eps(l)) ** 2)
    p0_t = laws.fourier(lambda l: 1.0, k)
    l_mean = laws.shifted(cot, k)                                   # <L>
    j = laws.fourier(n_t, k)                                        # rho_n = 1 - j
    i1 = laws.shifted(lambda l: n_t(l) * cot(l), k)                 # int n~ L P0
    i2 = laws.shifted(lambda l: dn_t(l) * cot(l), k)                # int n~' L P0
    f_up = (-1j * i1 + i2 / k) / (1 - j)
    w = (p0_t - 1) * f_up - 1j * l_mean  # Omega / (k phi0)
    return k * w.real, -w.imag


def path(planet, lag):
    return os.path.join(HERE, f"dispersion_{planet}_{lag}.csv")


def rows(planet, lag):
    laws = Laws(os.path.join(ROOT, "params", f"{planet}.toml"))
    for lam in LAMBDAS:
        sigma, c = omega(laws, 2 * math.pi / lam, lag)
        yield lam, sigma, c


def write():
    for planet, lag in CASES:
        tmp = path(planet, lag) + ".tmp"
        with open(tmp, "w") as f:
            f.write(f"# reference dispersion relation, params/{planet}.toml, lag {lag}; units: lambda d, sigma phi0/d, c phi0\n")
            f.write("# evaluated by tests/reference/dispersion_reference.py (QUADPACK, independent of libripples)\n")
            f.write("lambda,sigma,c\n")
            for lam, sigma, c in rows(planet, lag):
                f.write(f"{lam:g},{sigma:.15e},{c:.15e}\n")
        os.replace(tmp, path(planet, lag))


def check():
    bad = 0
    for planet, lag in CASES:
        stored = [l.split(",") for l in open(path(planet, lag)) if l[0].isdigit()]
        for (lam, sigma, c), row in zip(rows(planet, lag), stored):
            k = 2 * math.pi / lam
            scale = math.hypot(sigma / k, c)
            ds, dc = abs(float(row[1]) - sigma) / k, abs(float(row[2]) - c)
            if max(ds, dc) > 1e-8 * scale:
                print(f"{planet} {lag} lambda={lam:g}: stored {row[1]}, {row[2]} against {sigma:.15e}, {c:.15e}")
                bad += 1
    print(f"dispersion_reference: {bad} differences")
    return bad == 0


if __name__ == "__main__":
    sys.exit(0 if check() else 1) if "--check" in sys.argv else write()
