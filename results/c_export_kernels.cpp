// Fixed text of the exported C controller (results/c_export.hpp): the small helpers, the
// surface, the reaching law, the replay program and the README (the math is in
// c_export_math.cpp). Each C function restates the law function it names (core/law_parts.hpp)
// operation for operation; the replay tests fail when the two drift apart.
#include "results/c_export_text.hpp"

namespace smctune::c_export {

std::string Subst(std::string text, const Dialect& d) {
  auto replace = [&](const std::string& from, const std::string& to) {
    for (std::size_t at = 0; (at = text.find(from, at)) != std::string::npos; at += to.size())
      text.replace(at, from.size(), to);
  };
  replace("@R", d.real);
  replace("@f", d.suffix);
  replace("@P", d.prefix);
  return text;
}

// The law rounds every product and sum (core/law_math.hpp: no multiply-add is fused at any
// width); a contracted a * b + c rounds once, so -std=gnu99 (GCC's -ffp-contract=fast) or
// clang's default would give other bits on a target with FMA. clang's -ffp-contract=fast
// overrides the pragma (docs/export.md says so).
std::string NoContraction() {
  return "/* The law rounds every product and sum: no multiply-add is fused. */\n"
         "#if defined(__clang__)\n#pragma STDC FP_CONTRACT OFF\n"
         "#elif defined(__GNUC__)\n#pragma GCC optimize(\"fp-contract=off\")\n#endif\n";
}

std::string SignHelper() {
  return "static @R smc_sign(@R v) { return (@R)((v > 0) - (v < 0)); }\n";
}

std::string MinMaxHelper(bool max) {
  return max ? "static @R smc_max2(@R a, @R b) { return (a < b) ? b : a; }\n"
             : "static @R smc_min2(@R a, @R b) { return (b < a) ? b : a; }\n";
}

// core/law_parts.hpp Surface.
std::string SurfaceFunction(bool ntsm) {
  std::string out =
      R"(/* Sliding surface s, G = ds/de2 and N (docs/spec.md section 3; core/law_parts.hpp Surface). */
static void smc_surface(@R e1, @R e2, @R *s, @R *g, @R *n) {
  const @R a2 = fabs@f(e2);
  @R pow_qp = 0, pow_qp_m1 = 0, pow_2mqp = 0, sg2;
  if (a2 > 0) {
    pow_qp = smc_exp(gains_q_over_p * smc_log(a2));
    pow_qp_m1 = pow_qp / a2;
    pow_2mqp = a2 * a2 / pow_qp;
  }
  sg2 = smc_sign(e2);
)";
  if (ntsm)
    return out + R"(  {
    const @R ib = (@R)1 / gains_beta;
    *s = e1 + ib * sg2 * pow_qp;
    *g = ib * gains_q_over_p * pow_qp_m1;
    *n = gains_beta / gains_q_over_p * sg2 * pow_2mqp;
  }
}
)";
  return out + R"(  {
    const @R a1 = fabs@f(e1);
    const @R pow_g = a1 > 0 ? smc_exp(gains_gamma * smc_log(a1)) : 0;
    const @R pow_gm1 = a1 > 0 ? pow_g / a1 : 0;
    *s = e1 + gains_alpha1 * smc_sign(e1) * pow_g + gains_alpha2 * sg2 * pow_qp;
    *g = gains_alpha2 * gains_q_over_p * pow_qp_m1;
    *n = sg2 * pow_2mqp / (gains_alpha2 * gains_q_over_p) *
         ((@R)1 + gains_alpha1 * gains_gamma * pow_gm1);
  }
}
)";
}

// core/law_parts.hpp Reaching.
std::string ReachingFunction(bool exponential) {
  if (exponential)
    return R"(/* Exponential reaching term w s + rho sgn(s) (docs/spec.md section 4). */
static @R smc_reaching(@R s) { return gains_w * s + gains_rho * smc_sign(s); }
)";
  return R"(/* Second-power reaching term k3 sig^c2(s) + k4 sig^c3(s) (docs/spec.md section 4). */
static @R smc_reaching(@R s) {
  const @R a = fabs@f(s);
  @R l;
  if (a == 0) return 0;
  l = smc_log(a);
  return copysign@f(gains_k3 * smc_exp(gains_c2 * l) + gains_k4 * smc_exp(gains_c3 * l), s);
}
)";
}

