# mpirun -np 2 ripples-mpi sweep gives the same CSV as a serial ripples sweep.
bin=$1; src=$2; mpi_bin=$(dirname "$bin")/ripples-mpi
source "$src/tests/cli/lib.bash"
if [[ ! -x $mpi_bin ]] || ! command -v mpirun >/dev/null; then echo "ok: skipped (no MPI build)"; finish; exit 0; fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
args=(sweep --params "$src/params/extended-data.toml" --vary transport.mu=20:20000:log:30 --vary transport.gamma_n=0.2:0.6:4 --no-plot --threads 1)
"$bin" "${args[@]}" --out "$tmp/serial" 2>/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mpirun --allow-run-as-root --oversubscribe -np 2 "$mpi_bin" "${args[@]}" --out "$tmp/mpi" 2>"$tmp/err" >/dev/null
rc=$?
[[ $rc -eq 0 ]] && echo "ok: mpirun exit 0" || { echo "FAIL: mpirun rc=$rc"; tail -5 "$tmp/err"; fails=$((fails+1)); }
cmp -s "$tmp/serial/sweep.csv" "$tmp/mpi/sweep.csv" && echo "ok: MPI CSV identical to serial" || { echo "FAIL: MPI CSV differs"; fails=$((fails+1)); }
finish
