#!/usr/bin/env bash
# `mpirun -n 2` against the serial program: the same table to the byte (CSV and HDF5, reference
# and DEM), failures on the ranks reported once as the serial run reports them and no file, a
# command that does not divide its work refused, and an SPH study whose files hold the same rows
# but for the wall times.
# Usage: mpi_runs.sh PENDULAR_BIN MPIEXEC SOURCE_DIR WORK_DIR
set -euo pipefail
pendular=$1 mpiexec=$2 source=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"
mpi=("$mpiexec" --allow-run-as-root --oversubscribe -n 2 -x OMP_NUM_THREADS=1)
fail() { echo "mpi_runs: $*"; exit 1; }

for args in "--preset alumina-44um --St 0.5:40:57 --log" \
            "--preset chrome-steel-14um --v0 0.01,0.3,0.07,1.2,0.2 --solver dem --dt 2e-8"; do
  for ext in csv h5; do
    # shellcheck disable=SC2086
    "$pendular" table $args --out serial.$ext > /dev/null
    # shellcheck disable=SC2086
    "${mpi[@]}" "$pendular" table $args --out ranks.$ext > /dev/null
    cmp serial.$ext ranks.$ext || fail "table $args: the 2-rank .$ext differs from the serial one"
    echo "table $args (.$ext): 2 ranks = serial, byte for byte"
  done
done

# the second point (rank 1's) and the third (rank 0's) fail on CVODE's step budget: exit 1, the
# second point's message once (the serial run's), no table
bad=(--preset stainless-steel-smooth --St 3,2.2806923,2.2806924 --set solver.max_steps=1000 --set solver.rtol=1e-14)
set +e
"$pendular" table "${bad[@]}" --out serial_bad.csv 2> serial.err; serial_status=$?
"${mpi[@]}" "$pendular" table "${bad[@]}" --out ranks_bad.csv > /dev/null 2> ranks.err; ranks_status=$?
set -e
[ $serial_status -eq 1 ] || fail "serial failure status $serial_status"
[ $ranks_status -eq 1 ] || fail "2-rank failure status $ranks_status"
[ "$(grep -c '^pendular: numerical failure:' ranks.err)" -eq 1 ] || fail "the failure was not reported once: $(cat ranks.err)"
grep -q "$(cat serial.err)" ranks.err || fail "2-rank message differs: $(cat ranks.err) vs $(cat serial.err)"
[ ! -e ranks_bad.csv ] || fail "a failed 2-rank table left a file"
echo "failures on both ranks: status 1, the first failing point's message once, no file"

# a command that does not divide its work is refused under mpirun, once
set +e
"${mpi[@]}" "$pendular" collide --v0 0.2 > /dev/null 2> collide.err; collide_status=$?
set -e
[ $collide_status -eq 2 ] || fail "collide under mpirun: status $collide_status"
[ "$(grep -c 'only table and sph-study divide their work' collide.err)" -eq 1 ] || fail "collide under mpirun: $(cat collide.err)"
echo "collide under mpirun -n 2: refused once, status 2"

# the SPH study: the same rows in study.csv, study.json and the runs, wall times aside
study=("$source/cases/sph-seed.toml" --v0 0.205 --quiet --spacings 28e-6,26e-6 --set sph.end_time=0.012)
OMP_NUM_THREADS=1 "$pendular" sph-study "${study[@]}" --out study_serial > /dev/null
"${mpi[@]}" "$pendular" sph-study "${study[@]}" --out study_ranks > /dev/null
python3 - study_serial study_ranks <<'PY'
import csv, json, sys
a, b = sys.argv[1:]
def rows(d):
    return [{k: v for k, v in r.items() if k != "wall_s"}
            for r in csv.DictReader(l for l in open(f"{d}/study.csv") if not l.startswith("#"))]
assert rows(a) == rows(b), (rows(a), rows(b))
def summary(d):
    j = json.load(open(f"{d}/study.json"))
    for r in j["runs"]:
        r.pop("wall_s")
    return j
assert summary(a) == summary(b), "study.json differs beyond the wall times"
print(f"sph-study: {len(rows(a))} runs, 2 ranks = serial (study.csv and study.json, wall times aside)")
PY