std::string ReplayProgram(bool with_derivatives) {
  std::string call = with_derivatives
                         ? "@P_step_ref(&s, (@R)v[0], (@R)v[1], (@R)v[2], (@R)v[3], (@R)v[4])"
                         : "@P_step(&s, (@R)v[0], (@R)v[1], (@R)v[2])";
  std::string cols = with_derivatives ? R"("x1_meas", "x2_meas", "v", "xd_dot", "xd_ddot")"
                                      : R"("x1_meas", "x2_meas", "v")";
  return std::string(
             R"(/* Replays a `smctune simulate --out DIR` trajectory.csv through the exported controller:
 * reads the controller's inputs of every control instant and prints "t,u" per line, u being
 * the controller's command (compare with the file's u_cmd column).
 *   cc -std=c99 -O2 replay.c @P.c -lm -o replay && ./replay DIR/trajectory.csv
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "@P.h"

#define NCOLS )") +
         (with_derivatives ? "5" : "3") + R"(

int main(int argc, char **argv) {
  static const char *const want[NCOLS] = {)" +
         cols + R"(};
  int at[NCOLS], i, ncol = 0;
  char line[8192];
  FILE *in;
  @P_state s;
  if (argc != 2) {
    fprintf(stderr, "usage: %s trajectory.csv\n", argv[0]);
    return 2;
  }
  in = fopen(argv[1], "r");
  if (!in || !fgets(line, sizeof line, in)) {
    fprintf(stderr, "replay: cannot read %s\n", argv[1]);
    return 2;
  }
  for (i = 0; i < NCOLS; ++i) at[i] = -1;
  {
    char *tok = strtok(line, ",\r\n");
    for (; tok; tok = strtok(NULL, ",\r\n"), ++ncol)
      for (i = 0; i < NCOLS; ++i)
        if (strcmp(tok, want[i]) == 0) at[i] = ncol;
  }
  for (i = 0; i < NCOLS; ++i)
    if (at[i] < 0) {
      fprintf(stderr, "replay: %s has no column %s (written by an older smctune?)\n", argv[1],
              want[i]);
      return 2;
    }
  @P_init(&s);
  printf("t,u\n");
  while (fgets(line, sizeof line, in)) {
    double v[NCOLS];
    const char *t = line; /* the first field, t */
    char *p = line;
    int col = 0;
    while (p) {
      char *next = strchr(p, ',');
      if (next) *next++ = '\0';
      for (i = 0; i < NCOLS; ++i)
        if (col == at[i]) v[i] = strtod(p, NULL);
      p = next;
      ++col;
    }
    printf("%s,%.17g\n", t, (double))" +
         call + R"();
  }
  fclose(in);
  return 0;
}
)";
}

std::string Readme(const std::string& controller, bool with_derivatives, bool u_limit,
                   bool rate_limit, long delay, const std::string& tuned_on,
                   const std::string& gains, const std::string& scenario) {
  std::string r =
      "# @P: the discrete-time " + controller + " controller\n\n" +
      "Exported by `smctune export` from the gain set `" + gains + "` (tuned on the " + tuned_on +
      " realisation) on the scenario `" + scenario + "`. The code is the " +
      "discrete realisation of smctune's control law (the project's docs/export.md): " +
      "at each sample it reads the measurement and the reference sample, computes u_k, " +
      "and advances every internal state by one RK4 step of Ts with those values held.\n\n";
  r += R"(## Calling it

```c
#include "@P.h"

@P_state s;
@P_init(&s);                      /* once, before the first sample */
for (;;) {                        /* every @P_SAMPLE_TIME seconds */
  @R u = @P_step(&s, x1, x2, r);  /* measured angle, rate, reference sample */
  apply(u);
}
```

`@P.h` and `@P.c` are C99 without heap, I/O or global variables; they need only `<math.h>`
(`cc -std=c99 -Wall -Wextra -Werror -pedantic -c @P.c`, link with `-lm`). The state is the
caller's `@P_state`: one per controller instance.
)";
  if (with_derivatives)
    r += "\nThe gain set's reference filter is `none`: the controller uses the reference's own "
         "derivatives, given to `@P_step_ref(&s, x1, x2, r, r_dot, r_ddot)`; `@P_step` passes "
         "0, 0 (a set point).\n";
  r += "\n## Limits and delay\n\n";
  r += u_limit ? "`@P_step` clips u to `@P_U_LIMIT`, as the simulated controller did.\n"
               : "The scenario has no input limit, and `@P_step` applies none.\n";
  if (rate_limit || delay > 0)
    r += "The scenario's actuator also has " +
         std::string(rate_limit ? "a rate limit (`@P_RATE_LIMIT`)" : "") +
         (rate_limit && delay > 0 ? " and " : "") +
         (delay > 0 ? "a delay of " + std::to_string(delay) + " period(s) (`@P_DELAY_PERIODS`)"
                    : "") +
         ". They belong to the actuator: the controller was simulated without knowing them (its "
         "observer and adaptation use its own command u_k), and the code neither applies nor "
         "compensates them.\n";
  r += R"(
## Replaying a simulation

`replay.c` feeds the inputs recorded in a `trajectory.csv` through the controller and prints
`t,u` per line, to compare with the file's `u_cmd` column:

```sh
smctune simulate --gains GAINS.json --scenario SCENARIO --realisation discrete --out run
cc -std=c99 -O2 replay.c @P.c -lm -o replay && ./replay run/trajectory.csv
```

In double precision the code performs the simulator's operations in its order, with its own
exp, log, tanh and sin/cos: on an IEEE-754 host the replay reproduces `u_cmd` to the last bit
(smctune's test suite requires 1e-12). Its pragmas keep gcc and clang from fusing a multiply
and an add; do not build it with `-ffast-math` or clang's `-ffp-contract=fast`, which round
differently. A float export (`--real float`) uses the `<math.h>` float functions.
)";
  return r;
}

}  // namespace smctune::c_export
