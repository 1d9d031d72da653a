"""Evaluate the paper's analytic claims from the outputs of run.sh; write claims.csv."""
import csv
import json
import os
import sys

here = sys.argv[1]


def summary(planet):
    return json.load(open(os.path.join(here, "planets", planet + ".summary.json")))


def sweep_rows():
    with open(os.path.join(here, "sweep_mu", "sweep.csv")) as f:
        lines = [l for l in f if not l.startswith("#")]
    names = lines[0].strip().split(",")
    return [dict(zip(names, map(float, l.split(",")))) for l in lines[1:]]


claims = []


def claim(text, value, criterion, ok):
    claims.append((text, value, criterion, "PASS" if ok else "FAIL"))


planets = {p: summary(p) for p in ("mars", "earth", "titan", "venus")}
for p, s in planets.items():
    lm = s["lambda_max"]
    claim(f"lambda_max of order 200 d ({p})", f"{lm:.0f} d", "100 < lambda_max < 400 d", lm is not None and 100 < lm < 400)
c = {p: s["c_at_lambda_max"] for p, s in planets.items()}
claim("Mars ripples move downwind", f"c = {c['mars']:+.3f} phi0", "c(lambda_max) > 0", c["mars"] > 0)
claim("Venus: antiripples", f"c = {c['venus']:+.3f} phi0", "c(lambda_max) < 0", c["venus"] < 0)
claim("Titan: nearly stationary", f"c = {c['titan']:+.3f} phi0",
      "|c_Titan| < 0.25 min(|c_Mars|, |c_Venus|)", abs(c["titan"]) < 0.25 * min(abs(c["mars"]), abs(c["venus"])))

crit = json.load(open(os.path.join(here, "sweep_mu", "summary.json")))
lc = crit["mean_hop_critical"]
claim("extended data: c(lambda_max) changes sign near <l>_c = 60 d", f"<l>_c = {lc:.1f} d", "45 < <l>_c < 80 d", 45 < lc < 80)
fit = crit["fit"]
claim("extended data: c/phi0 ~ (<l>/<l>_c)^(2/5) - 1, free exponent", f"gamma = {fit['exponent']:.3f}",
      "0.3 < gamma < 0.5", 0.3 < fit["exponent"] < 0.5)
fixed = crit["fit_exponent_2_5"]
rows = sweep_rows()
span = max(r["c_at_lambda_max"] for r in rows) - min(r["c_at_lambda_max"] for r in rows)
claim("extended data: the 2/5 law fits", f"rms = {fixed['rms']:.4f} phi0 of a {span:.2f} phi0 range",
      "rms < 3% of the range of c", fixed["rms"] < 0.03 * span)

hop = [r["mean_hop"] for r in rows if r["lambda_max"] == r["lambda_max"]]
by_eps = [r["lambda_max"] / r["eps_theta"] for r in rows if r["lambda_max"] == r["lambda_max"]]
by_hop = [r["lambda_max"] / r["mean_hop"] for r in rows if r["lambda_max"] == r["lambda_max"]]
spread_eps = max(by_eps) / min(by_eps)
spread_hop = max(by_hop) / min(by_hop)
claim("lambda_max / <eps_theta>_n nearly constant over <l>",
      f"spread {spread_eps:.2f}x while <l> spans {max(hop)/min(hop):.0f}x (lambda_max/<l>: {spread_hop:.0f}x)",
      "spread < 2x and < spread of lambda_max/<l> / 10", spread_eps < 2 and spread_eps < spread_hop / 10)

with open(os.path.join(here, "claims.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["claim", "value", "criterion", "result"])
    w.writerows(claims)
width = max(len(c[0]) for c in claims)
for text, value, criterion, result in claims:
    print(f"{result}  {text:<{width}}  {value}   [{criterion}]")
print(f"{sum(c[3] == 'PASS' for c in claims)} passed, {sum(c[3] == 'FAIL' for c in claims)} failed")
