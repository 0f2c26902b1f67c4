#include "objectives/sensitivity_math.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/math.hpp"

namespace smctune {

std::string ToString(LocalKind k) {
  return k == LocalKind::kElasticity ? "elasticity" : "semi_elasticity";
}
std::string ToString(Stencil s) {
  switch (s) {
    case Stencil::kCentral:
      return "central";
    case Stencil::kForward:
      return "forward";
    case Stencil::kBackward:
      return "backward";
  }
  return "central";
}
std::string ToString(LocalOutcome o) {
  switch (o) {
    case LocalOutcome::kOk:
      return "ok";
    case LocalOutcome::kFailed:
      return "failed";
    case LocalOutcome::kNonPositive:
      return "non_positive";
  }
  return "ok";
}

double LocalAxis::At(double dz) const {
  return kind() == LocalKind::kElasticity ? value * std::exp(dz) : value + dz * range;
}

std::vector<double> LocalDesign::Offsets(Stencil s, double h) {
  switch (s) {
    case Stencil::kCentral:
      return {-h, h, -h / 2, h / 2};
    case Stencil::kForward:
      return {h / 2, h, 2 * h};
    case Stencil::kBackward:
      return {-h / 2, -h, -2 * h};
  }
  return {};
}

LocalDesign MakeLocalDesign(std::vector<LocalAxis> axes, double step) {
  if (!(step > 0.0 && step <= 0.5))
    throw InputError("local step = " + FormatValue(step) + " violates 0 < step <= 0.5");
  LocalDesign d;
  d.step = step;
  d.points.push_back({});  // the base
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const LocalAxis& ax = axes[a];
    if (!std::isfinite(ax.value))
      throw InputError("parameter " + ax.name + " = " + FormatValue(ax.value) + " is not finite");
    if (!(ax.range > 0.0) || !std::isfinite(ax.range))
      throw InputError("range of " + ax.name + " = " + FormatValue(ax.range) +
                       " violates range > 0");
    auto fits = [&](Stencil s) {
      for (double dz : LocalDesign::Offsets(s, step))
        if (ax.admissible && !ax.admissible(ax.At(dz))) return false;
      return true;
    };
    Stencil s = Stencil::kCentral;
    if (!fits(s)) s = Stencil::kForward;
    if (!fits(s)) s = Stencil::kBackward;
    if (!fits(s))
      throw InputError("parameter " + ax.name + " = " + FormatValue(ax.value) +
                       ": no stencil of step " + FormatValue(step) + " stays in its domain");
    d.stencils.push_back(s);
    std::vector<std::size_t> idx;
    for (double dz : LocalDesign::Offsets(s, step)) {
      idx.push_back(d.points.size());
      d.points.push_back({a, dz, ax.At(dz)});
    }
    d.point_of.push_back(idx);
  }
  d.axes = std::move(axes);
  return d;
}

std::vector<double> LocalPointValues(const LocalDesign& design, std::size_t i) {
  std::vector<double> v;
  for (const LocalAxis& a : design.axes) v.push_back(a.value);
  if (i > 0) v[design.points[i].axis] = design.points[i].theta;
  return v;
}

namespace {

// S(h) and S(h/2) from g at the stencil's offsets (in LocalDesign::Offsets order), g0 = g(0).
void Slopes(Stencil s, double h, double g0, const std::vector<double>& g, LocalEntry* e) {
  switch (s) {
    case Stencil::kCentral:  // -h, +h, -h/2, +h/2
      e->s_h = (g[1] - g[0]) / (2 * h);
      e->s_h2 = (g[3] - g[2]) / h;
      break;
    case Stencil::kForward:  // h/2, h, 2h
      e->s_h = (-3 * g0 + 4 * g[1] - g[2]) / (2 * h);
      e->s_h2 = (-3 * g0 + 4 * g[0] - g[1]) / h;
      break;
    case Stencil::kBackward:  // -h/2, -h, -2h
      e->s_h = (3 * g0 - 4 * g[1] + g[2]) / (2 * h);
      e->s_h2 = (3 * g0 - 4 * g[0] + g[1]) / h;
      break;
  }
  e->error = std::abs(e->s_h - e->s_h2);
}

}  // namespace

