# ripples sweep: bad input, thread-count independence, resume after a kill gives the same CSV.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
p="$src/params/extended-data.toml"

expect_exit 2 'form KEY=START:STOP' -- "$bin" sweep --params "$p" --vary transport.mu --out "$tmp/a"
expect_exit 2 'not a numeric key' -- "$bin" sweep --params "$p" --vary transport.muu=1:2:3 --out "$tmp/a"
expect_exit 2 'log axis needs START > 0' -- "$bin" sweep --params "$p" --vary transport.mu=-1:20:log:3 --out "$tmp/a"
expect_exit 2 'sweep point 0 .*transport.mu=-5' -- "$bin" sweep --params "$p" --vary transport.mu=-5:20:3 --out "$tmp/a"
expect_exit 2 'allowed are analytic, splash' -- "$bin" sweep --params "$p" --vary transport.mu=10:20:3 --engine dem --out "$tmp/a"

args=(sweep --params "$p" --vary transport.mu=20:20000:log:40 --vary transport.gamma_n=0.2:0.6:5 --no-plot)
"$bin" "${args[@]}" --out "$tmp/one" --threads 1 2>/dev/null
"$bin" "${args[@]}" --out "$tmp/two" --threads 2 2>/dev/null
cmp -s "$tmp/one/sweep.csv" "$tmp/two/sweep.csv" && echo "ok: 1 and 2 threads identical" || { echo "FAIL: thread count changes the CSV"; fails=$((fails+1)); }
"$bin" "${args[@]}" --out "$tmp/cut" --threads 2 --stop-after 77 2>/dev/null; rc=$?
[[ $rc -eq 3 && ! -e $tmp/cut/sweep.csv ]] && echo "ok: killed mid-sweep" || { echo "FAIL: stop-after rc=$rc"; fails=$((fails+1)); }
"$bin" "${args[@]}" --out "$tmp/cut" --threads 2 2>"$tmp/err"
grep -q "resumed 77 points" "$tmp/err" && echo "ok: resumed" || { echo "FAIL: no resume"; cat "$tmp/err"; fails=$((fails+1)); }
cmp -s "$tmp/one/sweep.csv" "$tmp/cut/sweep.csv" && echo "ok: resumed CSV identical" || { echo "FAIL: resumed CSV differs"; fails=$((fails+1)); }
# The splash engine: errors for every reported quantity (tiny effort: 2 members, coarse quantum).
"$bin" sweep --params "$src/params/earth.toml" --vary transport.mu=600:900:2 --engine splash --members 2 --quantum 0.1 \
  --no-plot --out "$tmp/splash" 2>/dev/null
expect_exit 0 'ok' -- /usr/bin/python3 -c "
import sys
rows = [l.strip().split(',') for l in open(sys.argv[1]) if not l.startswith('#')]
head, data = rows[0], rows[1:]
assert 'sigma_max_err' in head and 'lambda_max_err' in head and len(data) == 2, head
v = dict(zip(head, map(float, data[0])))
assert 100 < v['lambda_max'] < 600 and v['sigma_max'] > 0 and v['sigma_max_err'] > 0, v
print('ok')" "$tmp/splash/sweep.csv"
finish
