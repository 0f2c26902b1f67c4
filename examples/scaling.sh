#!/bin/bash
# Scaling on your machine (docs/scale-out.md): `validate` (2000 simulations) and a robust
# `tune` (pagmo:cmaes, 232 evaluations of 32 samples) on 1 and 2 threads and MPI ranks, with
# lanes off and on, three runs each. Prints the wall time of every run, the load average after
# it, and a hash of the outputs that must not change (validation.json and samples.csv; gains.json
# without its provenance block). Run from any folder; it writes sc-* and tu-* folders there.
#   bash examples/scaling.sh [path/to/smctune]
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
EXE=${1:-$ROOT/build/cli/smctune}
ENS=$ROOT/examples/ensembles/pendulum-robust.json
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
MPIRUN="mpirun --oversubscribe --allow-run-as-root"
V="validate --gains $ROOT/results/gains/rbfdospnftsm-robust.json --ensemble $ENS --first 1000"
T="tune --ensemble $ENS --train 32 --aggregate geomean --objective iae=1
   --constraint effort@quantile:0.9<=1x --constraint tv_u@quantile:0.9<=1x
   --algorithm pagmo:cmaes --budget 240 --starts 1 --threads 1"

timed() {  # label out-dir command...
  local label=$1 out=$2
  shift 2
  for rep in 1 2 3; do
    local s e
    s=$(date +%s.%N)
    "$@" --out "$out" --force >/dev/null 2>&1 || echo "$label: FAILED"
    e=$(date +%s.%N)
    echo "$label run $rep: $(echo "$e - $s" | bc) s, load $(cut -d' ' -f1 /proc/loadavg)"
  done
}

uptime
timed "validate 1 sample (fixed cost)" fixed $EXE $V --samples 1 --threads 1
for cfg in "1 off" "1 on" "2 off" "2 on"; do
  set -- $cfg
  timed "validate --threads $1 --lanes $2" sc-t$1-$2 $EXE $V --samples 1000 --threads $1 --lanes $2
  md5sum sc-t$1-$2/validation.json sc-t$1-$2/samples.csv
done
for cfg in "1 off" "2 off" "2 on"; do
  set -- $cfg
  timed "mpirun -np $1 validate --lanes $2" sc-r$1-$2 \
    $MPIRUN -np $1 $EXE $V --samples 1000 --threads 1 --lanes $2
  md5sum sc-r$1-$2/validation.json sc-r$1-$2/samples.csv
done
gains_hash() {
  python3 -c "import json,sys,hashlib; g=json.load(open(sys.argv[1])); del g['tuning']['provenance']; print(hashlib.md5(json.dumps(g, sort_keys=True).encode()).hexdigest())" "$1"
}
for cfg in "1 off" "1 on" "2 off" "2 on"; do
  set -- $cfg
  timed "tune --batch-threads $1 --lanes $2" tu-b$1-$2 $EXE $T --batch-threads $1 --lanes $2
  gains_hash tu-b$1-$2/gains.json
done
for lanes in off on; do
  timed "mpirun -np 2 tune --lanes $lanes" tu-r2-$lanes \
    $MPIRUN -np 2 $EXE $T --batch-threads 1 --lanes $lanes
  gains_hash tu-r2-$lanes/gains.json
done
uptime
