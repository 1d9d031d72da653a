# cmake --install: the installed ripples draws its figures with the plotting package installed
# beside it (share/ripples/python/ripples_plot), not with the source tree's.
bin=$1; src=$2
source "$src/tests/cli/lib.bash"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
build=$(cd "$(dirname "$bin")/.." && pwd)
expect_exit 0 'Installing' -- cmake --install "$build" --prefix "$tmp/x"
pkg=$tmp/x/share/ripples/python/ripples_plot
expect_exit 0 'installed' -- bash -c 'test -x "$1/bin/ripples" -a -f "$2/__main__.py" -a -f "$2/spacetime.py" -a -f "$2/sweep.py" && echo installed' _ "$tmp/x" "$pkg"
# Mark the installed copy: it leaves a file next to the PNG, which only the installed package does.
echo 'open(sys.argv[-1] + ".by-installed-package", "w").close()' >> "$pkg/__main__.py"
env -u RIPPLES_PLOT_DIR "$tmp/x/bin/ripples" splash --params "$src/params/earth.toml" --flat --length 256 --duration 20 \
  --snapshots 20 --quantum 0.05 --out "$tmp/flat" >/dev/null 2>&1
expect_exit 0 'drawn' -- bash -c 'test -s "$1/spacetime.png" -a -f "$1/spacetime.png.by-installed-package" && echo drawn' _ "$tmp/flat"
finish
