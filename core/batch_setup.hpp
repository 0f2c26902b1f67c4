#pragma once
// Internal to the lane-batched simulator (core/batch_simulator.cpp): a group's lanes::GroupSetup
// from its runs. Every gain comes from the parameter table by row; expression plants, design
// models and disturbance expressions share runs[0]'s instructions, with each lane's constants.

#include <memory>
#include <span>
#include <variant>
#include <vector>

#include "core/batch_kernel.hpp"
#include "core/batch_simulator.hpp"
#include "core/plant_expression.hpp"

namespace smctune::batch_detail {

inline const InvertedPendulum::Params* Pendulum(const PlantSpec& spec) {
  return std::get_if<InvertedPendulum::Params>(&spec);
}

/// Lane i of the setup from run r (RBF node arrays into nodes, [j * kMaxLanes + i]).
void SetLane(lanes::GroupSetup& s, int i, const LaneRun& r, std::vector<double>& nodes);

// An expression plant or design model of a group (ExprSetup): the program of runs[0], whose
// instructions every run shares (LaneStructureError), and each lane's constants.
struct ExprLanes {
  std::shared_ptr<const ExpressionPlant> first;             // keeps the instructions alive
  std::vector<std::shared_ptr<const ExpressionPlant>> all;  // every lane's, while it is read
  std::vector<double> consts;
};

/// The group's expression plant (design false) or design model (true), if it has one, into e;
/// keep holds what e points to while the group runs.
void SetExpression(std::span<const LaneRun> runs, bool design, ExprLanes* keep,
                   lanes::ExprSetup* e);
/// The disturbance's expression part of the group, if any, into e (its constants in consts).
void SetDisturbanceExpression(std::span<const LaneRun> runs, std::vector<double>* consts,
                              lanes::ExprSetup* e);
/// The scenario's plant (design false) or design model as a spec, and compiled.
const PlantSpec& SpecOf(const Scenario& sc, bool design);
std::shared_ptr<const ExpressionPlant> Compiled(const Scenario& sc, bool design);

}  // namespace smctune::batch_detail
