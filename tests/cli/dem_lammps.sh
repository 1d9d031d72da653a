# ripples-mpi dem --engine lammps: a short Venus run on 2 ranks writes the native run's outputs,
# `ripples calibrate` reads its events, and the engine's limits are refused with exit 2.
bin=$1; src=$2; mpi_bin=$(dirname "$bin")/ripples-mpi
source "$src/tests/cli/lib.bash"
p=$src/params/venus.toml
# without MPI: the option says where the engine runs
expect_exit 2 'mpirun -np N ripples-mpi dem --engine lammps' -- "$bin" dem --engine lammps --params "$p" --out /tmp/x
expect_exit 2 'viscous tangential law only.*--engine lammps' -- "$bin" dem --params "$p" --tangential-spring 0.3 --out /tmp/x
if [[ ! -x $mpi_bin ]] || ! command -v mpirun >/dev/null; then echo "ok: skipped the runs (no MPI build)"; finish; exit 0; fi
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
if ! "$mpi_bin" dem --engine lammps --params "$p" --out "$tmp/probe" --geometry plane --sleep 2>&1 | grep -q -- '--sleep'; then
  expect_exit 2 'built without LAMMPS.*--with-lammps' -- "$mpi_bin" dem --engine lammps --params "$p" --out "$tmp/none"
  echo "ok: skipped the runs (ripples-mpi without LAMMPS)"; finish; exit 0
fi
expect_exit 2 'drop --sleep' -- "$mpi_bin" dem --engine lammps --params "$p" --out "$tmp/s" --geometry plane --sleep
expect_exit 2 'one process.*--engine lammps' -- mpirun -np 2 "$mpi_bin" dem --params "$p" --out "$tmp/n"

json=$(mpirun -np 2 "$mpi_bin" dem --engine lammps --params "$p" --length 150 --time 60 --settle-time 5 \
       --out "$tmp/run" --summary 2>"$tmp/err"); rc=$?
[[ $rc -eq 0 ]] && echo "ok: mpirun -np 2 exit 0" || { echo "FAIL: rc=$rc"; tail -5 "$tmp/err"; fails=$((fails+1)); }
for f in events.csv surface.nc wind.csv stress.csv summary.json lammps.log; do
  [[ -s $tmp/run/$f ]] && echo "ok: $f" || { echo "FAIL: no $f"; fails=$((fails+1)); }
done
expect_exit 0 '^# engine: lammps' -- head -20 "$tmp/run/events.csv"
expect_exit 0 'ok' -- /usr/bin/python3 -c "
import json, sys; j = json.loads(sys.argv[1])
assert j['engine'] == 'lammps' and j['ranks'] == 2 and j['finished'] and j['geometry'] == 'slab', j
assert 0.01 < j['moving_grains_per_area'] < 1 and j['mass_flux'] > 0 and j['impacts'] > 20, j
print('ok')" "$json"
# killed after its first checkpoint (10 sqrt(d/g)) and rerun: the same outputs as the run left alone (the plane: cheaper)
short=(dem --engine lammps --params "$p" --geometry plane --mixing-length local --length 100 --time 25 --settle-time 5)
mpirun -np 2 "$mpi_bin" "${short[@]}" --out "$tmp/whole" >/dev/null 2>&1
mpirun -np 2 "$mpi_bin" "${short[@]}" --out "$tmp/cut" --stop-after 1 >/dev/null 2>&1; rc=$?
[[ $rc -eq 3 && -s $tmp/cut/checkpoint.bin ]] && echo "ok: stopped with a checkpoint" || { echo "FAIL: stop rc=$rc"; fails=$((fails+1)); }
expect_exit 0 'resumed at t = 10' -- mpirun -np 2 "$mpi_bin" "${short[@]}" --out "$tmp/cut"
for f in events.csv wind.csv stress.csv; do
  if cmp -s <(grep -v '^#' "$tmp/whole/$f") <(grep -v '^#' "$tmp/cut/$f"); then echo "ok: resumed $f identical"
  else echo "FAIL: resumed $f differs"; fails=$((fails+1)); fi
done
# a tangential spring with history (LAMMPS' linear_history): a run goes through
expect_exit 0 'linear_history' -- bash -c "mpirun -np 2 '$mpi_bin' dem --engine lammps --params '$p' --length 50 --time 2 \
  --settle-time 1 --tangential-spring 0.2857 --out '$tmp/spring' >/dev/null 2>&1 && grep pair_coeff '$tmp/spring/lammps.log'"
# the x-z plane (LAMMPS in 2-D); the run above is the default quasi-3-D slab (y periodic over 1 d)
json=$(mpirun -np 2 "$mpi_bin" dem --engine lammps --params "$p" --geometry plane --length 60 --time 8 --settle-time 3 \
       --out "$tmp/plane" --summary 2>/dev/null)
expect_exit 0 'ok' -- /usr/bin/python3 -c "
import json, sys; j = json.loads(sys.argv[1])
assert j['geometry'] == 'plane' and j['finished'] and 0.45 < j['packing'] < 0.9 and j['mass_flux'] > 0, j
print('ok')" "$json"
# a checkpoint of our own engine in --out is refused on every rank (exit 2, no rank left waiting)
"$bin" dem --params "$p" --length 50 --time 1 --settle-time 0.5 --out "$tmp/native" --stop-after 10 >/dev/null 2>&1
expect_exit 2 'progress of another command' -- timeout 120 mpirun -np 2 "$mpi_bin" dem --engine lammps --params "$p" \
  --length 50 --time 1 --settle-time 0.5 --out "$tmp/native"
# a short record: coarse bins, every mean of 20 hops
expect_exit 0 "gamma_n" -- "$bin" calibrate --events "$tmp/run/events.csv" --out "$tmp/laws.toml" --bins 8 --bin-max-error 0 --summary
finish
