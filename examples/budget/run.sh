#!/usr/bin/env bash
# Budget efficiency of tuning pipelines: runs `smctune tune` for every pipeline x budget x seed
# and tabulates, per (pipeline, budget), the median over seeds of the tuned/paper ratios of
# IAE, effort and tv_u and of u_max, read from the `tuning` annotation of each gains.json.
# "met" counts the seeds whose set meets the issue's target: IAE <= IAE_TARGET x paper (0.83,
# the paper-4.1 target; the paper-4.2 problem's is 0.40), effort and tv_u <= paper, u_max <= 50.
#
#   examples/budget/run.sh [OUT_DIR]            (defaults below; build/cli/smctune must exist)
#   PIPELINES="pagmo:cmaes LN_BOBYQA" BUDGETS="500 1000" SEEDS="1 2 3" examples/budget/run.sh
#   EXTRA="--scenario paper-4.2 --free ..."    extra arguments for every run (default paper-4.1)
#   TABLE_ONLY=1 examples/budget/run.sh OUT    tabulate the runs OUT already holds, run nothing
#
# Runs that already have a gains.json in OUT_DIR are not repeated (the script can resume).
# Output: OUT_DIR/runs.tsv (one line per run) and OUT_DIR/table.md (the medians).
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-out/budget}
SMCTUNE=${SMCTUNE:-build/cli/smctune}
PIPELINES=${PIPELINES:-"GN_CRS2_LM,AUGLAG:LN_BOBYQA LN_BOBYQA pagmo:cmaes pagmo:cmaes,AUGLAG:LN_BOBYQA pagmo:xnes pagmo:sade"}
BUDGETS=${BUDGETS:-"500 1000 2000 3000"}
SEEDS=${SEEDS:-"1 2 3 4 5"}
THREADS=${THREADS:-2}
EXTRA=${EXTRA:-"--scenario paper-4.1"}
IAE_TARGET=${IAE_TARGET:-0.83}
mkdir -p "$OUT"
runs="$OUT/runs.tsv"
printf 'pipeline\tbudget\tseed\tevaluations\tseconds\tiae\tise\teffort\ttv_u\tu_max\n' >"$runs"
for b in $BUDGETS; do
  for p in $PIPELINES; do
    for s in $SEEDS; do
      dir="$OUT/$(echo "$p" | tr ',:' '+_')/b$b-s$s"
      mkdir -p "$(dirname "$dir")"
      if [[ ! -f "$dir/gains.json" && -n "${TABLE_ONLY:-}" ]]; then
        continue
      elif [[ ! -f "$dir/gains.json" ]]; then
        # shellcheck disable=SC2086  # EXTRA is a list of arguments
        "$SMCTUNE" tune $EXTRA --budget "$b" --seed "$s" --algorithm "$p" --threads "$THREADS" \
          --out "$dir" >"$dir.log" 2>&1 || { echo "failed: $p $b $s (see $dir.log)" >&2; continue; }
      fi
      # Ratios over the first scenario of the run (paper-4.1 by default).
      jq -r --arg p "$p" --arg b "$b" --arg s "$s" '
        .tuning as $t | ($t.scenarios[0].name) as $sc |
        $t.metrics.tuned[$sc].metrics as $m | $t.metrics.paper[$sc].metrics as $q |
        [$p, $b, $s, $t.provenance.evaluations, $t.provenance.wall_seconds,
         $m.iae / $q.iae, $m.ise / $q.ise, $m.effort / $q.effort, $m.tv_u / $q.tv_u, $m.u_max]
        | @tsv' "$dir/gains.json" >>"$runs"
    done
  done
done
# Medians per (pipeline, budget); met = seeds meeting the target.
{
  echo "| pipeline | budget | seeds | median IAE ratio | best IAE ratio | median effort ratio | median tv_u ratio | median u_max | met target | median s |"
  echo "|---|---|---|---|---|---|---|---|---|---|"
  tail -n +2 "$runs" | sort -t$'\t' -k1,1 -k2,2n -s | awk -F'\t' -v target="$IAE_TARGET" '
    function median(a, n,   i, j, t) {
      for (i = 2; i <= n; ++i) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; --j) a[j+1] = a[j]; a[j+1] = t }
      return n % 2 ? a[(n + 1) / 2] : 0.5 * (a[n / 2] + a[n / 2 + 1])
    }
    function flush() {
      if (n == 0) return
      best = iae[1]; for (i = 2; i <= n; ++i) if (iae[i] < best) best = iae[i]
      printf "| %s | %s | %d | %.3f | %.3f | %.3f | %.3f | %.1f | %d/%d | %.1f |\n", key_p, key_b, n,
             median(iae, n), best, median(eff, n), median(tv, n), median(um, n), met, n, median(sec, n)
      n = 0; met = 0
    }
    { if ($1 != key_p || $2 != key_b) { flush(); key_p = $1; key_b = $2 }
      ++n; iae[n] = $6; eff[n] = $8; tv[n] = $9; um[n] = $10; sec[n] = $5
      if ($6 <= target && $8 <= 1 + 1e-9 && $9 <= 1 + 1e-9 && $10 <= 50) ++met }
    END { flush() }'
} >"$OUT/table.md"
cat "$OUT/table.md"
