// Table-driven bad-input test of the smctune executable: every row is a command line (and,
// where it has one, the content of an input file), and each must exit with code 2, print ONE
// line on stderr that contains the row's needle (the field, value or rule), and create nothing:
// no --out folder, no DIR.partial, no file anywhere in the row's working folder.
//
// Placeholders in a row's arguments and needle: {F} the row's input file, {G} a valid gain
// set, {S} a short valid scenario, {E} a valid ensemble, {OUT} the output folder the row must not
// create, {T} the row's working folder. The gain rows are derived from the parameter table
// (core/parameters.hpp), not listed by hand: for every entry, non-finite, subnormal and
// out-of-domain values through --set and through a gain-set file, a mistyped and an
// overflowing value in a file, and the entry given to a structure that does not use it.
//
// Over the length guide (the file, and FlagRows over 80 lines): the rows are the test; splitting
// them would split one table.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "cli/subcommands.hpp"
#include "cli_test_util.hpp"
#include "core/controller.hpp"
#include "core/math.hpp"
#include "core/parameters.hpp"

namespace smctune {
namespace {

namespace fs = std::filesystem;
using cli_test::CmdResult;

enum class FileKind { kNone, kText, kFifo, kDirectory, kHuge };

struct Row {
  std::string args;    ///< command line after "smctune", with placeholders
  std::string needle;  ///< substring of the one-line message, with placeholders
  std::string file;    ///< content of {F} (kText)
  FileKind kind = FileKind::kNone;
};

Row Text(std::string args, std::string needle, std::string file) {
  return {std::move(args), std::move(needle), std::move(file), FileKind::kText};
}
Row Cmd(std::string args, std::string needle) {
  return {std::move(args), std::move(needle), "", FileKind::kNone};
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// ---- rows derived from the parameter table ---------------------------------------------------

const std::vector<PaperController>& Presets() {
  static const std::vector<PaperController> p = {
      PaperController::kNtsm, PaperController::kNftsm, PaperController::kSpnftsm,
      PaperController::kRbfspnftsm, PaperController::kRbfdospnftsm};
  return p;
}

ControllerConfig WithAtd(PaperController k) {
  ControllerConfig c = PaperPreset(k);
  c.reference_filter = ReferenceFilter::kAtd;
  return c;
}

/// A preset (with the ATD) that uses p, or none.
std::optional<ControllerConfig> HostOf(const ParameterInfo& p, bool applies) {
  for (PaperController k : Presets()) {
    const ControllerConfig c = WithAtd(k);
    if (AppliesTo(p, c) == applies) return c;
  }
  return std::nullopt;
}

/// Values outside p's domain, each with what the message must say about it.
std::vector<std::pair<double, std::string>> OutOfDomain(const ParameterInfo& p,
                                                        const ControllerConfig& host) {
  const std::string path(p.path);
  std::vector<std::pair<double, std::string>> out;
  const Domain& d = p.domain;
  if (std::isfinite(d.lo)) {
    const double v = d.lo_closed ? d.lo - 1.0 : d.lo;
    out.push_back({v, path + " = " + FormatValue(v) + " violates " + d.Rule(p.name)});
  }
  if (std::isfinite(d.hi)) {
    const double v = d.hi_closed ? d.hi + 1.0 : d.hi;
    out.push_back({v, path + " = " + FormatValue(v) + " violates " + d.Rule(p.name)});
  }
  if (!p.greater_than.empty()) {  // equal to the entry it must exceed
    const double v = ParameterNamed(p.greater_than).Get(host);
    out.push_back({v, path + " = " + FormatValue(v) + " violates " + std::string(p.name) + " > " +
                          std::string(p.greater_than)});
  }
  return out;
}

std::string GainFile(const ControllerConfig& host, const ParameterInfo& p, const std::string& v) {
  return R"({"controller": ")" + host.name + R"(", "reference_filter": "atd", ")" +
         std::string(p.Block()) + R"(": {")" + std::string(p.Key()) + R"(": )" + v + "}}";
}