LocalResult AssembleLocal(const LocalDesign& design, const std::vector<PointValue>& values) {
  if (values.size() != design.points.size())
    throw InputError("local design has " + std::to_string(design.points.size()) + " points, got " +
                     std::to_string(values.size()) + " values");
  const PointValue& base = values[0];
  if (!base.ok) throw InputError("the base point fails: " + base.failure);
  LocalResult r;
  r.base = base.outputs;
  const std::size_t n_out = base.outputs.size();
  for (std::size_t a = 0; a < design.axes.size(); ++a) {
    std::vector<LocalEntry> row(n_out);
    for (std::size_t o = 0; o < n_out; ++o) {
      LocalEntry& e = row[o];
      if (!(base.outputs[o] > 0.0)) {
        e.outcome = LocalOutcome::kNonPositive;
        e.failure = "base value " + FormatValue(base.outputs[o]) + " <= 0";
        continue;
      }
      std::vector<double> g;
      for (std::size_t i : design.point_of[a]) {
        const PointValue& v = values[i];
        if (!v.ok) {
          e.outcome = LocalOutcome::kFailed;
          e.failure = v.failure + " at " + design.axes[a].name + " = " +
                      FormatValue(design.points[i].theta);
          break;
        }
        if (!(v.outputs[o] > 0.0)) {
          e.outcome = LocalOutcome::kNonPositive;
          e.failure = "value " + FormatValue(v.outputs[o]) + " <= 0 at " + design.axes[a].name +
                      " = " + FormatValue(design.points[i].theta);
          break;
        }
        g.push_back(std::log(v.outputs[o]));
      }
      if (e.outcome == LocalOutcome::kOk)
        Slopes(design.stencils[a], design.step, std::log(base.outputs[o]), g, &e);
    }
    r.entries.push_back(std::move(row));
  }
  return r;
}

bool MorrisOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (trajectories < 2 || trajectories > 1000)
    return fail("morris trajectories = " + std::to_string(trajectories) +
                " violates 2 <= trajectories <= 1000");
  if (levels < 2 || levels > 100 || levels % 2 != 0)
    return fail("morris levels = " + std::to_string(levels) +
                " violates 2 <= levels <= 100, levels even");
  return true;
}

namespace {

// The splitmix64 stream of the seed (core/math.hpp): the whole draw is a function of it.
class SplitMix {
 public:
  explicit SplitMix(std::uint64_t seed) : g_(seed) {}
  std::uint64_t Next() { return g_.Next(); }
  /// Uniform in {0, ..., n-1}: the top 53 bits as a fraction, times n (bias < n 2^-53).
  std::size_t Below(std::size_t n) {
    const double f = UnitFraction(Next());
    return std::min(n - 1, static_cast<std::size_t>(f * static_cast<double>(n)));
  }

 private:
  SplitMix64 g_;
};

}  // namespace

