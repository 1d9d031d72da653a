# Bad input never crashes: exit status 2 and a message naming file:line:col, key, value, allowed.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
good="$src/params/earth.toml"
mutate() { sed "$1" "$good" > "$tmp/$2.toml"; echo "$tmp/$2.toml"; }

expect_exit 2 'malformed TOML' -- "$bin" dispersion --params "$(mutate 's/^mu = 750/mu = = 750/' malformed)"
expect_exit 2 'malformed.toml:[0-9]+:[0-9]+' -- "$bin" dispersion --params "$tmp/malformed.toml"
expect_exit 2 'unknown key transport.mux' -- "$bin" dispersion --params "$(mutate 's/^mu = 750/mu = 750\nmux = 1/' unknown)"
expect_exit 2 'missing key gamma_n' -- "$bin" dispersion --params "$(mutate '/^gamma_n/d' missing)"
expect_exit 2 'nonfinite.toml:[0-9]+:[0-9]+: transport.mu .*finite' -- "$bin" dispersion --params "$(mutate 's/^mu = 750/mu = nan/' nonfinite)"
expect_exit 2 'transport.mu = -750: .*> 0' -- "$bin" dispersion --params "$(mutate 's/^mu = 750/mu = -750/' negative)"
expect_exit 2 'transport.mu = 0: .*> 0' -- "$bin" dispersion --params "$(mutate 's/^mu = 750/mu = 0/' zero)"
expect_exit 2 'transport.l_min = 0: must be > 0 when alpha <= 0' -- "$bin" dispersion --params "$(mutate 's/^l_min = 0.1 /l_min = 0 /' lmin)"
expect_exit 2 'diverges' -- "$bin" dispersion --params "$(sed 's/^gamma_n = 0.18/gamma_n = -0.5/' "$src/params/venus.toml" > "$tmp/div.toml"; echo "$tmp/div.toml")"
expect_exit 2 'lambda 0: wavelengths must be finite and > 0' -- "$bin" dispersion --params "$good" --lambda 0
expect_exit 2 'lambda -3' -- "$bin" dispersion --params "$good" --lambda 100,-3
expect_exit 2 'lambda' -- "$bin" dispersion --params "$good" --lambda abc
expect_exit 2 'lambda nan|finite' -- "$bin" dispersion --params "$good" --lambda nan
expect_exit 2 'lambda-min' -- "$bin" dispersion --params "$good" --lambda-min 100 --lambda-max 10
expect_exit 2 'points' -- "$bin" dispersion --params "$good" --points 1
expect_exit 2 'allowed are first-order, exponential, fixed' -- "$bin" dispersion --params "$good" --lag second-order
expect_exit 2 'allowed are full, salton-repton' -- "$bin" dispersion --params "$good" --model dunes
expect_exit 2 'no \[table\]' -- "$bin" dispersion --params "$good" --laws table
expect_exit 2 'needs power-law laws and --lag first-order' -- "$bin" dispersion --params "$good" --lag exponential --method closed-form
expect_exit 2 'does not exist|cannot open' -- "$bin" dispersion --params "$tmp/none.toml"
expect_exit 2 'required' -- "$bin" dispersion
finish