std::vector<Row> ParameterRows() {
  std::vector<Row> rows;
  for (const ParameterInfo& p : GainParameters()) {
    const std::string path(p.path), name(p.name);
    const std::optional<ControllerConfig> host = HostOf(p, true);
    if (!host) {
      ADD_FAILURE() << path << " applies to no preset";
      continue;
    }
    const std::string sim =
        "simulate --controller " + host->name + " --reference-filter atd --out {OUT} --set ";
    rows.push_back(Cmd(sim + path + "=nan", path + " = nan must be finite"));
    rows.push_back(Cmd(sim + path + "=inf", path + " = inf must be finite"));
    rows.push_back(Cmd(sim + path + "=-inf", path + " = -inf must be finite"));
    rows.push_back(Cmd(sim + path + "=1e-320",
                       path + " = " + FormatValue(1e-320) + " violates |" + name + "| >= "));
    for (const auto& [v, needle] : OutOfDomain(p, *host)) {
      rows.push_back(Cmd(sim + path + "=" + FormatValue(v), needle));
      rows.push_back(Text("simulate --gains {F} --out {OUT}", "{F}: " + needle,
                          GainFile(*host, p, FormatValue(v))));
    }
    rows.push_back(Text("simulate --gains {F} --out {OUT}",
                        "{F}: malformed JSON at " + path + ": number overflow parsing '1e400'",
                        GainFile(*host, p, "1e400")));
    rows.push_back(Text("compare --gains {F} --out {OUT}",
                        "{F}: " + path + " must be a number, got string",
                        GainFile(*host, p, "\"1\"")));
    rows.push_back(Text("tune --gains {F} --budget 5 --out {OUT}",
                        "{F}: " + path + " must be a number, got null",
                        GainFile(*host, p, "null")));
    // The entry given to a structure that does not use it.
    if (const std::optional<ControllerConfig> other = HostOf(p, false)) {
      rows.push_back(Cmd("simulate --controller " + other->name +
                             " --reference-filter atd --out {OUT} --set " + path + "=1",
                         "--set " + path + ": " + path + " does not apply"));
    }
    // Tuning bounds outside the entry's domain or reversed.
    rows.push_back(Cmd("tune --controller " + host->name + " --free " + name + " --bounds " + name +
                           "=2:1 --budget 5 --out {OUT}",
                       "violates lo < hi"));
  }
  return rows;
}

// ---- malformed JSON and unknown keys at every nesting level ----------------------------------

