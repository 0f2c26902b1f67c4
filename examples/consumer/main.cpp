// Simulates RBFDOSPNFTSM with the paper's gains (Table 2, docs/spec.md section 4) on the
// paper-4.1 scenario and prints its ISE and IAE of e1 on one line, e.g.
//   ise=0.000153685 iae=0.00498312
// Table 3 of the paper gives ISE 1.5375e-4 and IAE 0.0050 for this run.
#include <cstdio>
#include <exception>

#include <smctune/core/controller.hpp>
#include <smctune/core/scenario.hpp>
#include <smctune/core/simulator.hpp>
#include <smctune/objectives/evaluate.hpp>

int main() {
  try {
    const smctune::ControllerConfig controller =
        smctune::PaperPreset(smctune::PaperController::kRbfdospnftsm);
    const smctune::Scenario scenario = smctune::BuiltinScenario("paper-4.1");
    const smctune::Evaluation ev = smctune::Evaluate(controller, scenario, smctune::SimOptions{});
    if (!ev.sim.ok()) {
      std::fprintf(stderr, "simulation stopped: %s\n", ev.sim.message.c_str());
      return 1;
    }
    std::printf("ise=%.9g iae=%.9g\n", ev.metrics.Get("ise", scenario.duration),
                ev.metrics.Get("iae", scenario.duration));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
}
