#include "core/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <type_traits>

#include "core/discrete_realisation.hpp"
#include "core/limits.hpp"
#include "core/math.hpp"
#include "core/sim_parts.hpp"

namespace smctune {

std::string ToString(Outcome o) {
  switch (o) {
    case Outcome::kOk:
      return "ok";
    case Outcome::kDiverged:
      return "diverged";
    case Outcome::kFellOver:
      return "fell_over";
    case Outcome::kNonFinite:
      return "non_finite";
    case Outcome::kBHatFloor:
      return "b_hat_floor";
    case Outcome::kStepSizeFailure:
      return "step_size_failure";
    case Outcome::kSaturated:
      return "saturated";
    case Outcome::kLeftValidRegion:
      return "left_valid_region";
  }
  return "?";
}

bool SimOptions::IsValid(std::string* error) const {
  if (!integrator.IsValid(error)) return false;
  if (!CheckPositive(error, "fall_angle", fall_angle) ||
      !CheckPositive(error, "max_rate", max_rate) || !CheckPositive(error, "max_input", max_input))
    return false;
  if (jacobian_probe_every < 0)
    return Fail(error, "jacobian_probe_every", jacobian_probe_every, "jacobian_probe_every >= 0");
  return true;
}

namespace {

using sim::Held;
using sim::PlantPair;
using sim::Stage;

// Right-hand side of the augmented closed loop over one control period: the plant, then each
// part's block (Held values fixed at the instant).
template <class P, class Model, class Obs, class Filter>
struct ClosedLoop {
  PlantPair<P> plants;
  const Disturbance& dist;
  sim::DisturbanceClock clock;
  Model model;
  Obs obs;
  Filter filter;
  Held hold;
  // Sensor error of the last instant (measured - true), held over the period: controller-side
  // parts see x + err at every stage.
  bool sensed = false;
  double err1 = 0.0, err2 = 0.0;
  // Discrete realisation (core/discrete_realisation.hpp): the controller block is held here and
  // advanced once per period from the sampled data.
  bool discrete = false;

  // flatten: the whole stage (plant, sin/cos, parts) is one straight-line body; noinline keeps
  // the RK4 loop small. Measured: without these GCC 12 leaves SinCosSmall as a call and the
  // loop runs ~15% slower.
  [[gnu::flatten, gnu::noinline]] void operator()(double t, const double* y, double* dy) {
    Stage st;
    st.t = t;
    st.x1 = y[0];
    st.x2 = y[1];
    st.pt = plants.True(st.x1, st.x2, t);
    double d_state;
    if constexpr (PlantPair<P>::kSharesSin)
      d_state = dist.StatePartFromSin(plants.Sin(st.x1));  // one sincos for plant and d
    else
      d_state = dist.StatePart(st.x1);
    dy[0] = st.x2;
    dy[1] = st.pt.f + st.pt.b * hold.u_plant + d_state + clock.TimePart(t);
    if (dist.program) dy[1] += dist.ExpressionPart(t, st.x1, st.x2);
    if (discrete)
      return sim::HoldControllerBlock(dy, 2 + model.Size() + obs.Size() + filter.Size());
    st.x1s = sensed ? st.x1 + err1 : st.x1;
    st.x2s = sensed ? st.x2 + err2 : st.x2;
    model.Derivative(plants, hold, st, y, dy);
    obs.Derivative(plants, model, hold, st, y, dy);
    filter.Derivative(hold, y, dy);
  }
};

// Part construction: each part takes the run's law data and its block start.
template <class M>
M MakeModel(const sim::LawData& law, std::size_t off) {
  if constexpr (std::is_same_v<M, sim::RbfModel>)
    return M(law, off);
  else
    return M{};
}
template <class O>
O MakeObserver(const sim::LawData& law, const Scenario& sc, std::size_t off) {
  if constexpr (std::is_same_v<O, sim::TanhObserver>)
    return O(law, off, sc.x0[1]);
  else
    return O{};
}
template <class F>
F MakeFilter(const sim::LawData& law, const ControllerConfig& c, const Scenario& sc,
             std::size_t off) {
  if constexpr (std::is_same_v<F, sim::AtdFilter>)
    return F(law, off);
  else
    return F(c.reference_filter, sc.sample_time);
}

// What the controller computed at one instant.
struct Instant {
  Measurement xm;  // what the controller measured
  RefSample ref;
  double v = 0.0;
  sim::RefTriple xd;
  ControlInputs in;
  ControlOutput co;
  bool floor_active = false;
  bool saturated = false;
  double u_plant = 0.0;  // applied to the plant over the period (after the actuator)
};

// One closed-loop run for one combination of plant type and parts.
template <class P, class Model, class Obs, class Filter>
class Runner {
 public:
  using Loop = ClosedLoop<P, Model, Obs, Filter>;
  Runner(const P& plant, const P& design, const ControllerConfig& c, const Scenario& sc,
         const SimOptions& opt)
      : c_(c),
        sc_(sc),
        opt_(opt),
        law_(c),
        rhs_(MakeLoop(plant, design, law_, c, sc, opt)),
        y_(2 + rhs_.model.Size() + rhs_.obs.Size() + rhs_.filter.Size(), 0.0),
        integ_(opt.integrator, y_.size()),
        noise_(sc.noise_seed),
        sensor_(sc.sensor),
        actuator_(sc.actuator, sc.sample_time) {
    rhs_.sensed = sc.sensor.Active();
    rhs_.discrete = c.realisation == Realisation::kDiscrete;
    y_[0] = sc.x0[0];
    y_[1] = sc.x0[1];
    rhs_.model.Init(y_.data());
    rhs_.obs.Init(y_.data());
    rhs_.filter.Init(y_.data());
  }

