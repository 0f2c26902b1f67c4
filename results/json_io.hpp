#pragma once
// JSON for gain sets and scenarios (nlohmann_json), strict in what it reads. Code: gain sets in
// gain_set_json.cpp (keys, applicability and rules from the parameter table, core/parameters.hpp;
// docs/parameters.md lists them), scenarios in scenario_json.cpp, files and --set in
// json_files.cpp. Readers:
// unknown keys, wrong types, non-finite numbers and out-of-domain values are errors whose
// message names the field (e.g. "gains.c2 = 1.2 violates 0 < c2 < 1"). Writing then reading a
// gain set or scenario gives back the identical values (doubles are printed round-trippably).
//
// Gain-set layout (keys appear only where the structure uses them):
//   {
//     "controller": "RBFDOSPNFTSM",            // preset name (case-insensitive) or "custom"
//     "structure": {"surface": "nftsm"|"ntsm", "reaching_law": "second_power"|"exponential",
//                   "model": "exact"|"rbf", "observer": true|false},   // optional override
//     "reference_filter": "none"|"fd"|"atd",
//     "gains": {"alpha1", ..., "k"},                  // scalars: docs/parameters.md
//     "observer": {"R", ..., "model": "design"|"estimated" ("true" reads as "design")},
//     "rbf": {"centres": [[c1, c2], ...], "widths": [...], "w0", ...},
//     "differentiator": {"R", ...}
//   }
// Reading starts from the named preset's values (Table 2 and docs/spec.md section 15), applies the
// "structure" overrides, then overlays every field the file gives. "controller" is required:
// a preset name (the result's name is then the canonical upper-case preset name, even when
// "structure" or the gains change it: the name records where the values started) or "custom"
// (case-insensitive), which starts from the RBFDOSPNFTSM preset - structure and values - unless
// "structure" says otherwise. A key the structure does not use ("gains.beta" with surface
// nftsm, an "observer" block without the observer, ...) is an error, as is an unknown key.
// Arrays (rbf.centres, rbf.widths) replace the preset's arrays as a whole.
//
// Scenario layout (missing keys take the paper-4.1 values, except that with an expression plant
// a missing disturbance is none - a given one is read over zero - and a missing x0 is [0, 0]):
//   {"name", "plant": {"type": "inverted_pendulum", "mc", "mp", "l", "g"}
//                   | {"type": "expression", "parameters": {"NAME": number, ...},
//                      "f": "expr", "b": "expr", "valid": "expr"},  // core/plant_expression.hpp
//    "design_model": {same schema as "plant"},        // optional; absent: the plant itself
//    "disturbance": {"state_gain", "amplitude", "omega", "offset", "expression"},
//    "x0": [x1, x2], "duration", "sample_time",
//    "reference": {"type": "constant", "value"} | {"type": "paper-eq58"}
//      | {"type": "step", "value", "time", "size"} | {"type": "ramp", "value", "time", "slope"}
//      | {"type": "sine", "value", "sines": [{"amplitude", "frequency", "phase"}, ...]}
//      | {"type": "table", "points": [[t, x], ...]} | {"type": "table", "file": "F.csv"},
//    "noise": {"eta", "seed"}, "metrics": {"t0", "arrival_band"},
//    "units": {"x1", "x2", "u", "t", "x1_name", "x2_name", "u_name"}}  // core/units.hpp
// units: strings of at most 64 bytes without control characters, read over the plant type's
// defaults (SignalUnits::Pendulum or ::Undeclared); a missing x2 follows a given x1 or t as
// "x1/t". Names are not empty.
// A missing plant "type" keeps the type read so far (inverted_pendulum by default). For type
// expression, f and b are required (valid is optional: empty means valid everywhere) and
// parameters overlay by name (a given name replaces that value or adds a parameter).
// "design_model" is read over the plant just read: {"l": 0.6} is the plant with l = 0.6; a
// different "type" starts from that type's defaults. ScenarioToJson writes design_model only
// when the scenario has one, and writes every plant parameter (so each is addressable by path,
// e.g. plant.l, design_model.mp).
// A missing "name" reads as "custom" (a file is not the built-in paper-4.1). Each reference key
// applies to the types core/reference.hpp's kReferenceKeys lists (value: constant, step, ramp,
// sine; missing keys are 0, a sine term's phase too); step needs size, ramp slope, sine sines,
// table points or file (not both). reference.file is a CSV of rows "t,x" (a first row that is
// not two numbers is a header), a relative path resolving against dir (the directory of the
// scenario file; empty: the working directory); it is read into points, and the scenario is
// written with the points. noise.seed is an unsigned 64-bit integer. Messages of this
// reader name fields as "scenario.<path>"; the final Scenario::IsValid check names them its way.

