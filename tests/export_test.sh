#!/usr/bin/env bash
# `smctune export` of every committed gain set (results/gains/*.json) on paper-4.2:
#  - the double and float exports compile with the host's gcc and clang under
#    -std=c99 -Wall -Wextra -Werror -pedantic;
#  - replay.c of the double export reproduces the discrete-realisation run's u_cmd to 1e-12
#    relative (every instant);
#  - both compile for a Cortex-M4F (arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard
#    -mfpu=fpv4-sp-d16 -O2), with their .text/.data sizes (arm-none-eabi-size) and the deepest
#    stack frame (-fstack-usage) printed; without the cross compiler this part is skipped,
#    except under CI (CI=true), where it fails;
#  - on an x86-64 host with FMA, the replay again with gcc and clang under -std=gnu99
#    -march=haswell (contraction on by default): the generated pragmas keep a * b + c unfused;
#  - where qemu-system-arm is found, tests/export_qemu.sh runs the float and double controllers
#    on the emulated Cortex-M4 (mps2-an386) and compares their u with the host's.
# Usage: export_test.sh SMCTUNE_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
cflags=(-std=c99 -Wall -Wextra -Werror -pedantic -O2)
armflags=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 -fstack-usage)
have_arm=0
if command -v arm-none-eabi-gcc > /dev/null; then
  have_arm=1
elif [ "${CI:-}" = true ]; then
  echo "export_test: arm-none-eabi-gcc is missing (.ci/install-deps installs gcc-arm-none-eabi)" >&2
  exit 1
else
  echo "export_test: arm-none-eabi-gcc not found, Cortex-M4F build skipped"
fi
compilers=(cc)
command -v clang > /dev/null && compilers+=(clang)
fma=0
grep -qw fma /proc/cpuinfo 2> /dev/null && grep -qw avx2 /proc/cpuinfo && fma=1
# Column 19 of trajectory.csv is u_cmd; every row of the replay must agree to 1e-12 relative.
check_replay() {  # label, trajectory.csv, replay output
  paste -d, <(tail -n +2 "$2" | cut -d, -f19) <(tail -n +2 "$3" | cut -d, -f2) |
    awk -F, -v what="$1" '
      { d = $1 - $2; if (d < 0) d = -d; a = $1 < 0 ? -$1 : $1;
        r = d == 0 ? 0 : d / a; if (r > worst) worst = r; n++ }
      END { printf "replay %s: %d instants, max relative difference %.3g\n", what, n, worst;
            if (n < 8000 || worst > 1e-12) exit 1 }'
}
sets=0
for gains in "$src"/results/gains/*.json; do
  name=$(basename "$gains" .json)
  w="$work/$name"
  "$exe" simulate --gains "$gains" --scenario paper-4.2 --realisation discrete --out "$w/run" \
    > /dev/null
  for real in double float; do
    "$exe" export --gains "$gains" --scenario paper-4.2 --out "$w/$real" --prefix ctl \
      --real "$real" > /dev/null
    for c in "${compilers[@]}"; do
      "$c" "${cflags[@]}" -c "$w/$real/ctl.c" -o "$w/$real/ctl-$c.o"
      "$c" "${cflags[@]}" -c "$w/$real/replay.c" -I "$w/$real" -o "$w/$real/replay-$c.o"
    done
    if [ "$have_arm" = 1 ]; then
      (cd "$w/$real" && arm-none-eabi-gcc "${cflags[@]}" "${armflags[@]}" -c ctl.c -o ctl-m4.o)
      size=$(arm-none-eabi-size "$w/$real/ctl-m4.o" | awk 'NR == 2 {print $1 " B .text, " $2 " B .data, " $3 " B .bss"}')
      stack=$(sort -t$'\t' -k2 -n "$w/$real/ctl-m4.su" | tail -1 | awk -F'\t' '{print $2 " B (" $1 ")"}')
      echo "cortex-m4f $name $real: $size; deepest frame $stack"
    fi
  done
  cc "${cflags[@]}" "$w/double/replay.c" "$w/double/ctl.c" -lm -o "$w/replay"
  "$w/replay" "$w/run/trajectory.csv" > "$w/u.csv"
  check_replay "$name" "$w/run/trajectory.csv" "$w/u.csv"
  if [ "$fma" = 1 ]; then
    for c in "${compilers[@]}"; do
      "$c" -std=gnu99 -O2 -march=haswell "$w/double/replay.c" "$w/double/ctl.c" -lm \
        -o "$w/replay-fma"
      "$w/replay-fma" "$w/run/trajectory.csv" > "$w/u-fma.csv"
      check_replay "$name ($c -std=gnu99 -march=haswell)" "$w/run/trajectory.csv" "$w/u-fma.csv"
    done
  fi
  sets=$((sets + 1))
done
[ "$sets" -ge 4 ] || { echo "export_test: only $sets gain sets found" >&2; exit 1; }
if [ "$have_arm" = 1 ] && command -v qemu-system-arm > /dev/null; then
  bash "$src/tests/export_qemu.sh" "$exe" "$src" "$work/qemu"
fi
echo "export_test: $sets gain sets exported, compiled and replayed"