std::vector<Row> FileRows() {
  std::vector<Row> rows;
  const std::string sim_g = "simulate --gains {F} --out {OUT}";
  const std::string sim_s = "simulate --scenario {F} --out {OUT}";
  const std::string sample_e = "sample --ensemble {F} --samples 2 --out {OUT}";
  // Malformed JSON, through each kind of input.
  for (const std::string& cmd :
       {sim_g, sim_s, sample_e,
        std::string("validate --gains {F} --ensemble {E} --samples 2 "
                    "--out {OUT}"),
        std::string("validate --gains {G} --ensemble {F} --samples 2 --out {OUT}"),
        std::string("compare --gains {F} --out {OUT}"),
        std::string("tune --scenario {F} --budget 5 --out {OUT}"),
        std::string("tune --ensemble {F} --train 2 --budget 5 --out {OUT}")}) {
    rows.push_back(Text(cmd, "{F}: malformed JSON", "{\"controller\": \"SPNFTSM\", "));
    rows.push_back(Text(cmd, "{F}: malformed JSON", ""));
    rows.push_back(Text(cmd, "{F}: malformed JSON", "{\"name\": \"x\",}"));
    rows.push_back(Text(cmd, "{F}: malformed JSON", "{\"duration\": NaN}"));
    rows.push_back(Text(cmd, "{F}: malformed JSON", "// comment\n{}"));
    rows.push_back(Text(cmd, "{F}: JSON nested deeper than 64 levels",
                        std::string(65, '[') + std::string(65, ']')));
  }
  rows.push_back(Text(sim_s, "{F}: malformed JSON at duration: number overflow parsing '1e400'",
                      R"({"duration": 1e400})"));
  rows.push_back(Text(sim_s, "{F}: malformed JSON at x0[1]: number overflow parsing '-1e999'",
                      R"({"x0": [0.1, -1e999]})"));
  rows.push_back(Text(sample_e,
                      "{F}: malformed JSON at uncertain.x0.0.high: number overflow parsing '2e308'",
                      R"({"base": "paper-4.1", "uncertain": {"x0.0": {"dist": "uniform", "low": 0,
               "high": 2e308}}})"));
  // Not an object.
  rows.push_back(Text(sim_g, "gain set must be a JSON object, got array", "[]"));
  rows.push_back(Text(sim_s, "scenario must be a JSON object, got string", "\"paper-4.1\""));
  rows.push_back(Text(sample_e, "ensemble must be a JSON object, got number", "3"));

  // Unknown keys: gain set, every block.
  const std::string g = R"({"controller": "RBFDOSPNFTSM", "reference_filter": "atd", )";
  rows.push_back(Text(sim_g, "{F}: junk is not a known key", g + R"("junk": 1})"));
  for (const char* block : {"structure", "gains", "observer", "rbf", "differentiator"})
    rows.push_back(Text(sim_g, std::string("{F}: ") + block + ".junk is not a known key",
                        g + "\"" + block + R"(": {"junk": 1}})"));
  // Wrappers: a summary of simulate --out read as a gain set or a scenario.
  rows.push_back(Text(sim_g, "{F}: junk is not a known key",
                      R"({"gain_set": {"controller": "SPNFTSM"}, "junk": 1})"));
  rows.push_back(Text(sim_g, "{F}: gains.junk is not a known key",
                      R"({"gain_set": {"controller": "SPNFTSM", "gains": {"junk": 1}}})"));
  rows.push_back(
      Text(sim_s, "{F}: junk is not a known key", R"({"scenario": {"duration": 1}, "junk": 1})"));
  rows.push_back(Text(sim_s, "{F}: scenario.plant.junk is not a known key",
                      R"({"scenario": {"plant": {"junk": 1}}, "metrics": {}})"));
  rows.push_back(Text("tune --gains {F} --budget 5 --out {OUT}", "{F}: junk is not a known key",
                      R"({"gain_set": {"controller": "SPNFTSM"}, "result": {}, "junk": 1})"));
  // Unknown keys: scenario, every block.
  rows.push_back(Text(sim_s, "{F}: scenario.junk is not a known key", R"({"junk": 1})"));
  for (const char* block : {"plant", "design_model", "disturbance", "reference", "noise", "metrics",
                            "actuator", "sensor"})
    rows.push_back(Text(sim_s, std::string("scenario.") + block + ".junk is not a known key",
                        std::string("{\"") + block + R"(": {"junk": 1}})"));
  rows.push_back(Text(sim_s, "scenario.sensor.noise.junk is not a known key",
                      R"({"sensor": {"noise": {"junk": 1}}})"));
  rows.push_back(Text(sim_s, "scenario.plant.junk is not a known key",
                      R"({"plant": {"type": "expression", "f": "x1", "b": "1", "junk": 1}})"));
  rows.push_back(
      Text(sim_s, "scenario.design_model.junk is not a known key",
           R"({"design_model": {"type": "expression", "f": "x1", "b": "1", "junk": 1}})"));
  // An uncontrollable plant (b = 0 at x0) is refused before it runs, with b's value.
  rows.push_back(Text(sim_s,
                      "scenario.plant.b = \"0\" evaluates to 0 at x0 = [0, 0]: the plant is "
                      "uncontrollable there (b must be non-zero)",
                      R"({"x0": [0, 0], "plant": {"type": "expression", "f": "x1", "b": "0"}})"));
  rows.push_back(
      Text("tune --scenario {F} --budget 5 --out {OUT}",
           "scenario.plant.b = \"k*x1\" evaluates to 0 at x0 = [0, 0]: the plant is uncontrollable",
           R"({"x0": [0, 0], "plant": {"type": "expression", "parameters": {"k": 2}, "f": "x1",
          "b": "k*x1"}})"));
  // Unknown keys: ensemble, every level (its base is a scenario).
  rows.push_back(Text(sample_e, "junk is not a known key of an ensemble",
                      R"({"base": "paper-4.1", "uncertain": {}, "junk": 1})"));
  rows.push_back(Text(sample_e, "uncertain.x0.0.junk is not a key of uniform",
                      R"({"base": "paper-4.1", "uncertain": {"x0.0": {"dist": "uniform",
                          "low": 0, "high": 1, "junk": 1}}})"));
  rows.push_back(Text(sample_e, "base: scenario.junk is not a known key",
                      R"({"base": {"junk": 1}, "uncertain": {}})"));
  rows.push_back(Text(sample_e, "base: scenario.plant.junk is not a known key",
                      R"({"base": {"plant": {"junk": 1}}, "uncertain": {}})"));
  rows.push_back(Text(sample_e, "base: scenario.sensor.noise.junk is not a known key",
                      R"({"base": {"sensor": {"noise": {"junk": 1}}}, "uncertain": {}})"));
  rows.push_back(Text(sample_e, "uncertain.plant.lenght: the base scenario has no field",
                      R"({"base": "paper-4.1", "uncertain": {"plant.lenght": {"dist": "seed"}}})"));
  // Out-of-domain and non-finite scenario and ensemble values.
  rows.push_back(Text(sim_s, "scenario.sample_time = 0 violates", R"({"sample_time": 0})"));
  rows.push_back(Text(sim_s, "scenario.duration = -1 violates", R"({"duration": -1})"));
  rows.push_back(Text(sim_s, "scenario.noise.seed = -1 must be a non-negative integer",
                      R"({"noise": {"seed": -1}})"));
  rows.push_back(Text(sim_s, "scenario.noise.seed = 1.5 must be a non-negative integer",
                      R"({"noise": {"seed": 1.5}})"));
  rows.push_back(Text(sim_s, "scenario.actuator.delay", R"({"actuator": {"delay": 100000000}})"));
  rows.push_back(Text(sim_s, "scenario.x0 must be an array of 2 numbers", R"({"x0": [1]})"));
  rows.push_back(Text(sim_s, "control periods, above the limit", R"({"duration": 1e12})"));
  rows.push_back(Text(sample_e, "uncertain.x0.0.low = 1 and high = 0 violate low <= high",
                      R"({"base": "paper-4.1", "uncertain": {"x0.0": {"dist": "uniform",
                          "low": 1, "high": 0}}})"));
  rows.push_back(Text(sample_e, "uncertain.x0.0.sd = 0 violates sd > 0",
                      R"({"base": "paper-4.1", "uncertain": {"x0.0": {"dist": "normal",
                          "mean": 0, "sd": 0}}})"));
  rows.push_back(Text(sample_e, "seed must be a non-negative 64-bit integer, got -3",
                      R"({"base": "paper-4.1", "uncertain": {}, "seed": -3})"));
  return rows;
}