#include <nlohmann/json.hpp>
#include <string>

#include "core/controller.hpp"
#include "core/scenario.hpp"

namespace smctune {

using Json = nlohmann::ordered_json;

Json GainSetToJson(const ControllerConfig& c);
/// Throws InputError naming the offending field.
ControllerConfig GainSetFromJson(const Json& j);

/// A plant spec as the scenario's "plant" object (every parameter written).
Json PlantSpecToJson(const PlantSpec& spec);
/// Reads a "plant"-schema object over base (missing keys keep base's values when the type is
/// base's). Messages name fields under path. Throws InputError.
PlantSpec PlantSpecFromJson(const Json& j, const std::string& path, const PlantSpec& base);

Json ScenarioToJson(const Scenario& s);
/// Throws InputError naming the offending field. dir: where relative file paths inside j
/// resolve (reference.file).
Scenario ScenarioFromJson(const Json& j, const std::string& dir = {});
/// The signal units of a scenario JSON (a scenario file or what ScenarioToJson writes): its
/// "units" over its plant type's defaults; not an object (null): the pendulum's. Throws
/// InputError for bad units.
SignalUnits SignalUnitsOf(const Json& scenario);

/// Limits on JSON input: nesting depth (objects and arrays; every smctune file needs fewer than
/// 10 levels, and a deeper document is rejected before anything recursive touches it) and the
/// size of an input file.
inline constexpr int kMaxJsonDepth = 64;
inline constexpr long long kMaxInputFileBytes = 16LL << 20;  // 16 MiB

/// Throws InputError ("WHAT: JSON nested deeper than 64 levels") for a deeper text.
void CheckJsonDepth(const std::string& text, const std::string& what);
/// Parses JSON text within the depth limit. Throws InputError ("WHAT: malformed JSON at
/// gains.k3: <parser message>", the path where the document got that far).
Json ParseJsonText(const std::string& text, const std::string& what);
/// Reads and parses a JSON file: a regular file (not a directory, FIFO or device) of at most
/// kMaxInputFileBytes. Throws InputError ("cannot open FILE: reason", "cannot read FILE: ...",
/// or ParseJsonText's message).
Json ReadJsonFile(const std::string& path);
/// The text of an input file under the same rules as ReadJsonFile.
std::string ReadInputFile(const std::string& path);
/// path itself if absolute or dir is empty, else dir/path.
std::string ResolveAgainst(const std::string& dir, const std::string& path);

/// Applies one "dotted.path=value" assignment to j. Every path component must already exist
/// (so a typo is an error, not a silently added key). The value is read as a number (including
/// nan/inf, so that validation can reject them by name), as JSON (true, "text", [1,2]) or else
/// as a bare string. Exception: when the existing value is a string, the text is kept as a
/// string (observer.model=true sets "true") unless it is a JSON string literal. Numeric path
/// components index arrays (rbf.widths.2=4). On error j is unchanged. Throws InputError.
void ApplySetOverride(Json& j, const std::string& assignment);
/// ApplySetOverride on a gain set, knowing the parameter table: a gain path the file omits is
/// added when the structure uses it (the file then held the preset's value) and is rejected
/// with "--set gains.beta: gains.beta does not apply to surface nftsm" otherwise.
void ApplyGainSetOverride(Json& j, const std::string& assignment);

/// Creates dir (and parents) if needed and checks that a file can be created in it.
/// Throws InputError("cannot write to output directory DIR: reason").
void EnsureOutputDir(const std::string& dir);

/// Writes content to path atomically (temporary file "<path>.tmp.<pid>.<n>" in the same
/// directory, then rename), so a failure never leaves a half-written file or the temporary
/// behind. Throws InputError naming the path.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace smctune