  SimResult Run(SampleSink* sink) {
    const long steps = sc_.Steps();
    for (long k = 0; k < steps; ++k) {
      const double t = static_cast<double>(k) * sc_.sample_time;
      const double t_next = static_cast<double>(k + 1) * sc_.sample_time;
      rhs_.clock.BeginPeriod(t, t_next);
      Instant& in = it_;  // reused: every field is written at every instant
      Control(k, t, in);
      in.u_plant = actuator_.Apply(in.co.u);
      if (sink) Emit(k, t, in, sink);
      res_.control_steps = k + 1;
      if (!CheckInstant(t, in)) break;
      rhs_.hold.u = in.co.u;
      rhs_.hold.u_plant = in.u_plant;
      rhs_.hold.v = in.v;
      rhs_.err1 = in.xm.x1 - y_[0];
      rhs_.err2 = in.xm.x2 - y_[1];
      rhs_.hold.gs = in.co.g * in.co.s;
      if (opt_.jacobian_probe_every > 0 && k % opt_.jacobian_probe_every == 0) Probe(t);
      if (rhs_.discrete) sim::AdvanceControllerDiscrete(rhs_, in.xm, t, sc_.sample_time, y_, disc_);
      if (!Advance(t, t_next)) break;
      res_.t_end = t_next;
    }
    res_.integrator = integ_.stats();
    return res_;
  }

  std::size_t StateSize() const { return y_.size(); }

 private:
  static Loop MakeLoop(const P& plant, const P& design, const sim::LawData& law,
                       const ControllerConfig& c, const Scenario& sc, const SimOptions& opt) {
    Model model = MakeModel<Model>(law, 2);
    const std::size_t obs_at = 2 + model.Size();
    Obs obs = MakeObserver<Obs>(law, sc, obs_at);
    Filter filter = MakeFilter<Filter>(law, c, sc, obs_at + obs.Size());
    return Loop{PlantPair<P>(plant, design),
                sc.disturbance,
                sim::DisturbanceClock(sc.disturbance, sc.sample_time, opt.integrator),
                std::move(model),
                std::move(obs),
                std::move(filter),
                Held{}};
  }

