#pragma once
// `smctune export`: a gain set and a scenario written as a self-contained C99 controller, the
// discrete realisation of core/discrete_realisation.hpp (docs/export.md).
//
//   NAME.h   NAME_state (every internal state), NAME_init, NAME_step, NAME_SAMPLE_TIME and the
//            scenario's input limit, rate limit and delay as macros
//   NAME.c   the gains as named static const values, the law; no heap, no I/O, no globals,
//            only <math.h>; clean under -std=c99 -Wall -Wextra -Werror -pedantic
//   README.md  how to call it
//   replay.c   reads a `simulate --out` trajectory.csv and prints t,u per line
//
// NAME_step(s, x1, x2, r) is one period: it computes u_k from the measurement (x1, x2), the
// reference sample r and the state, advances the state by the RK4 step with every input held,
// and returns u_k (the command after the known input limit). In double it performs the law's
// operations (core/law_parts.hpp) in their order, with the law's own exp, log, tanh and sin/cos
// (core/law_math.hpp), so the replay of a discrete-realisation run reproduces its u to the last
// bits (tests/test_results_c_export.cpp). With float, <math.h>'s float functions replace them
// and every constant and operation is single precision.
//
// The rate limit and the delay are the actuator's in smctune's model (core/actuator.hpp): the
// controller does not know them and its observer and adaptation use its own command u_k, so
// the export states them (NAME_RATE_LIMIT, NAME_DELAY_PERIODS) and the generated step neither
// applies nor compensates them. The observer's x2_hat starts at the scenario's x0[1]
// (docs/spec.md section 15).

#include <string>

#include "core/controller.hpp"
#include "core/scenario.hpp"

namespace smctune {

enum class CReal { kDouble, kFloat };
inline constexpr EnumName<CReal> kCRealNames[] = {{CReal::kDouble, "double"},
                                                  {CReal::kFloat, "float"}};
constexpr EnumTable<CReal> EnumNames(CReal) { return kCRealNames; }

struct CExportOptions {
  std::string prefix = "smc";   ///< C identifier prefixing every exported name
  CReal real = CReal::kDouble;  ///< the real type of every value
  std::string gains_label;      ///< where the gains came from (a file name), for the comments
  std::string scenario_label;   ///< the scenario's name or file, for the comments

  /// prefix is a C identifier of at most 40 characters, not starting with '_' (reserved).
  bool IsValid(std::string* error) const;
};

struct CExportFiles {
  std::string header, source, readme, replay;
};

/// The files for controller c on scenario sc (the scenario gives Ts, the design model, the
/// input limit and x0[1]). Throws InputError naming the field that cannot be exported (an
/// expression the C translation does not know, an invalid prefix).
CExportFiles ExportController(const ControllerConfig& c, const Scenario& sc,
                              const CExportOptions& o);

}  // namespace smctune
