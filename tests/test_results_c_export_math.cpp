// The exported controller's math (results/c_export_math.cpp) against the law's
// (core/law_math.hpp): the C text of exp, log, tanh and sin/cos, compiled by the system C
// compiler under the export's warning contract and loaded with dlopen, gives the law's bits at
// every point of a sweep over each function's whole domain: the ranges the replays reach and
// those they do not (exp's two-factor and subnormal results, log of subnormals, both tanh
// thresholds, sin/cos next to pi/4 and pi/2, NaN and infinities).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/law_math.hpp"
#include "results/c_export_text.hpp"
#include "temp_dir.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

// The math of a double export with non-static entry points, as a shared object.
class CMath {
 public:
  CMath() {
    c_export::Dialect d;
    d.prefix = "t";
    const std::string src =
        "#include <math.h>\n" + c_export::NoContraction() + c_export::BitsHelper(d) +
        c_export::ExpHelper(d) + c_export::LogHelper(d) + c_export::TanhHelper(d) +
        c_export::SinCosHelper(d, false, false) +
        "double t_exp(double x);\ndouble t_exp(double x) { return smc_exp(x); }\n"
        "double t_log(double x);\ndouble t_log(double x) { return smc_log(x); }\n"
        "double t_tanh(double x);\ndouble t_tanh(double x) { return smc_tanh(x); }\n"
        "void t_sincos(double x, double *s, double *c);\n"
        "void t_sincos(double x, double *s, double *c) { smc_sincos(x, s, c); }\n";
    std::ofstream(dir_ / "m.c") << c_export::Subst(src, d);
    const std::string so = (dir_ / "libm_t.so").string();
    const std::string cmd = "cd " + dir_.string() +
                            " && cc -std=c99 -Wall -Wextra -Werror -pedantic -O2 -fPIC -shared "
                            "m.c -lm -o " +
                            so + " 2> cc.txt";
    compiled_ = std::system(cmd.c_str()) == 0;
    if (compiled_) handle_ = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle_) {
      exp = reinterpret_cast<double (*)(double)>(dlsym(handle_, "t_exp"));
      log = reinterpret_cast<double (*)(double)>(dlsym(handle_, "t_log"));
      tanh = reinterpret_cast<double (*)(double)>(dlsym(handle_, "t_tanh"));
      sincos = reinterpret_cast<void (*)(double, double*, double*)>(dlsym(handle_, "t_sincos"));
    }
  }
  ~CMath() {
    if (handle_) dlclose(handle_);
  }
  bool ok() const { return handle_ && exp && log && tanh && sincos; }
  std::string Diagnostics() const {
    std::ifstream in(dir_ / "cc.txt");
    return std::string(std::istreambuf_iterator<char>(in), {}) + (handle_ ? "" : dlerror());
  }

  double (*exp)(double) = nullptr;
  double (*log)(double) = nullptr;
  double (*tanh)(double) = nullptr;
  void (*sincos)(double, double*, double*) = nullptr;

 private:
  test_util::TempDir tmp_{"smctune_cmath_"};
  const fs::path dir_ = tmp_.path();
  bool compiled_ = false;
  void* handle_ = nullptr;
};

// Equal bits, or both NaN (the law does not fix a NaN's payload).
bool Same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Points: n uniform in each [lo, hi], each listed value and its two neighbours.
std::vector<double> Sweep(const std::vector<std::pair<double, double>>& ranges, int n,
                          const std::vector<double>& values) {
  std::mt19937_64 rng(21);
  std::vector<double> x;
  for (const auto& [lo, hi] : ranges) {
    std::uniform_real_distribution<double> u(lo, hi);
    for (int i = 0; i < n; ++i) x.push_back(u(rng));
  }
  for (double v : values) {
    x.push_back(v);
    x.push_back(std::nextafter(v, -kInf));
    x.push_back(std::nextafter(v, kInf));
  }
  return x;
}

