// The set-up of a lane group (batch_setup.hpp) and the check of which runs may share one.
#include "core/batch_setup.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <variant>

#include "core/math.hpp"
#include "core/parameter_table.hpp"

namespace smctune {

namespace batch_detail {

using lanes::kMaxLanes;

const PlantSpec& SpecOf(const Scenario& sc, bool design) {
  return design ? sc.DesignModelSpec() : sc.plant;
}
std::shared_ptr<const ExpressionPlant> Compiled(const Scenario& sc, bool design) {
  return SharedExpressionPlant(std::get<ExpressionPlantSpec>(SpecOf(sc, design)),
                               design ? "scenario.design_model" : "scenario.plant");
}

namespace {

void SetPendulum(const InvertedPendulum::Params& p, int i, double* g, double* mp, double* l,
                 double* inv_m) {
  g[i] = p.g;
  mp[i] = p.mp;
  l[i] = p.l;
  inv_m[i] = 1.0 / (p.mc + p.mp);  // as InvertedPendulum's constructor
}

// The shared instructions of program p0 and each lane's constants (program_of(run)).
template <class ProgramOf>
void SetProgram(std::span<const LaneRun> runs, const ExpressionProgram& p0, ProgramOf program_of,
                std::vector<double>* consts, lanes::ExprSetup* e) {
  const std::size_t slots = p0.consts.size();
  consts->assign(slots * kMaxLanes, 0.0);
  for (std::size_t i = 0; i < static_cast<std::size_t>(kMaxLanes); ++i) {
    const LaneRun& r = runs[i < runs.size() ? i : 0];  // padding: lane 0
    const ExpressionProgram& p = program_of(r);
    for (std::size_t j = 0; j < slots; ++j) (*consts)[j * kMaxLanes + i] = p.consts[j];
  }
  e->code = p0.code.data();
  e->size = static_cast<int>(p0.code.size());
  e->depth = p0.depth;
  e->slots = static_cast<int>(slots);
  e->consts = consts->data();
  e->sincos_x2 = p0.sincos_var[1];
}
}  // namespace

// Lane i of the setup from run r (RBF node arrays into nodes, [j * kMaxLanes + i]).
void SetLane(lanes::GroupSetup& s, int i, const LaneRun& r, std::vector<double>& nodes) {
  const ControllerConfig& c = r.controller;
  const Scenario& sc = r.scenario;
  s.sensed[i] = sc.sensor.Active();
  s.x0_1[i] = sc.x0[0];
  s.x0_2[i] = sc.x0[1];
  if (const auto* p = Pendulum(sc.plant)) SetPendulum(*p, i, s.g, s.mp, s.l, s.inv_m);
  if (const auto* p = Pendulum(sc.DesignModelSpec()))
    SetPendulum(*p, i, s.dg, s.dmp, s.dl, s.dinv_m);
  s.dist_gain[i] = sc.disturbance.state_gain;
  s.dist_offset[i] = sc.disturbance.offset;
  const Disturbance& d = sc.disturbance;  // sim::DisturbanceClock's constructor
  s.amp[i] = d.amplitude;
  s.omega[i] = d.omega;
  s.rot_c[i] = std::cos(0.5 * d.omega * sc.sample_time);
  s.rot_s[i] = std::sin(0.5 * d.omega * sc.sample_time);
  s.u_limit[i] = sc.actuator.u_limit;
  for (std::size_t row = 0; row < kNumGains; ++row) s.gains[row][i] = kParameterTable[row].Get(c);
  const RbfParams& rb = c.rbf;
  const std::size_t m = static_cast<std::size_t>(s.structure.nodes);
  for (std::size_t j = 0; j < m; ++j) {
    nodes[(0 * m + j) * kMaxLanes + i] = rb.centres[j][0];
    nodes[(1 * m + j) * kMaxLanes + i] = rb.centres[j][1];
    nodes[(2 * m + j) * kMaxLanes + i] = rb.widths[j];
  }
}

void SetExpression(std::span<const LaneRun> runs, bool design, ExprLanes* keep,
                   lanes::ExprSetup* e) {
  if (!std::holds_alternative<ExpressionPlantSpec>(SpecOf(runs[0].scenario, design))) return;
  keep->first = Compiled(runs[0].scenario, design);
  SetProgram(
      runs, keep->first->terms_program(),
      [&](const LaneRun& r) -> const ExpressionProgram& {
        // SharedExpressionPlant's cache keeps the plant alive while the group runs
        keep->all.push_back(Compiled(r.scenario, design));
        return keep->all.back()->terms_program();
      },
      &keep->consts, e);
}
// The disturbance's expression part (one text per group: LaneStructureError).
void SetDisturbanceExpression(std::span<const LaneRun> runs, std::vector<double>* consts,
                              lanes::ExprSetup* e) {
  const auto& p0 = runs[0].scenario.disturbance.program;
  if (!p0) return;
  SetProgram(
      runs, *p0,
      [](const LaneRun& r) -> const ExpressionProgram& { return *r.scenario.disturbance.program; },
      consts, e);
}

}  // namespace batch_detail

using batch_detail::Compiled;
using batch_detail::SpecOf;

std::string LaneStructureError(const LaneRun& first, const LaneRun& r, const SimOptions& opt) {
  if (opt.integrator.kind != IntegratorKind::kRk4)
    return "options.integrator.kind: lane-batched runs integrate with rk4 only";
  if (opt.jacobian_probe_every != 0)
    return "options.jacobian_probe_every: lane-batched runs have no Jacobian probe (must be 0)";
  const Scenario &a = first.scenario, &b = r.scenario;
  for (bool design : {false, true}) {
    const std::string field = design ? "scenario.design_model" : "scenario.plant";
    const PlantSpec &pa = SpecOf(a, design), &pb = SpecOf(b, design);
    if (pa.index() != pb.index()) return field + ": the plant type differs from runs[0]";
    if (!std::holds_alternative<ExpressionPlantSpec>(pb)) continue;
    try {  // the same instructions, constants per lane
      if (!Compiled(a, design)->terms_program().SameShape(Compiled(b, design)->terms_program()))
        return field +
               ": the compiled f and b differ from runs[0]'s (lanes share one program: the same "
               "expressions, folded alike)";
    } catch (const InputError& e) {
      return e.what();
    }
  }
  if (a.disturbance.expression != b.disturbance.expression)
    return "scenario.disturbance.expression: differs from runs[0]'s (lanes share one program)";
  const ControllerConfig &ca = first.controller, &cb = r.controller;
  if (cb.realisation != Realisation::kContinuous)
    return "realisation: lane-batched runs simulate the continuous realisation only";
  if (ca.surface.kind != cb.surface.kind) return "surface: the kind differs from runs[0]";
  if (ca.reaching.kind != cb.reaching.kind) return "reaching_law: the kind differs from runs[0]";
  if (ca.model != cb.model) return "structure.model differs from runs[0]";
  if (ca.model == ModelKind::kRbf && ca.rbf.nodes() != cb.rbf.nodes())
    return "rbf.centres: the node count differs from runs[0]";
  if (ca.use_observer != cb.use_observer) return "structure.observer differs from runs[0]";
  if (ca.use_observer && ca.observer.model != cb.observer.model)
    return "observer.model differs from runs[0]";
  if (ca.reference_filter != cb.reference_filter) return "reference_filter differs from runs[0]";
  if (a.sample_time != b.sample_time) return "scenario.sample_time differs from runs[0]";
  if (a.duration != b.duration) return "scenario.duration differs from runs[0]";
  return {};
}

}  // namespace smctune
