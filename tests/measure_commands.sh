#!/usr/bin/env bash
# The whole-command figures of docs/performance.md: each command with --lanes off and on (one
# thread, so the ratio is the kernel's and not the pool's), then the main job's robust tune and
# the default nominal tune. Prints one line per run (wall and user seconds) and the on/off
# ratios; writes into a temporary folder it removes. Usage, from a Release build:
#   bash tests/measure_commands.sh [build/cli/smctune]
set -euo pipefail
cd "$(dirname "$0")/.."
EXE=${1:-build/cli/smctune}
[ -x "$EXE" ] || { echo "measure_commands.sh: no executable at $EXE (build first)" >&2; exit 2; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
E=examples/ensembles/pendulum-robust.json
X=examples/ensembles/pendulum-expression-robust.json
ROBUST=(tune --ensemble "$E" --train 32 --aggregate geomean --objective iae=1
  --constraint 'effort@quantile:0.9<=1x' --constraint 'tv_u@quantile:0.9<=1x'
  --algorithm LN_COBYLA)
VALIDATE=(validate --gains results/gains/rbfdospnftsm-robust.json
  --gains results/gains/rbfdospnftsm-paper-4.1.json --first 1000)

# run NAME ARGS...: runs smctune ARGS --out TMP/NAME --force, prints "NAME wall user", and
# leaves the user seconds in $USER_S.
run() {
  local name=$1
  shift
  local t0 t1 u
  t0=$(date +%s.%N)
  u=$( { TIMEFORMAT=%U; time "$EXE" "$@" --out "$TMP/$name" --force > /dev/null 2> "$TMP/$name.err"; } 2>&1) ||
    { cat "$TMP/$name.err" >&2; exit 1; }
  t1=$(date +%s.%N)
  USER_S=$u
  awk -v n="$name" -v a="$t0" -v b="$t1" -v u="$u" \
    'BEGIN { printf "%-34s wall %7.2f s   user %7.2f s\n", n, b - a, u }'
}

# pair NAME ARGS...: the command with --lanes off, then on, and the user-time ratio.
pair() {
  local name=$1 off on
  shift
  run "$name-lanes-off" "$@" --threads 1 --lanes off
  off=$USER_S
  run "$name-lanes-on" "$@" --threads 1 --lanes on
  on=$USER_S
  awk -v n="$name" -v off="$off" -v on="$on" \
    'BEGIN { printf "%-34s on vs off %.2fx (user)\n", n, off / on }'
}

pair robust-tune-300 "${ROBUST[@]}" --budget 300
pair validate-1000x2 "${VALIDATE[@]}" --ensemble "$E" --samples 1000
pair expression-validate-200x2 "${VALIDATE[@]}" --ensemble "$X" --samples 200
run main-job-robust-tune-3000 "${ROBUST[@]}" --budget 3000
run tune-paper-4.1-default tune --scenario paper-4.1