// ---- files that are not regular files, missing or too large ----------------------------------

std::vector<Row> SpecialFileRows() {
  std::vector<Row> rows;
  const std::vector<std::string> cmds = {
      "simulate --gains {F} --out {OUT}",
      "simulate --scenario {F} --out {OUT}",
      "simulate --ensemble {F} --sample 0 --out {OUT}",
      "sample --ensemble {F} --samples 2 --out {OUT}",
      "compare --gains {F} --out {OUT}",
      "validate --gains {G} --ensemble {F} --samples 2 --out {OUT}",
      "tune --gains {F} --budget 5 --out {OUT}",
  };
  for (const std::string& c : cmds) {
    rows.push_back({c, "cannot read {F}: not a regular file", "", FileKind::kFifo});
    rows.push_back({c, "cannot read {F}: Is a directory", "", FileKind::kDirectory});
    rows.push_back({c, "-byte limit of an input file", "", FileKind::kHuge});
    rows.push_back(
        Cmd(Replace(c, "{F}", "/dev/zero"), "cannot read /dev/zero: not a regular file"));
  }
  rows.push_back(Cmd("simulate --gains {T}/none.json --out {OUT}", "cannot open {T}/none.json"));
  rows.push_back(
      Cmd("simulate --scenario {T}/none.json --out {OUT}", "scenario \"{T}/none.json\""));
  rows.push_back(Cmd("sample --ensemble {T}/none.json --samples 2 --out {OUT}", "cannot open"));
  return rows;
}

// ---- flags of every subcommand ----------------------------------------------------------------

// The required arguments of each registered subcommand (a subcommand missing here fails the
// test, so a new one cannot be left out of the flag rows).
std::string RequiredArgsOf(const std::string& name) {
  static const std::map<std::string, std::string> required = {
      {"simulate", ""},
      {"paper", ""},
      {"tune", ""},
      {"compare", " --gains {G}"},
      {"sample", " --ensemble {E} --samples 2"},
      {"validate", " --gains {G} --ensemble {E} --samples 2"},
      {"sensitivity", " --gains {G}"},
      {"pareto", ""},
      {"export", " --gains {G}"},
      {"report", " {T}"},
      {"params", ""}};
  const auto it = required.find(name);
  if (it == required.end()) {
    ADD_FAILURE() << "subcommand " << name << " has no entry in RequiredArgsOf";
    return "";
  }
  return it->second;
}

