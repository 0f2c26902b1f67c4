#!/usr/bin/env bash
# The exported controller on an emulated Cortex-M4F: qemu-system-arm, machine mps2-an386, with
# semihosting. The RBFDOSPNFTSM + ATD set runs the first 2000 instants of its discrete paper-4.2
# run (the recorded x1_meas, x2_meas, v compiled into the program), prints each u as its IEEE
# bits, and the host compares: the double build with the simulator's u_cmd, the float build with
# the host's float build of the same code (both use their own C library's exp and log, so the
# differences printed are the targets' libm differences, not the law's).
# Usage: export_qemu.sh SMCTUNE_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 w=$3
rm -rf "$w" && mkdir -p "$w"
n=2000
gains="$src/results/gains/rbfdospnftsm-paper-4.2-atd.json"
"$exe" simulate --gains "$gains" --scenario paper-4.2 --realisation discrete --out "$w/run" \
  > /dev/null
# The inputs of the first n instants as a C table (columns 17, 18, 5: x1_meas, x2_meas, v).
awk -F, -v n=$n 'NR == 1 { print "#define N_IN " n "\nstatic const double in[N_IN][3] = {"; next }
                 NR <= n + 1 { print "  {" $17 ", " $18 ", " $5 "}," }
                 END { print "};" }' "$w/run/trajectory.csv" > "$w/inputs.h"
cat > "$w/link.ld" << 'EOF'
MEMORY {
  CODE (rwx) : ORIGIN = 0x00000000, LENGTH = 4M
  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
ENTRY(reset)
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) } > CODE
  .ARM.exidx : { *(.ARM.exidx*) } > CODE
  .data : { *(.data*) } > RAM
  .bss (NOLOAD) : { __bss_start__ = .; *(.bss*) *(COMMON) __bss_end__ = .; } > RAM
  _estack = ORIGIN(RAM) + LENGTH(RAM);
  end = .;
}
EOF
cat > "$w/main.c" << 'EOF'
/* Runs ctl_step over the recorded inputs and prints each u's bits by semihosting. */
#include <string.h>

#include "ctl.h"
#include "inputs.h"

extern char _estack, __bss_start__, __bss_end__;
int main(void);

static void sh_call(int op, const void *arg) {
  register int r0 __asm__("r0") = op;
  register const void *r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
}

void reset(void) {
  char *p;
  *(volatile unsigned long *)0xE000ED88 |= 0xFUL << 20; /* CPACR: FPU on */
  __asm__ volatile("dsb\n\tisb");
  for (p = &__bss_start__; p < &__bss_end__; ++p) *p = 0;
  main();
  sh_call(0x18, (const void *)0x20026); /* SYS_EXIT, ADP_Stopped_ApplicationExit */
  for (;;) {
  }
}
static void hang(void) {
  for (;;) {
  }
}
__attribute__((section(".vectors"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))&_estack, reset, hang, hang, hang, hang, hang, hang,
    hang, hang, hang, hang, hang, hang, hang, hang};

int main(void) {
  static const char hex[] = "0123456789abcdef";
  ctl_state s;
  int i, k;
  ctl_init(&s);
  for (i = 0; i < N_IN; ++i) {
    const CTL_REAL u = ctl_step(&s, (CTL_REAL)in[i][0], (CTL_REAL)in[i][1], (CTL_REAL)in[i][2]);
    unsigned char b[sizeof u];
    char line[2 * sizeof u + 2];
    memcpy(b, &u, sizeof u);
    for (k = 0; k < (int)sizeof u; ++k) { /* little-endian: most significant byte last */
      line[2 * k] = hex[b[sizeof u - 1 - k] >> 4];
      line[2 * k + 1] = hex[b[sizeof u - 1 - k] & 15];
    }
    line[2 * sizeof u] = '\n';
    line[2 * sizeof u + 1] = '\0';
    sh_call(0x04, line); /* SYS_WRITE0 */
  }
  return 0;
}
EOF
cat > "$w/decode.c" << 'EOF'
/* Hex IEEE bits (16 digits: double, 8: float) per line to %.17g. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
int main(void) {
  char line[64];
  while (fgets(line, sizeof line, stdin)) {
    const size_t n = strspn(line, "0123456789abcdef");
    unsigned long long v = strtoull(line, NULL, 16);
    if (n == 16) {
      double d;
      memcpy(&d, &v, sizeof d);
      printf("%.17g\n", d);
    } else if (n == 8) {
      unsigned int w = (unsigned int)v;
      float f;
      memcpy(&f, &w, sizeof f);
      printf("%.17g\n", (double)f);
    }
  }
  return 0;
}
EOF
cc -O2 -o "$w/decode" "$w/decode.c"
compare() {  # reference file, target file, label
  paste -d, "$1" "$2" | awk -F, -v what="$3" '
    { d = $1 - $2; if (d < 0) d = -d; a = $1 < 0 ? -$1 : $1; r = d == 0 ? 0 : d / a;
      if (r > worst) worst = r; n++ }
    END { printf "qemu mps2-an386 %s: %d instants, max relative difference %.3g\n", what, n, worst;
          if (n != '"$n"') exit 1 }'
}
for real in double float; do
  d="$w/$real"
  "$exe" export --gains "$gains" --scenario paper-4.2 --out "$d" --prefix ctl --real "$real" \
    > /dev/null
  arm-none-eabi-gcc -std=gnu99 -Wall -Wextra -Werror -mcpu=cortex-m4 -mthumb -mfloat-abi=hard \
    -mfpu=fpv4-sp-d16 -O2 -DCTL_REAL="$real" -nostartfiles --specs=nosys.specs -T "$w/link.ld" \
    -I "$d" -I "$w" "$w/main.c" "$d/ctl.c" -lm -o "$d/m4.elf"
  timeout 120 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none \
    -serial none -semihosting-config enable=on,target=native -kernel "$d/m4.elf" \
    < /dev/null > "$d/m4.hex" 2>&1
  "$w/decode" < "$d/m4.hex" > "$d/m4.u"
  if [ "$real" = double ]; then
    awk -F, -v n=$n 'NR > 1 && NR <= n + 1 { print $19 }' "$w/run/trajectory.csv" > "$d/ref.u"
    compare "$d/ref.u" "$d/m4.u" "double against the simulator"
  else
    cc -std=c99 -O2 "$d/replay.c" "$d/ctl.c" -lm -o "$d/replay"
    "$d/replay" "$w/run/trajectory.csv" > "$d/replay.csv"
    awk -F, -v n=$n 'NR > 1 && NR <= n + 1 { print $2 }' "$d/replay.csv" > "$d/ref.u"
    compare "$d/ref.u" "$d/m4.u" "float against the host's float build"
  fi
done
