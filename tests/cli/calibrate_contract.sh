# ripples calibrate: synthetic events -> params file that both dispersion paths read; bad input exits 2.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
expect_exit 2 'exactly one of --events' -- "$bin" calibrate
expect_exit 2 'cannot open the event log' -- "$bin" calibrate --events "$tmp/none.csv"
printf '# length: 100\ngrain,t,x,z,vx,vz,direction\n1,0.5,3,0.7,1,1,2\n' > "$tmp/bad.csv"
expect_exit 2 'bad.csv:3: .*direction \+1 or -1' -- "$bin" calibrate --events "$tmp/bad.csv"
expect_exit 2 'allowed are most-energetic, most-recent' -- "$bin" calibrate --synthetic "$src/params/earth.toml" --attribution newest
"$bin" calibrate --synthetic "$src/params/earth.toml" --impacts 50000 --bootstrap 10 --events-out "$tmp/events.csv" \
  --out "$tmp/earth-syn.toml" >/dev/null 2>&1
expect_exit 0 'lambda_max' -- "$bin" dispersion --params "$tmp/earth-syn.toml" --laws table --summary
expect_exit 0 'lambda_max' -- "$bin" dispersion --params "$tmp/earth-syn.toml" --summary
expect_exit 0 'mean_replacement' -- "$bin" calibrate --events "$tmp/events.csv" --bootstrap 10 --summary
finish