std::vector<Row> FlagRows() {
  std::vector<Row> rows;
  // The subcommand itself.
  rows.push_back(Cmd("frobnicate", "unknown subcommand \"frobnicate\" (valid: simulate"));
  rows.push_back(Cmd("simulat --out {OUT}", "unknown subcommand \"simulat\""));
  rows.push_back(Cmd("", "A subcommand is required"));
  // Unknown and malformed options, per subcommand.
  for (const Subcommand& sub : Subcommands()) {
    const std::string s = std::string(sub.name) + RequiredArgsOf(sub.name);
    rows.push_back(Cmd(s + " --no-such-flag --out {OUT}", "--no-such-flag"));
    // params has no --out: that is named first; report takes its folders as positionals, so a
    // stray word is one more folder.
    if (sub.name != std::string("report"))
      rows.push_back(Cmd(s + " --out {OUT} extra-word",
                         s == "params" ? "unknown option --out" : "extra-word"));
    // Nothing near: named alone (cli/cli_suggest.hpp).
    rows.push_back(
        Cmd(s + " --no-such-flag --out {OUT}",
            "unknown option --no-such-flag (see smctune " + s.substr(0, s.find(' ')) + " --help)"));
  }
  // Options of a robust tune without --ensemble would have no effect: refused, not ignored.
  rows.push_back(Cmd("tune --aggregate median --out {OUT}",
                     "--aggregate has no effect without --ensemble (it applies to the training "
                     "samples of a robust tune); give --ensemble FILE or drop --aggregate"));
  rows.push_back(Cmd("tune --scenario {S} --max-failure-rate 0.1 --out {OUT}",
                     "--max-failure-rate has no effect without --ensemble"));
  rows.push_back(Cmd("pareto --scenario {S} --train 5 --out {OUT}",
                     "--train has no effect without --ensemble"));
  // A near miss gets the nearest option of its own subcommand.
  rows.push_back(Cmd("tune --budjet 300 --out {OUT}",
                     "unknown option --budjet; did you mean --budget? (see smctune tune --help)"));
  rows.push_back(Cmd("validate --gains {G} --ensemble {E} --sampels 2 --out {OUT}",
                     "unknown option --sampels; did you mean --samples?"));
  rows.push_back(Cmd("simulate --scenaro=paper-4.1 --out {OUT}",
                     "unknown option --scenaro; did you mean --scenario?"));
  rows.push_back(Cmd("compare --gains {G} --validaton x --out {OUT}",
                     "unknown option --validaton; did you mean --validation?"));
  // Missing required options.
  rows.push_back(Cmd("compare --out {OUT}", "--gains is required"));
  rows.push_back(Cmd("validate --gains {G} --samples 2 --out {OUT}", "--ensemble is required"));
  rows.push_back(Cmd("validate --gains {G} --ensemble {E} --out {OUT}", "--samples is required"));
  rows.push_back(Cmd("sample --ensemble {E} --samples 2", "--out is required"));
  rows.push_back(Cmd("sample --samples 2 --out {OUT}", "--ensemble is required"));
  rows.push_back(Cmd("simulate --out {OUT} --gains", "--gains"));
  rows.push_back(Cmd("export --gains {G}", "--out is required"));
  rows.push_back(Cmd("export --out {OUT}", "--gains is required"));
  rows.push_back(Cmd("export --gains {G} --out {OUT} --prefix 9x", "--prefix \"9x\" is not a C"));
  rows.push_back(
      Cmd("export --gains {G} --out {OUT} --real half", "--real = \"half\" is not one of"));
  rows.push_back(Cmd("simulate --out {OUT} --realisation sampled",
                     "--realisation = \"sampled\" is not one of: continuous, discrete"));
  // Seeds: negative, fractional, not a number, too large.
  for (const char* seed : {"-1", "1.5", "abc", "1e3", "18446744073709551616", "0x10", "+3", ""})
    rows.push_back(Cmd(std::string("tune --seed '") + seed + "' --budget 5 --out {OUT}",
                       std::string("--seed: \"") + seed + "\" is not a non-negative integer"));
  // Numbers: NaN, infinities, zero, negative, huge, mistyped; per subcommand.
  const std::string sim = "simulate --out {OUT} ";
  rows.push_back(Cmd(sim + "--sample-time nan", "scenario.sample_time = nan"));
  rows.push_back(Cmd(sim + "--sample-time 0", "scenario.sample_time = 0 violates"));
  rows.push_back(Cmd(sim + "--sample-time -0.001", "scenario.sample_time = -0.001 violates"));
  rows.push_back(Cmd(sim + "--sample-time 1e-320", "control periods, above the limit"));
  rows.push_back(Cmd(sim + "--duration inf", "scenario.duration = inf"));
  rows.push_back(Cmd(sim + "--duration 1e12", "control periods, above the limit"));
  rows.push_back(Cmd(sim + "--duration 2000", "above the trajectory limit of 1e+06"));
  rows.push_back(Cmd(sim + "--duration abc", "--duration"));
  rows.push_back(Cmd(sim + "--u-limit nan", "u_limit = nan"));
  rows.push_back(Cmd(sim + "--u-limit -5", "u_limit = -5 violates"));
  rows.push_back(Cmd(sim + "--substeps 0", "integrator.substeps = 0"));
  rows.push_back(Cmd(sim + "--substeps 1000000000", "RK4 steps, above the limit"));
  rows.push_back(Cmd(sim + "--substeps 99999999999", "--substeps"));
  rows.push_back(Cmd(sim + "--integrator euler", "integrator = \"euler\""));
  rows.push_back(Cmd(sim + "--integrator dopri5 --rtol nan", "integrator.rtol = nan"));
  rows.push_back(Cmd(sim + "--integrator dopri5 --atol -1", "integrator.atol = -1"));
  rows.push_back(Cmd(sim + "--reference-filter xyz", "reference_filter = \"xyz\""));
  rows.push_back(Cmd(sim + "--controller foo", "controller = \"foo\" is not one of"));
  rows.push_back(Cmd(sim + "--controller NTSM --gains {G}", "--controller and --gains"));
  rows.push_back(Cmd(sim + "--set gains.k3", "expected PATH=VALUE"));
  rows.push_back(Cmd(sim + "--set gains.k5=1", "--set gains.k5: no key k5 in gains"));
  rows.push_back(Cmd(sim + "--set =1", "the path before '=' is empty"));
  rows.push_back(Cmd(sim + "--set rbf.widths.9=1", "9 is not an index of rbf.widths"));
  rows.push_back(Cmd(sim + "--set rbf.widths.0=-1", "rbf.widths"));
  rows.push_back(Cmd(sim + "--set structure.surface=xyz", "structure.surface = \"xyz\""));
  rows.push_back(Cmd(sim + "--set observer.model=xyz", "observer.model"));
  rows.push_back(Cmd(sim + "--ensemble {E}", "--ensemble needs --sample I"));
  rows.push_back(Cmd(sim + "--sample 3", "--sample needs --ensemble FILE"));
  rows.push_back(Cmd(sim + "--ensemble {E} --sample 99999999999999999999",
                     "--sample: \"99999999999999999999\" is outside the 64-bit integer range"));
  rows.push_back(Cmd(sim + "--set gains.k3=1e400", "gains.k3 = inf must be finite"));
  rows.push_back(Cmd(sim + "--duration 1e400", "scenario.duration = inf"));
  rows.push_back(Cmd(sim + "--ensemble {E} --sample -2", "--sample = -2 violates --sample >= 0"));
  rows.push_back(Cmd(sim + "--ensemble {E} --sample 1 --scenario paper-4.1",
                     "--scenario and --ensemble both"));
  rows.push_back(Cmd(sim + "--scenario paper-9.9", "scenario \"paper-9.9\""));
  // paper
  rows.push_back(Cmd("paper --plots", "--plots needs --out DIR"));
  rows.push_back(Cmd("paper --substeps 0 --out {OUT}", "integrator.substeps = 0"));
  rows.push_back(Cmd("paper --integrator rk5 --out {OUT}", "integrator = \"rk5\""));
  // tune
  rows.push_back(Cmd("simulate --plots", "--plots needs --out DIR"));
  const std::string tune = "tune --out {OUT} ";
  rows.push_back(Cmd(tune + "--budget 0", "budget"));
  rows.push_back(Cmd(tune + "--budget -5", "budget"));
  rows.push_back(Cmd(tune + "--budget 1e12", "--budget"));
  rows.push_back(Cmd(tune + "--budget 99999999999999999999",
                     "--budget: \"99999999999999999999\" is outside the 64-bit integer range"));
  rows.push_back(Cmd(tune + "--budget 2000000", "budget = 2000000 violates budget <= 1000000"));
  rows.push_back(Cmd(tune + "--starts 10 --budget 5", "starts = 10 violates starts <= budget"));
  rows.push_back(Cmd(tune + "--threads 100000", "threads = 100000 violates 1 <= threads <= 256"));
  rows.push_back(Cmd(tune + "--starts 0", "starts"));
  rows.push_back(Cmd(tune + "--threads 0", "threads"));
  rows.push_back(Cmd(tune + "--max-seconds nan", "max_seconds"));
  rows.push_back(Cmd(tune + "--max-seconds -1", "max_seconds"));
  rows.push_back(Cmd(tune + "--validity-tol nan", "validity_tol = nan violates"));
  rows.push_back(Cmd(tune + "--validity-tol inf", "validity_tol = inf violates"));
  rows.push_back(Cmd(tune + "--algorithm LN_FOO", "LN_FOO"));
  rows.push_back(Cmd(tune + "--lanes maybe", "--lanes: maybe not in {on,off}"));
  rows.push_back(Cmd(tune + "--lanes 8", "--lanes: 8 not in {on,off}"));
  rows.push_back(Cmd(tune + "--algorithm GN_CRS2_LM@0", "GN_CRS2_LM@0"));
  rows.push_back(Cmd(tune + "--objective iae=1,bogus=2", "bogus"));
  rows.push_back(Cmd(tune + "--objective iae=nan", "iae=nan"));
  rows.push_back(Cmd(tune + "--constraint 'u_max<='", "u_max<="));
  rows.push_back(Cmd(tune + "--constraint 'bogus<=1'", "bogus"));
  rows.push_back(Cmd(tune + "--constraint 'u_max<=nan'", "u_max<=nan"));
  // A relative limit on a settled step response's overshoot (the paper's is rounding, 1e-12 m).
  rows.push_back(Cmd(tune + "--scenario " + std::string(SMCTUNE_SOURCE_DIR) +
                         "/examples/plants/mass-spring-scenario.json --controller SPNFTSM "
                         "--reference-filter none --constraint 'overshoot<=1x'",
                     "inside the arrival band 0.001 (rounding, not a response): give an absolute "
                     "limit, e.g. overshoot<=0.001"));
  rows.push_back(Cmd(tune + "--stiffness-margin nan",
                     "stiffness_margin = nan violates 0 < stiffness_margin <= 1"));
  rows.push_back(Cmd(tune + "--stiffness-margin 2", "stiffness_margin = 2 violates"));
  rows.push_back(Cmd(tune + "--free k3,beta", "beta does not apply"));
  rows.push_back(Cmd(tune + "--free ,", "--free names no parameter"));
  rows.push_back(Cmd(tune + "--free nothing", "nothing"));
  rows.push_back(Cmd(tune + "--bounds k3", "--bounds k3 must read NAME=LO:HI"));
  rows.push_back(Cmd(tune + "--bounds k3=1:nan", "\"nan\" is not a finite number"));
  rows.push_back(Cmd(tune + "--bounds k3=1:2:cubic", "scale must be log or linear"));
  rows.push_back(Cmd(tune + "--bounds c2=1:2 --free c2", "c2"));
  rows.push_back(Cmd(tune + "--bounds k3=-1:10 --free k3", "k3"));
  rows.push_back(Cmd(tune + "--bounds differentiator.R=1:10", "differentiator.R is not free"));
  rows.push_back(Cmd(tune + "--scenario paper-4.1 --scenario paper-4.1", "is given twice"));
  rows.push_back(Cmd(tune + "--ensemble {E} --train 0", "--samples"));
  rows.push_back(Cmd(tune + "--ensemble {E} --train 1000000000", "--samples"));
  rows.push_back(Cmd(tune + "--ensemble {E} --train 2 --aggregate cvar:1", "cvar:1"));
  rows.push_back(Cmd(tune + "--ensemble {E} --train 2 --aggregate median", "median"));
  rows.push_back(Cmd(tune + "--ensemble {E} --train 2 --max-failure-rate 1",
                     "--max-failure-rate = 1 violates 0 <= rate < 1"));
  rows.push_back(
      Cmd(tune + "--ensemble {E} --train 2 --max-failure-rate nan", "--max-failure-rate = nan"));
  rows.push_back(Cmd("tune --resume {T}/nowhere", "no study there"));
  // compare
  rows.push_back(Cmd("compare --gains {G} --scenario paper-4.2:xyz --out {OUT}", "xyz"));
  rows.push_back(Cmd("compare --gains {G} --scenario paper-9.9 --out {OUT}", "paper-9.9"));
  rows.push_back(Cmd("compare --gains {G} --scenario paper-4.1 --scenario paper-4.1 --out {OUT}",
                     "given twice"));
  // validate
  const std::string val = "validate --gains {G} --ensemble {E} --out {OUT} ";
  rows.push_back(Cmd(val + "--samples 0", "--samples = 0 violates 1 <= --samples <= 100000"));
  rows.push_back(Cmd(val + "--samples 100001", "--samples = 100001 violates"));
  rows.push_back(Cmd(val + "--samples 1e9", "--samples"));
  rows.push_back(Cmd(val + "--samples 2 --first -1", "--first = -1 violates --first >= 0"));
  rows.push_back(Cmd(val + "--samples 2 --threads 0", "--threads = 0 violates"));
  rows.push_back(Cmd(val + "--samples 2 --threads 100000", "--threads = 100000 violates"));
  rows.push_back(Cmd(val + "--samples 2 --lanes yes", "--lanes: yes not in {on,off}"));
  // sample
  const std::string smp = "sample --ensemble {E} --out {OUT} ";
  rows.push_back(Cmd(smp + "--samples 0", "--samples = 0 violates"));
  rows.push_back(Cmd(smp + "--samples -3", "--samples = -3 violates"));
  rows.push_back(Cmd(smp + "--samples 100001", "--samples = 100001 violates"));
  rows.push_back(Cmd(smp + "--samples 2 --first -1", "--first = -1 violates"));
  rows.push_back(Cmd(smp + "--samples 3 --first 9223372036854775807", "runs past the last index"));
  rows.push_back(Cmd(smp + "--samples 2.5", "--samples"));
  rows.push_back(Cmd(smp + "--samples 99999999999999999999", "outside the 64-bit integer range"));
  rows.push_back(
      Cmd(smp + "--samples 2 --first -99999999999999999999", "outside the 64-bit integer range"));
  return rows;
}

