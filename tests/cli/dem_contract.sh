# ripples dem: bad input exits 2 naming the key; outputs carry headers; --summary JSON; a run
# killed after a checkpoint (while settling or in transport) and rerun gives the same events and
# surface as an uninterrupted one, as does a run split into pieces by --wall-limit.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
p="$src/params/earth.toml"
py=/usr/bin/python3
printf '[transport]\nmu = 750\nalpha = 0\nl_min = 0.1\ngamma_n = 0.4\ngamma_eps = 0.25\neps_1d = 1\ngamma_theta = 0.24\ncot_theta_1d = 0.95\n' > "$tmp/noplanet.toml"

expect_exit 0 'sqrt\(d/g\)' -- "$bin" dem --help
expect_exit 2 'needs a \[planet\] table' -- "$bin" dem --params "$tmp/noplanet.toml" --out "$tmp/x"
expect_exit 2 'length = 5: must be in \[20, 1e6\] d' -- "$bin" dem --params "$p" --out "$tmp/x" --length 5
expect_exit 2 'restitution = 1.5: must be in \[0.21, 1\]' -- "$bin" dem --params "$p" --out "$tmp/x" --restitution 1.5
expect_exit 2 'wavelength = 70: must be a divisor of the length' -- "$bin" dem --params "$p" --out "$tmp/x" --length 200 --wavelength 70 --amplitude 1
expect_exit 2 'dt = 0.05: must be at most 1/8 of the contact time' -- "$bin" dem --params "$p" --out "$tmp/x" --dt 0.05
expect_exit 2 'shields' -- "$bin" dem --params "$p" --out "$tmp/x" --shields -1
expect_exit 2 'wake-depth = -1: must be in \[0, 1e3\] d' -- "$bin" dem --params "$p" --out "$tmp/x" --wake-depth -1
expect_exit 2 'stress-planes = 2: must be increasing' -- "$bin" dem --params "$p" --out "$tmp/x" --stress-planes 5 2
expect_exit 2 'stress-planes = -1: must be in \(0, 1e4\] d' -- "$bin" dem --params "$p" --out "$tmp/x" --stress-planes -1
expect_exit 2 'sleep-time = 0: must be in \(0, 100\]' -- "$bin" dem --params "$p" --out "$tmp/x" --sleep-time 0

args=(dem --params "$p" --length 40 --bed-depth 4 --time 3 --settle-time 2 --launch-spacing 10 --shields 0.03 --snapshot-interval 0.5)
json=$("$bin" "${args[@]}" --out "$tmp/full" --summary 2>"$tmp/full.err")
# progress on stderr in both phases: time done of the total, rate and ETA (the last line of each at 100 %)
expect_exit 0 'dem: settling t = 2\.0 / at most 2\.0 sqrt\(d/g\) \(100\.0%\), [0-9]+ awake, [0-9]+ steps/s, ETA at most 0 s' -- cat "$tmp/full.err"
expect_exit 0 'dem: t = 3\.0 / 3\.0 sqrt\(d/g\) \(100\.0%\), [0-9]+ awake, [0-9]+ crossings, [0-9]+ steps/s, ETA 0 s' -- cat "$tmp/full.err"
expect_exit 0 'ok' -- "$py" -c "
import json,sys; j=json.loads(sys.argv[1])
for k in ['grains','steps','particle_steps_per_second','max_overlap','moving_grains_per_area','mass_flux','momentum_imbalance']:
    assert k in j and j[k] == j[k], k
assert j['max_overlap'] < 0.05 and j['momentum_imbalance'] < 1e-9, j
print('ok')" "$json"
# The transport layer's base and load in the summary against an independent reading of stress.csv
# (validation/dem_model/counting_height.py): null where the planes miss mu_b = 0.63 (this start-up),
# and found on finer planes in stronger transport
"$bin" dem --params "$p" --length 40 --bed-depth 4 --time 8 --settle-time 2 --launch-spacing 5 --shields 0.05 \
  --wind-start 1 --stress-planes 0.5 1 1.5 2 3 4 6 8 --out "$tmp/layer" > /dev/null 2>&1 || fails=$((fails+1))
for run in full:none layer:found; do
  expect_exit 0 'ok' -- "$py" -c "
import json, sys
sys.path.insert(0, sys.argv[2] + '/validation/dem_model')
import counting_height as c
j = json.load(open(sys.argv[1] + '/summary.json'))
buoyant, planes = c.read_stress(sys.argv[1] + '/stress.csv')
base = c.layer_base(planes, buoyant)
if sys.argv[3] == 'none':
    assert base is None and j['transport_layer_base'] is None and j['transport_load'] is None, (j, base)
