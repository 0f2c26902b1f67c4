#pragma once
// The discrete-time realisation of the controller (ControllerConfig::realisation = kDiscrete;
// docs/export.md). It is the realisation a microcontroller runs and the one `smctune export`
// writes in C: at t_k the controller reads only the sampled data
//
//   x1m_k, x2m_k   the measurement (the sensor's output; the true state without a sensor)
//   v_k            the reference sample
//
// computes u_k from its internal state z_k (RBF weights W, V; observer x2_hat, d_hat;
// differentiator z0..z3, I) by the one control law (core/controller.hpp), exactly as the
// continuous realisation does, and then advances z_k to z_{k+1} by ONE classical RK4 step of
// length Ts of the parts' own derivatives (core/sim_parts.hpp) with every input held at its t_k
// value:
//
//   z' = F(z; x1m_k, x2m_k, u_k, v_k, G(e_k) s_k)
//   k1 = F(z_k), k2 = F(z_k + Ts/2 k1), k3 = F(z_k + Ts/2 k2), k4 = F(z_k + Ts k3)
//   z_{k+1} = z_k + Ts/6 (k1 + 2 (k2 + k3) + k4)
//
// The parts see the held measurement at every stage (the design model's f, b and the RBF basis
// h(x) at x_m,k), so z_{k+1} is a function of z_k and the sampled data only: the same numbers on
// a target that never sees the plant between samples. With inputs held, W and V have constant
// derivatives (RK4 is exact for them: W_{k+1} = W_k + Ts r1 G_k s_k h(x_m,k)); the observer and
// the differentiator are integrated by RK4 proper, so their linearised poles must satisfy
// |lambda Ts| <= 2.785 for the discrete controller itself to be stable (objectives/checks.cpp
// applies the stiffness check with h = Ts). The plant is integrated by the run's integrator as
// in the continuous realisation, with the held applied input, while the controller block's
// derivatives are zero.
//
// Why one RK4 step with held inputs: it is explicit, needs nothing but the sample, costs four
// evaluations of the parts' existing derivatives (no second formula of the law), and at the
// paper's Ts it is within the continuous realisation's own integrator tolerance for the
// observer and the differentiator (docs/export.md measures the difference on Table 3 and the
// shipped ensemble). An exact discretisation would need the nonlinear tanh and sigmoid terms'
// flows, which have no closed form.

#include <cstddef>
#include <vector>

#include "core/law_parts.hpp"
#include "core/sensor.hpp"
#include "core/sim_parts.hpp"

namespace smctune::sim {

/// Work vectors of the discrete advance, sized on first use.
struct DiscreteScratch {
  std::vector<double> k1, k2, k3, k4, yt;
};

/// The derivative F of the controller block y[2..n) with every input held (see above); the
/// plant's entries dy[0], dy[1] are zero. Loop is the simulator's closed loop (plants, model,
/// obs, filter and hold members).
template <class Loop>
void HeldControllerDerivative(Loop& loop, const Stage& st, const double* y, double* dy) {
  dy[0] = 0.0;
  dy[1] = 0.0;
  loop.model.Derivative(loop.plants, loop.hold, st, y, dy);
  loop.obs.Derivative(loop.plants, loop.model, loop.hold, st, y, dy);
  loop.filter.Derivative(loop.hold, y, dy);
}

/// Advances the controller block of y (entries 2 .. y.size()) from t_k = t to t_k + ts by the one
/// RK4 step above, with the measurement xm of t_k and loop.hold (u_k, v_k, G_k s_k) held; the
/// plant's entries y[0], y[1] are left as they are.
template <class Loop>
void AdvanceControllerDiscrete(Loop& loop, const Measurement& xm, double t, double ts,
                               std::vector<double>& y, DiscreteScratch& w) {
  const std::size_t n = y.size();
  if (n == 2) return;  // no controller state (exact model, no observer, sampled filter)
  if (w.yt.size() != n) w.k1 = w.k2 = w.k3 = w.k4 = w.yt = std::vector<double>(n, 0.0);
  // The stage: the measurement as both the state and the seen state, and the design plant's
  // terms there (the parts read the true terms only where the design plant is the true plant).
  Stage st;
  st.t = t;
  st.x1 = st.x1s = xm.x1;
  st.x2 = st.x2s = xm.x2;
  st.pt = loop.plants.Design(xm.x1, xm.x2, t);
  // law::Rk4Step on the block [2, n): the stage pointers it passes are offset by 2, the parts
  // index the whole state vector.
  law::Rk4Step([&](int, const double* ys,
                   double* dy) { HeldControllerDerivative(loop, st, ys - 2, dy - 2); },
               n - 2, ts, y.data() + 2, w.k1.data() + 2, w.k2.data() + 2, w.k3.data() + 2,
               w.k4.data() + 2, w.yt.data() + 2);
}

/// Zeroes the controller block's derivatives dy[2..n) (the plant's integration in the discrete
/// realisation, where the block advances separately).
inline void HoldControllerBlock(double* dy, std::size_t n) {
  for (std::size_t i = 2; i < n; ++i) dy[i] = 0.0;
}

}  // namespace smctune::sim