// Counts the points where f_c and f_law differ; reports the first.
template <class Fc, class Flaw>
long Mismatches(const char* what, const std::vector<double>& xs, Fc f_c, Flaw f_law) {
  long bad = 0;
  for (double x : xs) {
    const double c = f_c(x), l = f_law(x);
    if (Same(c, l)) continue;
    if (bad++ == 0)
      ADD_FAILURE() << what << "(" << std::hexfloat << x << ") = " << c << " in C, " << l
                    << " in the law";
  }
  return bad;
}

TEST(CExportMath, TheCKernelsComputeTheLawsBitsOverTheirWholeDomain) {
  const CMath m;
  ASSERT_TRUE(m.ok()) << m.Diagnostics();
  // Every positive double's bit pattern equally likely: all exponents, subnormals included.
  std::mt19937_64 rng(23);
  std::vector<double> any_positive;
  while (any_positive.size() < 20000) {
    const std::uint64_t b = rng() & 0x7fffffffffffffffULL;
    if ((b >> 52) != 0x7ff) any_positive.push_back(std::bit_cast<double>(b));  // not inf, NaN
  }

  const std::vector<double> exp_x =
      Sweep({{-760.0, 720.0}, {-1.0, 1.0}, {-746.0, -700.0}, {700.0, 710.0}}, 20000,
            {0.0, -0.0, 708.0, -708.0, 709.78, 710.0, -745.1, -745.2, -746.0, kInf, -kInf, kNan});
  EXPECT_EQ(Mismatches("exp", exp_x, m.exp, [](double x) { return law::Exp(x); }), 0);
  std::vector<double> exp_tiny;  // |x| from 1e-300 to 1e3, both signs
  for (double x : any_positive)
    if (x > 1e-300 && x < 1e3) exp_tiny.insert(exp_tiny.end(), {x, -x});
  EXPECT_EQ(Mismatches("exp", exp_tiny, m.exp, [](double x) { return law::Exp(x); }), 0);

  std::vector<double> log_x =
      Sweep({{0.5, 2.0}, {1.3, 1.5}, {0.0, 0x1p-1022}}, 20000,
            {0.0, -0.0, -1.0, 1.0, 0x1.6a09cp0, 0x1.6147ap0, 0x1.6b852p0, 0x1p-1022, 0x1p-1074,
             std::numeric_limits<double>::max(), kInf, -kInf, kNan});
  log_x.insert(log_x.end(), any_positive.begin(), any_positive.end());
  EXPECT_EQ(Mismatches("log", log_x, m.log, [](double x) { return law::Log(x); }), 0);

  const std::vector<double> tanh_x =
      Sweep({{-25.0, 25.0}, {-0.6, 0.6}, {-0.03, 0.03}, {-1e-4, 1e-4}}, 20000,
            {0.0, -0.0, 0.02, -0.02, 0.55, -0.55, 20.0, 400.0, -400.0, kInf, -kInf, kNan});
  EXPECT_EQ(Mismatches("tanh", tanh_x, m.tanh, [](double x) { return law::Tanh(x); }), 0);

  const double pio2 = 1.57079632679489655800e+00, pio4 = 7.85398163397448278999e-01;
  const std::vector<double> sc_x =
      Sweep({{-1.7, 1.7}, {-1e-7, 1e-7}, {-2.0, 2.0}}, 20000,
            {0.0, -0.0, 0x1p-26, -0x1p-26, pio4, -pio4, pio2, -pio2, 3.0, kInf, kNan});
  auto c_sin = [&](double x) {
    double s, c;
    m.sincos(x, &s, &c);
    return s;
  };
  auto c_cos = [&](double x) {
    double s, c;
    m.sincos(x, &s, &c);
    return c;
  };
  auto law_sin = [](double x) {
    double s, c;
    law::SinCosSmall(x, &s, &c);
    return s;
  };
  auto law_cos = [](double x) {
    double s, c;
    law::SinCosSmall(x, &s, &c);
    return c;
  };
  EXPECT_EQ(Mismatches("sin", sc_x, c_sin, law_sin), 0);
  EXPECT_EQ(Mismatches("cos", sc_x, c_cos, law_cos), 0);
}

}  // namespace
}  // namespace smctune
