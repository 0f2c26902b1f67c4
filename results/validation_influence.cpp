// Which uncertain parameter drives a set's advantage over the paper's gains, and the gain-set
// hash validation.json records (results/validation.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/math.hpp"
#include "results/ensemble.hpp"
#include "results/validation.hpp"

namespace smctune {
namespace {

/// Ranks 1..n of v, ties given the average of the ranks they span.
std::vector<double> AverageRanks(std::span<const double> v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = 0.5 * static_cast<double>(i + j) + 1.0;  // mean of ranks i+1 .. j+1
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = r;
    i = j + 1;
  }
  return rank;
}

}  // namespace

std::string GainSetHash(const ControllerConfig& c) {
  return Fnv1a64Hex(GainSetToJson(c).dump());  // results/ensemble.hpp: the one implementation
}

std::optional<double> SpearmanRho(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw InputError("SpearmanRho: " + std::to_string(x.size()) + " x values but " +
                     std::to_string(y.size()) + " y values");
  const std::size_t n = x.size();
  if (n < 3) return std::nullopt;
  const std::vector<double> rx = AverageRanks(x), ry = AverageRanks(y);
  const double mean = 0.5 * static_cast<double>(n + 1);  // mean of any average ranks
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  if (sxx == 0.0 || syy == 0.0) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

std::vector<std::size_t> PairedSamples(const ValidationData& d, std::size_t s) {
  std::vector<std::size_t> out;
  const int p = d.sets.at(s).paper_index;
  if (p < 0) return out;
  for (std::size_t k = 0; k < d.runs.size(); ++k) {
    const ValidationRun& a = d.runs[k][s];
    const ValidationRun& b = d.runs[k][static_cast<std::size_t>(p)];
    if (a.outcome == Outcome::kOk && b.outcome == Outcome::kOk && a.metrics[MetricId::kIae] > 0.0 &&
        b.metrics[MetricId::kIae] > 0.0)
      out.push_back(k);
  }
  return out;
}

double ParameterInfluence::Influence() const {
  double m = -1.0;
  if (spearman) m = std::abs(*spearman);
  if (spearman_abs) m = std::max(m, std::abs(*spearman_abs));
  return m;
}

bool ParameterInfluence::AbsIsLarger() const {
  return spearman_abs && (!spearman || std::abs(*spearman_abs) > std::abs(*spearman));
}

SetInfluence InfluenceOf(const ValidationData& d, std::size_t s) {
  SetInfluence inf;
  const std::vector<std::size_t> pairs = PairedSamples(d, s);
  inf.n = static_cast<long>(pairs.size());
  if (d.drawn.empty() || d.sets.at(s).paper_index < 0) return inf;
  const std::size_t p = static_cast<std::size_t>(d.sets[s].paper_index);
  std::vector<double> y;
  for (std::size_t k : pairs)
    y.push_back(
        std::log(d.runs[k][s].metrics[MetricId::kIae] / d.runs[k][p].metrics[MetricId::kIae]));
  for (const auto& item : d.drawn.front().items()) {
    ParameterInfluence pi;
    pi.path = item.key();
    std::vector<double> x, ax;
    bool numeric = true, negative = false, positive = false;
    for (std::size_t k : pairs) {
      const Json& v = d.drawn[k][pi.path];
      numeric = numeric && v.is_number();
      if (!numeric) break;
      x.push_back(v.get<double>());
      ax.push_back(std::abs(x.back()));
      negative = negative || x.back() < 0.0;
      positive = positive || x.back() > 0.0;
    }
    if (numeric) pi.spearman = SpearmanRho(x, y);
    if (numeric && negative && positive) pi.spearman_abs = SpearmanRho(ax, y);
    inf.parameters.push_back(std::move(pi));
  }
  for (std::size_t i = 0; i < inf.parameters.size(); ++i) {
    const double m = inf.parameters[i].Influence();
    if (m < 0.0) continue;
    if (!inf.most_influential || m > inf.parameters[*inf.most_influential].Influence())
      inf.most_influential = i;
  }
  return inf;
}

}  // namespace smctune
