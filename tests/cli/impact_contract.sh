# ripples impact: bad input exits 2; on a short run energy never grows through the splash and a
# head-on impact on a resting bed rebounds below e_n, in the plane and in the slab; the same seed
# gives the same shots on any thread count.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
p="$src/params/earth.toml"; py=/usr/bin/python3
short=(impact --params "$p" --geometry plane --length 30 --bed-depth 6 --settle-time 5 --follow-time 1.5)

expect_exit 0 'sqrt\(g d\)' -- "$bin" impact --help
expect_exit 2 'angle = 0: must be in \(1, 90\]' -- "$bin" "${short[@]}" --angle 0 --summary
expect_exit 2 'shots = 1: must be in \[2, 1e6\]' -- "$bin" "${short[@]}" --shots 1 --summary
expect_exit 2 'nothing would be written' -- "$bin" "${short[@]}"

json=$("$bin" "${short[@]}" --shots 6 --threads 2 --out "$tmp/oblique" --summary 2>/dev/null)
expect_exit 0 'ok' -- "$py" -c "
import json, sys
j = json.loads(sys.argv[1])
for k in ['impact_speed', 'rebound_probability', 'restitution', 'rebound_angle', 'ejecta_mean', 'ejecta_speed_mean']:
    assert k in j and k + '_err' in j, k
sys.path.insert(0, sys.argv[3] + '/python'); from ripples_plot import tables as ripples_csv
r = ripples_csv.read_csv(sys.argv[2])
assert len(r) == 6 and (r['energy_out'] <= r['energy_in']).all(), r          # energy cannot grow
assert (r['v_in'] > 0).all() and r['ejecta'].sum() > 0, r
print('ok')" "$json" "$tmp/oblique/impacts.csv" "$src"
one=$("$bin" "${short[@]}" --shots 6 --threads 1 --summary 2>/dev/null)
expect_exit 0 'same' -- "$py" -c "
import json, sys; a, b = json.loads(sys.argv[1]), json.loads(sys.argv[2]); assert a == b, (a, b); print('same')" "$json" "$one"

# Head-on on a resting bed: the grain gives energy to the bed, so it rebounds below e_n = 0.9.
"$bin" "${short[@]}" --shots 4 --angle 90 --speed 10 --out "$tmp/head-on" >/dev/null 2>&1
expect_exit 0 'below e_n' -- "$py" -c "
import sys; sys.path.insert(0, sys.argv[2] + '/python'); from ripples_plot import tables as ripples_csv
r = ripples_csv.read_csv(sys.argv[1])
hit = r[r['rebound'] == 1]
assert len(hit) > 0 and (hit['v_out'] / hit['v_in'] < 0.9).all(), r
print('below e_n')" "$tmp/head-on/impacts.csv" "$src"

# The same two checks in the quasi-3-D slab, the default (impactor at a random y).
slab=(impact --params "$p" --length 30 --bed-depth 6 --settle-time 5 --follow-time 1.5)
"$bin" "${slab[@]}" --shots 4 --out "$tmp/slab" >/dev/null 2>&1
"$bin" "${slab[@]}" --shots 4 --angle 90 --speed 10 --out "$tmp/slab-head-on" >/dev/null 2>&1
expect_exit 0 'slab ok' -- "$py" -c "
import sys; sys.path.insert(0, sys.argv[3] + '/python'); from ripples_plot import tables as ripples_csv
r = ripples_csv.read_csv(sys.argv[1])
assert len(r) == 4 and (r['energy_out'] <= r['energy_in']).all() and r['ejecta'].sum() > 0, r
hit = ripples_csv.read_csv(sys.argv[2]); hit = hit[hit['rebound'] == 1]
assert len(hit) > 0 and (hit['v_out'] / hit['v_in'] < 0.9).all(), hit
print('slab ok')" "$tmp/slab/impacts.csv" "$tmp/slab-head-on/impacts.csv" "$src"
expect_exit 2 'geometry' -- "$bin" "${slab[@]}" --geometry tube --summary
finish