else:
    assert base is not None, planes
    assert abs(j['transport_layer_base'] / base[0] - 1) < 1e-6 and abs(j['transport_load'] / base[1] - 1) < 1e-6, (j, base)
print('ok', base)" "$tmp/${run%%:*}" "$src" "${run##*:}"
done
[[ ! -e $tmp/full/.staging && -s $tmp/full/summary.json ]] && echo "ok: outputs moved into place together" || { echo "FAIL: staging left behind"; fails=$((fails+1)); }
for f in events.csv wind.csv stress.csv; do
  expect_exit 0 'units: lengths in d' -- head -4 "$tmp/full/$f"
done
expect_exit 0 'grain,t,x,z,vx,vz,direction' -- grep -m1 '^grain' "$tmp/full/events.csv"
expect_exit 0 'height,tau_fluid,tau_grains,tau_contact,storage,sum_over_top,weight_above,friction' -- grep -m1 '^height' "$tmp/full/stress.csv"
expect_exit 0 'load ok' -- "$py" -c "
import sys
rows = [l.split(',') for l in open(sys.argv[1]) if l[0].isdigit()]
w = [float(r[6]) for r in rows]
assert len(w) == 6 and w[0] > 0 and all(a >= b >= 0 for a, b in zip(w, w[1:])), w   # fewer grains above higher planes
print('load ok')" "$tmp/full/stress.csv"

# killed while settling (the first ~29000 steps): the rerun resumes there and settles the rest
"$bin" "${args[@]}" --out "$tmp/settling" --stop-after 10000 >/dev/null 2>&1; rc=$?
[[ $rc -eq 3 && -s $tmp/settling/checkpoint.bin ]] && echo "ok: stopped while settling" || { echo "FAIL: settle stop rc=$rc"; fails=$((fails+1)); }
expect_exit 0 'resumed at t = 1\.00' -- "$bin" "${args[@]}" --out "$tmp/settling"
expect_exit 0 '' -- cmp <(grep -v '^#' "$tmp/full/events.csv") <(grep -v '^#' "$tmp/settling/events.csv")
# killed in transport
"$bin" "${args[@]}" --out "$tmp/cut" --stop-after 40000 >/dev/null 2>&1; rc=$?
[[ $rc -eq 3 && -s $tmp/cut/checkpoint.bin ]] && echo "ok: stopped with a checkpoint" || { echo "FAIL: stop-after rc=$rc"; fails=$((fails+1)); }
expect_exit 0 'resumed at t' -- "$bin" "${args[@]}" --out "$tmp/cut"
expect_exit 0 '' -- cmp <(grep -v '^#' "$tmp/full/events.csv") <(grep -v '^#' "$tmp/cut/events.csv")
expect_exit 0 '' -- cmp <(grep -v '^#' "$tmp/full/stress.csv") <(grep -v '^#' "$tmp/cut/stress.csv")
# a wall-clock limit: the run goes in pieces, each stopped with status 3 and resumed by the same
# command, and ends with the uninterrupted run's events and stress
pieces=0
while (( pieces < 60 )); do
  pieces=$((pieces + 1))
  "$bin" "${args[@]}" --out "$tmp/wall" --wall-limit 0.1 >/dev/null 2>"$tmp/wall.err"; rc=$?
  (( rc == 3 )) && grep -q 'wall-clock limit of 0.1 s; rerun the same command' "$tmp/wall.err" && continue
  break
done
[[ $rc -eq 0 && $pieces -ge 2 ]] && echo "ok: $pieces pieces under --wall-limit" || { echo "FAIL: wall-limit rc=$rc after $pieces pieces"; fails=$((fails+1)); }
expect_exit 0 '' -- cmp <(grep -v '^#' "$tmp/full/events.csv") <(grep -v '^#' "$tmp/wall/events.csv")
expect_exit 0 '' -- cmp <(grep -v '^#' "$tmp/full/stress.csv") <(grep -v '^#' "$tmp/wall/stress.csv")
expect_exit 2 'wall-limit = -1: must be in \[0, 1e9\) s' -- "$bin" dem --params "$p" --out "$tmp/x" --wall-limit -1
expect_exit 0 'identical' -- "$py" -c "
from netCDF4 import Dataset; import numpy as np, sys
a, b = Dataset(sys.argv[1]), Dataset(sys.argv[2])
assert np.array_equal(a['Z'][:], b['Z'][:]) and np.array_equal(a['time'][:], b['time'][:]); print('identical')" "$tmp/full/surface.nc" "$tmp/cut/surface.nc"
finish