MorrisDesign MakeMorrisDesign(std::size_t dim, const MorrisOptions& options) {
  std::string err;
  if (!options.IsValid(&err)) throw InputError(err);
  if (dim == 0) throw InputError("morris design needs at least one parameter");
  MorrisDesign d;
  d.dim = dim;
  d.options = options;
  const int p = options.levels;
  const double delta = options.delta();
  // Base levels l / (p - 1) with l / (p - 1) + delta <= 1: l in 0 .. p/2 - 1.
  const std::size_t base_levels = static_cast<std::size_t>(p / 2);
  SplitMix rng(options.seed);
  for (int t = 0; t < options.trajectories; ++t) {
    std::vector<double> x(dim);
    std::vector<int> dir(dim);
    for (std::size_t i = 0; i < dim; ++i) {
      const double lo = static_cast<double>(rng.Below(base_levels)) / (p - 1);
      dir[i] = rng.Below(2) == 0 ? 1 : -1;
      x[i] = dir[i] > 0 ? lo : lo + delta;
    }
    std::vector<std::size_t> order(dim);
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t i = dim; i > 1; --i) std::swap(order[i - 1], order[rng.Below(i)]);
    d.points.push_back(x);
    for (std::size_t j = 0; j < dim; ++j) {
      const std::size_t i = order[j];
      x[i] += dir[i] * delta;
      x[i] = std::clamp(x[i], 0.0, 1.0);  // rounding only: lo + delta <= 1 by construction
      d.points.push_back(x);
    }
    d.order.push_back(order);
    d.direction.push_back(dir);
  }
  return d;
}

MorrisResult AssembleMorris(const MorrisDesign& design, std::size_t outputs,
                            const std::vector<PointValue>& values) {
  if (values.size() != design.points.size())
    throw InputError("morris design has " + std::to_string(design.points.size()) + " points, got " +
                     std::to_string(values.size()) + " values");
  const std::size_t k = design.dim;
  MorrisResult r;
  for (const PointValue& v : values)
    if (!v.ok) {
      ++r.failed_points;
      const auto it = std::find(r.failures.begin(), r.failures.end(), v.failure);
      if (it == r.failures.end()) {
        r.failures.push_back(v.failure);
        r.failure_counts.push_back(1);
      } else {
        ++r.failure_counts[static_cast<std::size_t>(it - r.failures.begin())];
      }
    }
  // effects[i][o]: the elementary effects of coordinate i on output o.
  std::vector<std::vector<std::vector<double>>> ee(k, std::vector<std::vector<double>>(outputs));
  const double delta = design.options.delta();
  for (std::size_t t = 0; t < design.order.size(); ++t)
    for (std::size_t j = 0; j < k; ++j) {
      const PointValue& a = values[t * (k + 1) + j];
      const PointValue& b = values[t * (k + 1) + j + 1];
      if (!a.ok || !b.ok) continue;
      const std::size_t i = design.order[t][j];
      const double step = design.direction[t][i] * delta;
      for (std::size_t o = 0; o < outputs; ++o)
        ee[i][o].push_back((b.outputs[o] - a.outputs[o]) / step);
    }
  for (std::size_t i = 0; i < k; ++i) {
    std::vector<MorrisEntry> row(outputs);
    for (std::size_t o = 0; o < outputs; ++o) {
      const std::vector<double>& e = ee[i][o];
      MorrisEntry& m = row[o];
      m.effects = static_cast<long>(e.size());
      if (e.empty()) continue;
      const double n = static_cast<double>(e.size());
      for (double x : e) {
        m.mu += x / n;
        m.mu_star += std::abs(x) / n;
      }
      if (e.size() >= 2) {
        double ss = 0.0;
        for (double x : e) ss += (x - m.mu) * (x - m.mu);
        m.sigma = std::sqrt(ss / (n - 1));
      }
    }
    r.entries.push_back(std::move(row));
  }
  return r;
}

LocalResult ComputeLocal(const LocalDesign& design,
                         const std::function<PointValue(const std::vector<double>&)>& f) {
  std::vector<PointValue> v;
  for (std::size_t i = 0; i < design.points.size(); ++i)
    v.push_back(f(LocalPointValues(design, i)));
  return AssembleLocal(design, v);
}

MorrisResult ComputeMorris(const MorrisDesign& design, std::size_t outputs,
                           const std::function<PointValue(const std::vector<double>&)>& f) {
  std::vector<PointValue> v;
  for (const auto& u : design.points) v.push_back(f(u));
  return AssembleMorris(design, outputs, v);
}

}  // namespace smctune
