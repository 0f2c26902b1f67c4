// Fixed text of the exported C controller (results/c_export.hpp): the math helpers, the
// surface, the reaching law and the replay program. Each C function restates the C++ it
// mirrors operation for operation; the replay test fails when the two drift apart.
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

std::string SignHelper() {
  return "static @R smc_sign(@R v) { return (@R)((v > 0) - (v < 0)); }\n";
}

std::string MinMaxHelper(bool max) {
  return max ? "static @R smc_max2(@R a, @R b) { return (a < b) ? b : a; }\n"
             : "static @R smc_min2(@R a, @R b) { return (b < a) ? b : a; }\n";
}

// core/math.hpp FastTanh and SinCosSmall (fdlibm / musl kernels); float uses <math.h>.
std::string TanhHelper(const Dialect& d) {
  if (d.is_float) return "static float smc_tanh(float x) { return tanhf(x); }\n";
  return R"(/* tanh through one exp (core/math.hpp FastTanh): the Taylor series below 0.02. */
static double smc_tanh(double x) {
  const double a = fabs(x);
  if (a < 0.02) {
    const double x2 = x * x;
    return x * (1.0 - x2 * (1.0 / 3.0 - x2 * (2.0 / 15.0 - x2 * (17.0 / 315.0))));
  }
  return copysign(1.0 - 2.0 / (exp(2.0 * a) + 1.0), x);
}
)";
}

std::string SinCosHelper(const Dialect& d, bool sin, bool cos) {
  if (d.is_float) {
    std::string out;
    if (sin) out += "static float smc_sin(float x) { return sinf(x); }\n";
    if (cos) out += "static float smc_cos(float x) { return cosf(x); }\n";
    return out;
  }
  std::string out =
      R"(/* sin and cos for |x| < pi/2 with the fdlibm / musl kernels (core/math.hpp SinCosSmall). */
static double smc_ksin(double x, double y, int tail) {
  const double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
               S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
               S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, w = z * z;
  const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const double v = z * x;
  if (!tail) return x + v * (S1 + z * r);
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
static double smc_kcos(double x, double y) {
  const double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
               C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
               C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z;
  const double ww = 1.0 - hz;
  return ww + (((1.0 - ww) - hz) + (z * r - x * y));
}
static void smc_sincos(double x, double *s, double *c) {
  const double pio4 = 7.85398163397448278999e-01;
  const double pio2_hi = 1.57079632679489655800e+00, pio2_lo = 6.12323399573676603587e-17;
  const double a = fabs(x);
  double hi, r, y;
  if (a < 0x1p-26) {
    *s = x;
    *c = 1.0;
    return;
  }
  if (a <= pio4) {
    *s = smc_ksin(x, 0.0, 0);
    *c = smc_kcos(x, 0.0);
    return;
  }
  if (!(a < pio2_hi)) {
    *s = sin(x);
    *c = cos(x);
    return;
  }
  hi = pio2_hi - a;
  r = hi + pio2_lo;
  y = (hi - r) + pio2_lo;
  *s = copysign(smc_kcos(r, y), x);
  *c = smc_ksin(r, y, 1);
}
)";
  if (sin)
    out += "static double smc_sin(double x) { double s, c; smc_sincos(x, &s, &c); return s; }\n";
  if (cos)
    out += "static double smc_cos(double x) { double s, c; smc_sincos(x, &s, &c); return c; }\n";
  return out;
}

// core/surface.cpp EvalSurface with with_n = true.
std::string SurfaceFunction(bool ntsm) {
  std::string out =
      R"(/* Sliding surface s, G = ds/de2 and N (docs/spec.md section 3; core/surface.cpp). */
static void smc_surface(@R e1, @R e2, @R *s, @R *g, @R *n) {
  const @R a2 = fabs@f(e2);
  @R pow_qp = 0, pow_qp_m1 = 0, pow_2mqp = 0, sg2;
  if (a2 > 0) {
    const @R l = log@f(a2);
    pow_qp = exp@f(gains_q_over_p * l);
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
    const @R pow_g = a1 > 0 ? exp@f(gains_gamma * log@f(a1)) : 0;
    const @R pow_gm1 = a1 > 0 ? pow_g / a1 : 0;
    *s = e1 + gains_alpha1 * smc_sign(e1) * pow_g + gains_alpha2 * sg2 * pow_qp;
    *g = gains_alpha2 * gains_q_over_p * pow_qp_m1;
    *n = sg2 * pow_2mqp / (gains_alpha2 * gains_q_over_p) *
         ((@R)1 + gains_alpha1 * gains_gamma * pow_gm1);
  }
}
)";
}

// core/reaching_law.cpp ReachingTerm.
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
  l = log@f(a);
  return copysign@f(gains_k3 * exp@f(gains_c2 * l) + gains_k4 * exp@f(gains_c3 * l), s);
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
tanh and sin/cos kernels: the replay reproduces `u_cmd` to about 1e-15 relative (smctune's test
suite requires 1e-12). A float export (`--real float`) uses the `<math.h>` float functions.
)";
  return r;
}

}  // namespace smctune::c_export