// ---- output folders that cannot or must not be written --------------------------------------

std::vector<Row> OutputRows() {
  std::vector<Row> rows;
  const std::vector<std::string> writers = {
      "simulate --duration 0.01",
      "paper",
      "tune --free k3 --budget 2",
      "compare --gains {G}",
      "validate --gains {G} --ensemble {E} --samples 1",
      "sample --ensemble {E} --samples 1",
  };
  for (const std::string& w : writers) {
    // Under a regular file, in /proc, onto a regular file, the current folder.
    rows.push_back(Text(w + " --out {F}/out", "cannot write to output directory", "x"));
    rows.push_back(Cmd(w + " --out /proc/smctune-no-such-dir",
                       "--out /proc/smctune-no-such-dir: cannot write to output directory"));
    rows.push_back(Text(w + " --out {F}", "--out {F} exists and is not a folder", "x"));
    rows.push_back(Cmd(w + " --out .", "must name a folder of its own"));
    // A folder holding another run's files, and a run killed half-way (DIR.partial).
    rows.push_back(Cmd(w + " --out {T}/full", "--out {T}/full is not empty: pass --force"));
    rows.push_back(Cmd(w + " --out {T}/killed", "an interrupted run is in {T}/killed.partial"));
  }
  return rows;
}

// ---- the runner ------------------------------------------------------------------------------

