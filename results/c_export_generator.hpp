#pragma once
// Internal to the C export (results/c_export*.cpp): the generator of the exported files. The
// state layout, the header, the constants and the assembly of the source are in c_export.cpp;
// the law's functions (the design model, the RBF basis, the held derivative with its RK4
// advance and the step) in c_export_law.cpp.

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/controller.hpp"
#include "core/scenario.hpp"
#include "results/c_export.hpp"
#include "results/c_export_text.hpp"
#include "results/c_expression.hpp"

namespace smctune::c_export {

// Offsets of the controller's ODE states in NAME_state.z (the simulator's block order).
struct Layout {
  std::size_t m = 0;         // RBF nodes (0: exact model)
  std::size_t w = 0, v = 0;  // W, V
  std::size_t obs = 0;       // x2_hat, d_hat
  std::size_t atd = 0;       // z0..z3, I
  std::size_t n = 0;         // total
  bool rbf = false, observer = false, atd_on = false, estimated = false;
};

inline std::string Idx(std::size_t base, std::size_t off) { return std::to_string(base + off); }

class Generator {
 public:
  Generator(const ControllerConfig& c, const Scenario& sc, const CExportOptions& o);

  CExportFiles Files();

 private:
  std::string L(double v) const { return lit_(v); }

  std::string Provenance() const;
  std::string Header() const;
  std::string Source() const;
  std::string Readme() const;
  std::string Constants() const;
  std::string DesignFunction() const;
  std::string RbfFunctions() const;
  std::string Derivative() const;
  std::string Step() const;
  void TranslateDesign();

  const ControllerConfig& c_;
  const Scenario& sc_;
  const CExportOptions& o_;
  Layout l_;
  Dialect d_;
  std::string (*lit_)(double) = nullptr;
  bool needs_design_ = false;
  // The design model as C: an expression plant's f and b, the parameters they read.
  CExpression f_, b_;
  std::vector<std::pair<std::string, double>> plant_params_;
};

}  // namespace smctune::c_export
