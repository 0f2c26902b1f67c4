// The figures of merit of a Pareto front (tuner/pareto.hpp): dominance, the non-dominated set,
// pagmo's hypervolume and the knee.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <pagmo/utils/hypervolume.hpp>

#include "tuner/pareto.hpp"

namespace smctune {

bool Dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool strictly = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (!(a[k] <= b[k])) return false;
    strictly = strictly || a[k] < b[k];
  }
  return strictly;
}

std::vector<std::size_t> NonDominated(const std::vector<std::vector<double>>& f) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < f.size(); ++i) {
    bool keep = true;
    for (std::size_t j = 0; j < f.size() && keep; ++j)
      keep = !(Dominates(f[j], f[i]) || (j < i && f[j] == f[i]));
    if (keep) out.push_back(i);
  }
  return out;
}

double Hypervolume(const std::vector<std::vector<double>>& f, const std::vector<double>& reference,
                   long* used) {
  std::vector<pagmo::vector_double> inside;
  for (const auto& p : f) {
    bool in = p.size() == reference.size();
    for (std::size_t k = 0; k < p.size() && in; ++k) in = p[k] < reference[k];
    if (in) inside.push_back(p);
  }
  if (used) *used = static_cast<long>(inside.size());
  if (inside.empty()) return 0.0;
  const pagmo::hypervolume hv(inside, true);
  return hv.compute(reference);
}

namespace {

constexpr double kAsfWeight = 1e-6;  // weight of the other axes in an extreme point's ASF

// The point nearest the ideal point z in objectives scaled by their range (zero ranges left out).
KneeResult IdealDistanceKnee(const std::vector<std::vector<double>>& f,
                             const std::vector<double>& z) {
  const std::size_t K = z.size();
  std::vector<double> range(K, 0.0);
  for (const auto& p : f)
    for (std::size_t k = 0; k < K; ++k) range[k] = std::max(range[k], p[k] - z[k]);
  KneeResult r;
  r.method = "ideal-distance";
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < f.size(); ++i) {
    double s = 0.0;
    for (std::size_t k = 0; k < K; ++k)
      if (range[k] > 0.0) s += std::pow((f[i][k] - z[k]) / range[k], 2);
    if (std::sqrt(s) < best) {
      best = std::sqrt(s);
      r.index = i;
    }
  }
  r.distance = best;
  return r;
}

}  // namespace

KneeResult FindKnee(const std::vector<std::vector<double>>& f) {
  KneeResult r;
  if (f.empty()) {
    r.method = "none";
    return r;
  }
  if (f.size() == 1) {
    r.index = 0;
    r.method = "single";
    return r;
  }
  const std::size_t K = f[0].size(), N = f.size();
  std::vector<double> z = f[0];
  for (const auto& p : f)
    for (std::size_t k = 0; k < K; ++k) z[k] = std::min(z[k], p[k]);
  // Extreme point of axis k: the minimum of the achievement scalarising function
  // max_j (f_j - z_j) / w_j, w_k = 1, w_j = 1e-6 otherwise (ties: the lowest index).
  std::vector<std::size_t> ext(K, 0);
  for (std::size_t k = 0; k < K; ++k) {
    auto asf = [&](std::size_t i) {
      double a = 0.0;
      for (std::size_t j = 0; j < K; ++j)
        a = std::max(a, (f[i][j] - z[j]) / (j == k ? 1.0 : kAsfWeight));
      return a;
    };
    for (std::size_t i = 1; i < N; ++i)
      if (asf(i) < asf(ext[k])) ext[k] = i;
  }
  std::vector<std::size_t> distinct = ext;
  std::sort(distinct.begin(), distinct.end());
  if (std::unique(distinct.begin(), distinct.end()) != distinct.end())
    return IdealDistanceKnee(f, z);
  // Normal of the hyperplane through the extremes: null vector of the edges e_j - e_0.
  Eigen::MatrixXd edges(static_cast<Eigen::Index>(K - 1), static_cast<Eigen::Index>(K));
  for (std::size_t j = 1; j < K; ++j)
    for (std::size_t k = 0; k < K; ++k)
      edges(static_cast<Eigen::Index>(j - 1), static_cast<Eigen::Index>(k)) =
          f[ext[j]][k] - f[ext[0]][k];
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(edges, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  if (!(sv(sv.size() - 1) > 1e-12 * sv(0))) return IdealDistanceKnee(f, z);
  Eigen::VectorXd n = svd.matrixV().col(static_cast<Eigen::Index>(K - 1));
  auto signed_distance = [&](const std::vector<double>& p) {
    double d = 0.0;
    for (std::size_t k = 0; k < K; ++k)
      d += n(static_cast<Eigen::Index>(k)) * (p[k] - f[ext[0]][k]);
    return d;
  };
  const double side = signed_distance(z);
  if (!(std::abs(side) > 1e-12)) return IdealDistanceKnee(f, z);
  if (side < 0.0) n = -n;
  r.method = "hyperplane";
  r.distance = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < N; ++i) {
    const double d = signed_distance(f[i]);
    if (d > r.distance) {
      r.distance = d;
      r.index = i;
    }
  }
  return r;
}

}  // namespace smctune
