# ripples growth: sigma and c of a mode from DEM runs on a sinusoidal bed. Bad input exits 2; on two
# short runs (two seeds) the summary has its keys, the errors come from the runs' scatter, and the
# mode series file starts with a header.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
p="$src/params/earth.toml"; py=/usr/bin/python3
for seed in 1 2; do
  # the plane: the contract of `growth`, on a cheaper bed than the default slab
  "$bin" dem --params "$p" --geometry plane --mixing-length local --length 60 --bed-depth 4 --wavelength 30 \
    --amplitude 1.5 --time 12 --settle-time 4 \
    --surface-bin 5 --snapshot-interval 0.5 --seed $seed --out "$tmp/run$seed" >/dev/null 2>&1
done
expect_exit 0 'phi0' -- "$bin" growth --help
expect_exit 2 'not a whole fraction of the bed length 60 d' -- "$bin" growth --surface "$tmp/run1/surface.nc" --wavelength 7 --summary
expect_exit 2 'nothing would be written' -- "$bin" growth --surface "$tmp/run1/surface.nc" --wavelength 30
expect_exit 2 'need 4' -- "$bin" growth --surface "$tmp/run1/surface.nc" --wavelength 30 --skip 100 --summary
expect_exit 2 'one event log per run' -- "$bin" growth --surface "$tmp/run1/surface.nc" "$tmp/run2/surface.nc" \
  --events "$tmp/run1/events.csv" --wavelength 30 --summary
json=$("$bin" growth --surface "$tmp/run1/surface.nc" "$tmp/run2/surface.nc" --wavelength 30 --skip 1 --max-slope 0.5 --phi0 0.01 \
  --events "$tmp/run1/events.csv" "$tmp/run2/events.csv" --modulation-out "$tmp/modulation.csv" --out "$tmp/modes.csv" --summary)
expect_exit 0 'ok' -- "$py" -c "
import json, math, sys
j = json.loads(sys.argv[1])
for k in ['sigma', 'sigma_err', 'c', 'c_err', 'sigma_phi0', 'c_phi0', 'points', 'F_down_re', 'F_down_im', 'F_up_err', 'impact_rate']:
    assert k in j and math.isfinite(j[k]), k
assert j['runs'] == 2 and j['errors_from_runs'] and j['points'] >= 4, j
assert abs(j['sigma_phi0'] - j['sigma'] / 0.01) < 1e-9 * abs(j['sigma_phi0']) + 1e-300, j
for path in sys.argv[2:]:
    head = open(path).readline()
    assert head.startswith('# ripples'), (path, head)
print('ok')" "$json" "$tmp/modes.csv" "$tmp/modulation.csv"
# The committed form of a run: its mode.csv gives the same fit as its surface.nc (to the digits it holds).
expect_exit 2 'min-slope = 0.3: must be in \[0, --max-slope\)' -- "$bin" growth --mode "$tmp/run1/mode.csv" --wavelength 30 --min-slope 0.3 --max-slope 0.2 --summary
expect_exit 2 'max-slope = nan: must be' -- "$bin" growth --mode "$tmp/run1/mode.csv" --wavelength 30 --max-slope nan --summary
# A decaying mode: the window ends where k|Z^| first falls below --min-slope.
expect_exit 0 'ended' -- /usr/bin/python3 -c "
import json, subprocess, sys
run = lambda *extra: json.loads(subprocess.run([sys.argv[1], 'growth', '--mode', sys.argv[2], '--wavelength', '30', '--skip', '1',
                                                '--max-slope', '0.5', '--summary', *extra], capture_output=True, text=True, check=True).stdout)
full = run()
rows = [l.split(',') for l in open(sys.argv[2]) if l[0].isdigit()]
k = 2 * 3.141592653589793 / 30
slopes = [k * abs(complex(float(r[1]), float(r[2]))) for r in rows if float(r[0]) >= full['t_begin']]
cut = sorted(slopes)[len(slopes) // 2]  # the median: the window must end before the series does
ended = run('--min-slope', str(cut))
assert ended['t_end'] < full['t_end'] and ended['points'] < full['points'], (full, ended)
print('ended')" "$bin" "$tmp/run1/mode.csv"
expect_exit 2 'either as --surface' -- "$bin" growth --wavelength 30 --summary
expect_exit 2 'not --wavelength 15' -- "$bin" growth --mode "$tmp/run1/mode.csv" --wavelength 15 --summary
printf '# x\nt,zk_re,zk_im\n1,0.5,nan\n' > "$tmp/bad_mode.csv"
expect_exit 2 'bad_mode.csv:3' -- "$bin" growth --mode "$tmp/bad_mode.csv" --wavelength 30 --summary
from_surface=$("$bin" growth --surface "$tmp/run1/surface.nc" --wavelength 30 --skip 1 --max-slope 0.5 --summary)
from_mode=$("$bin" growth --mode "$tmp/run1/mode.csv" --wavelength 30 --skip 1 --max-slope 0.5 --summary)
expect_exit 0 'same' -- "$py" -c "
import json, sys
a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2])
for k in ['sigma', 'c', 'sigma_err', 'c_err']:
    assert abs(a[k] - b[k]) <= 1e-5 * abs(a[k]) + 1e-9, (k, a[k], b[k])
assert a['points'] == b['points'], (a, b)
print('same')" "$from_surface" "$from_mode"
finish