  void Control(long k, double t, Instant& it) {
    it.ref = sc_.reference.Eval(t);
    it.v = it.ref.r + (sc_.noise_eta > 0.0 ? sc_.noise_eta * noise_.Next() : 0.0);
    it.xd = rhs_.filter.AtInstant(k, it.ref, it.v, y_.data());
    it.xm = rhs_.sensed ? sensor_.Measure(k, y_[0], y_[1]) : Measurement{y_[0], y_[1]};
    const double x1 = it.xm.x1, x2 = it.xm.x2;
    it.in.e1 = x1 - it.xd.xd;
    it.in.e2 = x2 - it.xd.xd_dot;
    it.in.xd_ddot = it.xd.xd_ddot;
    const sim::ModelEstimate est = rhs_.model.AtInstant(rhs_.plants, y_.data(), x1, x2, t);
    it.in.f_hat = est.f_hat;
    it.in.b_hat = est.b_hat;
    it.floor_active = est.floor_active;
    it.in.d_hat = rhs_.obs.DHat(y_.data());
    const law::ControlOut<double> co =
        law::Control(law_.structure, law_.g(),
                     law::ControlIn<double>{it.in.e1, it.in.e2, it.in.xd_ddot, it.in.f_hat,
                                            it.in.b_hat, it.in.d_hat});
    it.co = {law::Saturate(co.u, sc_.actuator.u_limit, &it.saturated), co.s, co.g};
  }

  // The true disturbance at t_k (with the exact model on the built-in plant, sin x1 is already
  // in the cache from the model evaluation at the sampled state).
  double DisturbanceAt(double t, double x1, double x2) {
    const Disturbance& d = sc_.disturbance;
    double v;
    if constexpr (PlantPair<P>::kSharesSin && std::is_same_v<Model, sim::ExactModel>)
      v = d.StatePartFromSin(rhs_.plants.Sin(x1)) + rhs_.clock.TimePart(t);
    else
      v = d.StatePart(x1) + rhs_.clock.TimePart(t);
    return d.program ? v + d.ExpressionPart(t, x1, x2) : v;
  }

  void Emit(long k, double t, const Instant& it, SampleSink* sink) {
    smp_.k = k;
    smp_.t = t;
    smp_.x1 = y_[0];
    smp_.x2 = y_[1];
    smp_.x1_meas = it.xm.x1;
    smp_.x2_meas = it.xm.x2;
    smp_.r = it.ref.r;
    smp_.r_dot = it.ref.r_dot;
    smp_.v = it.v;
    smp_.xd = it.xd.xd;
    smp_.xd_dot = it.xd.xd_dot;
    smp_.xd_ddot = it.xd.xd_ddot;
    smp_.e1 = it.in.e1;
    smp_.e2 = it.in.e2;
    smp_.u = it.u_plant;
    smp_.u_cmd = it.co.u;
    smp_.s = it.co.s;
    smp_.d = DisturbanceAt(t, y_[0], y_[1]);
    smp_.d_hat = it.in.d_hat;
    smp_.f_hat = it.in.f_hat;
    smp_.b_hat = it.in.b_hat;
    smp_.b_floor_active = it.floor_active;
    smp_.saturated = it.saturated;
    sink->OnSample(smp_);
  }

  void Stop(Outcome o, double t, const std::string& why) { sim::Stop(&res_, o, t, why); }

  bool CheckInstant(double t, const Instant& it) {
    return sim::CheckInstant(it.floor_active, it.saturated, it.co.u, c_.rbf.b_floor,
                             sc_.actuator.u_limit, opt_, t, &res_);
  }

  void Probe(double t) {
    const double rad = sim::JacobianRadius(
        [this](double tt, const double* y, double* dy) { rhs_(tt, y, dy); }, t, y_);
    ++res_.jacobian_probes;
    if (rad > res_.max_jacobian_radius) {
      res_.max_jacobian_radius = rad;
      res_.max_jacobian_radius_t = t;
    }
  }

  // Integrates over the period and checks the state; false stops the run.
  bool Advance(double t, double t_next) {
    const AdvanceStatus st = integ_.Advance(rhs_, t, t_next, y_.data());
    if (st != AdvanceStatus::kOk) {
      Stop(Outcome::kStepSizeFailure, t,
           st == AdvanceStatus::kStepTooSmall ? "dopri5 step fell below h_min"
                                              : "dopri5 exceeded max_steps in one period");
      return false;
    }
    const Plant* region = nullptr;  // the built-in pendulum: its fall angle
    if constexpr (!std::is_same_v<P, InvertedPendulum>) region = &rhs_.plants.true_plant();
    return sim::CheckPeriodEnd(sim::AllFinite(y_), y_[0], y_[1], region, opt_, t_next, &res_);
  }

