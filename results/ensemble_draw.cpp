// Random words and draws of the ensemble distributions (results/ensemble.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "results/ensemble.hpp"

namespace smctune {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// splitmix64 of z (core/math.hpp): the increment, then the finaliser.
std::uint64_t Mix(std::uint64_t z) { return SplitMixFinalise(z + kSplitMixGamma); }

/// floor(h * n / 2^64): the high word of the 128-bit product, from 32-bit halves.
std::uint64_t ScaleWord(std::uint64_t h, std::uint64_t n) {
  const std::uint64_t hl = h & 0xffffffffULL, hh = h >> 32, nl = n & 0xffffffffULL, nh = n >> 32;
  const std::uint64_t p0 = hl * nl, p1 = hl * nh, p2 = hh * nl, p3 = hh * nh;
  const std::uint64_t mid = (p0 >> 32) + (p1 & 0xffffffffULL) + (p2 & 0xffffffffULL);
  return p3 + (p1 >> 32) + (p2 >> 32) + (mid >> 32);
}

double TruncatedNormal(const Distribution& d, double u) {
  double a = (d.low - d.mean) / d.sd, b = (d.high - d.mean) / d.sd, sign = 1.0;
  if (a >= -b) {  // work in the lower tail, where Phi is precise
    std::swap(a, b);
    a = -a;
    b = -b;
    sign = -1.0;
  }
  const double pa = StandardNormalCdf(a), pb = StandardNormalCdf(b);
  const double z = StandardNormalQuantile(pa + u * (pb - pa));
  return std::clamp(d.mean + sign * d.sd * z, d.low, d.high);  // rounding only
}

}  // namespace

std::string Fnv1a64Hex(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(PathStream(text)));
  return hex;
}

std::string EnsembleContentHash(const Json& contents) { return Fnv1a64Hex(contents.dump()); }

std::uint64_t PathStream(const std::string& path) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char ch : path) {
    h ^= ch;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t EnsembleWord(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return Mix(Mix(Mix(seed) ^ index) ^ stream);
}

double WordToUniform(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * 0x1p-53; }

Json DrawValue(const Distribution& d, std::uint64_t h) {
  const double u = WordToUniform(h);
  switch (d.kind) {
    case DistKind::kUniform:
      return std::clamp(d.low + (d.high - d.low) * u, d.low, d.high);
    case DistKind::kLogUniform: {
      const double ll = std::log(d.low), lh = std::log(d.high);
      return std::clamp(std::exp(ll + (lh - ll) * u), d.low, d.high);
    }
    case DistKind::kNormal:
      if (std::isinf(d.low) && std::isinf(d.high)) return d.mean + d.sd * StandardNormalQuantile(u);
      return TruncatedNormal(d, u);
    case DistKind::kInteger: {
      const std::uint64_t n = static_cast<std::uint64_t>(d.ihigh - d.ilow) + 1;
      return d.ilow + static_cast<std::int64_t>(ScaleWord(h, n));
    }
    case DistKind::kChoice:
      return d.values[ScaleWord(h, d.values.size())];
    case DistKind::kSeed:
      return h;
  }
  return nullptr;
}

double StandardNormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

double StandardNormalQuantile(double p) {
  if (!(p > 0.0 && p < 1.0)) return p == 0.0 ? -kInf : p == 1.0 ? kInf : std::nan("");
  // P. J. Acklam's rational approximation (relative error 1.15e-9), then one Halley step.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  };
  double x;
  if (p < kLow) {
    x = tail(std::sqrt(-2.0 * std::log(p)));
  } else if (p <= 1.0 - kLow) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    x = -tail(std::sqrt(-2.0 * std::log1p(-p)));
  }
  // Halley step on Phi(x) - p; in the upper half through the complement for precision.
  const double e = x <= 0.0 ? StandardNormalCdf(x) - p : (1.0 - p) - StandardNormalCdf(-x);
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

}  // namespace smctune