class CliBadInputs : public cli_test::TempDirTest {
 protected:
  CliBadInputs() : TempDirTest("smctune_bad_") {}

  /// Every file and folder under dir, as relative paths (what a row must leave unchanged).
  static std::set<std::string> Listing(const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir))
      out.insert(fs::relative(e.path(), dir).string());
    return out;
  }

  void RunRows(const std::vector<Row>& rows) {
    const fs::path capture = tmp_ / "capture";
    fs::create_directories(capture);
    int n = 0;
    for (const Row& row : rows) {
      const fs::path work = tmp_ / ("row" + std::to_string(n++));
      fs::create_directories(work);
      const fs::path f = work / "input.json", out = work / "out";
      auto fill = [&](std::string s) {
        s = Replace(s, "{F}", f.string());
        s = Replace(s, "{G}", (tmp_ / "g.json").string());
        s = Replace(s, "{S}", (tmp_ / "s.json").string());
        s = Replace(s, "{E}", (tmp_ / "e.json").string());
        s = Replace(s, "{OUT}", out.string());
        return Replace(s, "{T}", work.string());
      };
      switch (row.kind) {
        case FileKind::kText:
          std::ofstream(f) << row.file;
          break;
        case FileKind::kFifo:
          ASSERT_EQ(::mkfifo(f.c_str(), 0600), 0);
          break;
        case FileKind::kDirectory:
          fs::create_directories(f);
          break;
        case FileKind::kHuge:  // sparse: 17 MiB without writing them
          std::ofstream(f) << "{}";
          fs::resize_file(f, 17u << 20);
          break;
        case FileKind::kNone:
          break;
      }
      // A folder holding another run and a killed run's DIR.partial, for the rows that use them.
      fs::create_directories(work / "full");
      std::ofstream(work / "full" / "report.md") << "another run\n";
      fs::create_directories(work / "killed.partial");
      const std::set<std::string> before = Listing(work);
      const std::string args = fill(row.args), needle = fill(row.needle);
      SCOPED_TRACE("smctune " + args);
      const CmdResult r = cli_test::Smctune(args, capture, "", work);
      cli_test::ExpectBadInput(r, needle);
      EXPECT_FALSE(fs::exists(out));
      EXPECT_FALSE(fs::exists(out.string() + ".partial"));
      EXPECT_EQ(Listing(work), before) << "the row created or removed files";
      fs::remove_all(work);
    }
  }

  void SetUp() override {
    TempDirTest::SetUp();
    Write("g.json", R"({"controller": "SPNFTSM", "gains": {"k3": 80}})");
    Write("s.json", R"({"name": "short", "duration": 0.05})");
    Write("e.json", R"({"base": {"name": "short", "duration": 0.05},
      "uncertain": {"x0.0": {"dist": "uniform", "low": -0.1, "high": 0.1}}, "seed": 3})");
  }
};