  const ControllerConfig& c_;
  const Scenario& sc_;
  const SimOptions& opt_;
  sim::LawData law_;  // before rhs_, whose parts refer to it
  Loop rhs_;
  std::vector<double> y_;
  Integrator integ_;
  NoiseSource noise_;
  Sensor sensor_;
  Actuator actuator_;
  SimResult res_;
  Instant it_;
  Sample smp_;
  sim::DiscreteScratch disc_;
};

// Composition: the parts are compile-time choices (8 combinations per plant type), so every
// stage call inlines and no branch on the configuration runs inside the RHS.
template <class P, class Model, class Obs>
SimResult RunWithFilter(const P& plant, const P& design, const ControllerConfig& c,
                        const Scenario& sc, const SimOptions& opt, SampleSink* sink) {
  if (c.reference_filter == ReferenceFilter::kAtd)
    return Runner<P, Model, Obs, sim::AtdFilter>(plant, design, c, sc, opt).Run(sink);
  return Runner<P, Model, Obs, sim::SampledFilter>(plant, design, c, sc, opt).Run(sink);
}

template <class P, class Model>
SimResult RunWithObserver(const P& plant, const P& design, const ControllerConfig& c,
                          const Scenario& sc, const SimOptions& opt, SampleSink* sink) {
  if (c.use_observer)
    return RunWithFilter<P, Model, sim::TanhObserver>(plant, design, c, sc, opt, sink);
  return RunWithFilter<P, Model, sim::NoObserver>(plant, design, c, sc, opt, sink);
}

template <class P>
SimResult RunParts(const P& plant, const P& design, const ControllerConfig& c, const Scenario& sc,
                   const SimOptions& opt, SampleSink* sink) {
  std::string err;
  if (!c.IsValid(&err) || !sc.IsValid(&err) || !opt.IsValid(&err) ||
      !CheckRunSize(sc.duration, sc.sample_time, opt.integrator, false, &err))
    throw InputError(err);
  if (c.model == ModelKind::kRbf)
    return RunWithObserver<P, sim::RbfModel>(plant, design, c, sc, opt, sink);
  return RunWithObserver<P, sim::ExactModel>(plant, design, c, sc, opt, sink);
}

}  // namespace

std::size_t AugmentedStateSize(const ControllerConfig& c) {
  std::size_t n = 2;
  const sim::LawData law(c);
  if (c.model == ModelKind::kRbf) n += sim::RbfModel(law, 2).Size();
  if (c.use_observer) n += sim::TanhObserver(law, 0, 0.0).Size();
  if (c.reference_filter == ReferenceFilter::kAtd) n += sim::AtdFilter(law, 0).Size();
  return n;
}

SimResult Simulate(const Plant& plant, const Plant& design, const ControllerConfig& c,
                   const Scenario& sc, const SimOptions& opt, SampleSink* sink) {
  // Built-in plants take a devirtualised, inlined path; any other Plant works through the
  // interface.
  const auto* ip = dynamic_cast<const InvertedPendulum*>(&plant);
  const auto* id = dynamic_cast<const InvertedPendulum*>(&design);
  if (ip && id) return RunParts(*ip, *id, c, sc, opt, sink);
  return RunParts(plant, design, c, sc, opt, sink);
}

SimResult Simulate(const Plant& plant, const ControllerConfig& c, const Scenario& sc,
                   const SimOptions& opt, SampleSink* sink) {
  return Simulate(plant, plant, c, sc, opt, sink);
}

SimResult Simulate(const ControllerConfig& controller, const Scenario& scenario,
                   const SimOptions& options, SampleSink* sink) {
  const auto plant = scenario.MakePlant();
  if (!scenario.design_model) return Simulate(*plant, *plant, controller, scenario, options, sink);
  const auto design = scenario.MakeDesignPlant();
  return Simulate(*plant, *design, controller, scenario, options, sink);
}

}  // namespace smctune
