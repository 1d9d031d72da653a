# ripples splash: bad input exits 2; --summary JSON; an interrupted --flat run resumes to the same result.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
p="$src/params/earth.toml"
py=/usr/bin/python3

expect_exit 2 'exactly one of --lambda' -- "$bin" splash --params "$p" --summary
expect_exit 2 'exactly one of --lambda' -- "$bin" splash --params "$p" --lambda 200 --flat --out "$tmp/x" --summary
expect_exit 2 'quantum must be > 0' -- "$bin" splash --params "$p" --lambda 200 --quantum 0 --summary
expect_exit 2 'lattice spacing must be > 0' -- "$bin" splash --params "$p" --lambda 200 --dx -1 --summary
expect_exit 2 'allowed are linear, cell, smoothed' -- "$bin" splash --params "$p" --lambda 200 --surface bumpy --summary
expect_exit 2 'members must lie in' -- "$bin" splash --params "$p" --lambda 200 --members 1 --summary
expect_exit 2 'slope' -- "$bin" splash --params "$p" --lambda 200 --slope 2 --summary
expect_exit 2 'target-error must be >= 0' -- "$bin" splash --params "$p" --lambda 200 --target-error -1 --summary
expect_exit 2 'max-members must lie in' -- "$bin" splash --params "$p" --lambda 200 --members 16 --max-members 8 --summary
expect_exit 2 'lambda must be a finite' -- "$bin" splash --params "$p" --lambda -200 --summary
expect_exit 2 'nothing would be written' -- "$bin" splash --params "$p" --flat
expect_exit 2 'repose' -- "$bin" splash --params "$p" --lambda 200 --repose-slope -1 --summary
expect_exit 2 'bed-refresh' -- "$bin" splash --params "$p" --lambda 200 --bed-refresh 0 --summary
expect_exit 2 'bed-refresh' -- "$bin" splash --params "$p" --lambda 200 --bed-refresh 65 --summary

# --flat --summary needs no --out (and writes nothing); --frozen --out writes fluxes.csv
mkdir "$tmp/empty"
json=$(cd "$tmp/empty" && "$bin" splash --params "$p" --flat --length 256 --duration 20 --snapshots 20 --summary 2>/dev/null)
expect_exit 0 'ok' -- "$py" -c "
import json,sys; j=json.loads(sys.argv[1]); assert j['lambda_emergent'] > 0 and 'netcdf' not in j, j; print('ok')" "$json"
expect_exit 0 'empty' -- bash -c "[ -z \"\$(ls -A '$tmp/empty')\" ] && echo empty"
expect_exit 0 '' -- "$bin" splash --params "$p" --frozen --lambda 250 --events 200000 --out "$tmp/frozen"
expect_exit 0 'ok' -- "$py" -c "
import sys; sys.path.insert(0, '$src/python'); from ripples_plot import tables as ripples_csv
r = ripples_csv.read_csv('$tmp/frozen/fluxes.csv'); assert len(r) == 2 and all(r['err'] > 0), r; print('ok')"

json=$("$bin" splash --params "$p" --lambda 400 --members 2 --duration 10 --quantum 0.05 --target-error 0 --summary 2>/dev/null)
expect_exit 0 'ok' -- "$py" -c "
import json,sys; j=json.loads(sys.argv[1])
for k in ['sigma','sigma_err','c','c_err','sigma_theory','c_theory']: assert k in j and j[k] == j[k], k
assert j['members'] == 2 and j['antithetic'] is True and j['target_reached'] is False, j
print('ok')" "$json"
# rounds of 2 members until the (loose) target is met, never past --max-members
json=$("$bin" splash --params "$p" --lambda 400 --members 2 --max-members 6 --duration 10 --quantum 0.05 --target-error 1 --summary 2>/dev/null)
expect_exit 0 'ok' -- "$py" -c "
import json,sys; j=json.loads(sys.argv[1])
assert 2 <= j['members'] <= 6 and j['members'] % 2 == 0, j
assert j['target_reached'] == (j['sigma_err'] <= j['sigma_err_target']), j
print('ok')" "$json"

# The vector builds of the staged loop (the widest the CPU has, and AVX2) and the portable one give
# the same bits.
args=(splash --params "$src/params/mars.toml" --lambda 1000 --members 2 --target-error 0 --duration 40 --summary)
a=$("$bin" "${args[@]}" 2>/dev/null); b=$(RIPPLES_SPLASH_ISA=portable "$bin" "${args[@]}" 2>/dev/null)
c=$(RIPPLES_SPLASH_ISA=avx2 "$bin" "${args[@]}" 2>/dev/null)
expect_exit 0 'same' -- "$py" -c "
import json,sys; a, b, c = (json.loads(x) for x in sys.argv[1:4])
for j in (a, b, c): j.pop('seconds', None)
assert a == b == c, (a, b, c)
print('same')" "$a" "$b" "$c"

# Kill a flat-bed run after 12 of 24 snapshots, rerun the same command: identical NetCDF data.
args=(splash --params "$p" --flat --length 256 --duration 40 --snapshots 24 --quantum 0.05 --no-plot)
"$bin" "${args[@]}" --out "$tmp/full" >/dev/null 2>&1
"$bin" "${args[@]}" --out "$tmp/cut" --stop-after 12 >/dev/null 2>&1; rc=$?
[[ $rc -eq 3 && -s $tmp/cut/splash.checkpoint ]] && echo "ok: stopped with a checkpoint" || { echo "FAIL: stop-after rc=$rc"; fails=$((fails+1)); }
"$bin" "${args[@]}" --out "$tmp/cut" >/dev/null 2>&1
expect_exit 0 'identical' -- "$py" -c "
from netCDF4 import Dataset; import numpy as np, sys
a, b = Dataset(sys.argv[1]), Dataset(sys.argv[2])
assert np.array_equal(a['Z'][:], b['Z'][:]) and np.array_equal(a['time'][:], b['time'][:]); print('identical')" "$tmp/full/spacetime.nc" "$tmp/cut/spacetime.nc"
finish