TEST_F(CliBadInputs, GainRowsFromTheParameterTable) {
  const std::vector<Row> rows = ParameterRows();
  // Every entry contributes at least its non-finite, subnormal, file and bounds rows.
  EXPECT_GE(rows.size(), 8 * GainParameters().size());
  RunRows(rows);
}

TEST_F(CliBadInputs, MalformedFilesAndUnknownKeysAtEveryLevel) {
  const std::vector<Row> rows = FileRows();
  RunRows(rows);
}

TEST_F(CliBadInputs, InputsThatAreNotRegularFiles) {
  const std::vector<Row> rows = SpecialFileRows();
  RunRows(rows);
}

TEST_F(CliBadInputs, FlagsOfEverySubcommand) {
  const std::vector<Row> rows = FlagRows();
  RunRows(rows);
}

TEST_F(CliBadInputs, OutputFoldersThatCannotOrMustNotBeWritten) {
  const std::vector<Row> rows = OutputRows();
  RunRows(rows);
}

TEST(CliBadInputsTable, HoldsAtLeast200Rows) {
  const std::size_t p = ParameterRows().size(), f = FileRows().size(),
                    sp = SpecialFileRows().size(), fl = FlagRows().size(), o = OutputRows().size();
  EXPECT_GE(p + f + sp + fl + o, 200u);
  std::printf(
      "bad-input rows: %zu (parameter table %zu, files and keys %zu, special files %zu, "
      "flags %zu, output folders %zu)\n",
      p + f + sp + fl + o, p, f, sp, fl, o);
}

}  // namespace
}  // namespace smctune
