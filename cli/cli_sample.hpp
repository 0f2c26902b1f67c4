#pragma once
// `smctune sample`: draws samples of an uncertainty ensemble (results/ensemble.hpp).
//
//   smctune sample --ensemble E.json [--first I] --samples N --out DIR
//
// writes DIR/samples.jsonl, one line per sample i = I .. I+N-1:
//   {"index": i, "scenario": {...the full resolved scenario...}, "drawn": {path: value}}
// Every sample is drawn and validated before the output directory is touched, so bad input
// (exit code 2) creates nothing. N is capped at kMaxEnsembleSamples because the file is built
// in memory (about 0.7 kB per sample) and written atomically.
//
// `smctune simulate --ensemble E.json --sample I` simulates sample I (ResolveEnsembleSample).

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include "cli/cli.hpp"
#include "results/ensemble.hpp"

namespace smctune {

inline constexpr long long kMaxEnsembleSamples = 100000;

struct SampleArgs {
  std::string ensemble;   ///< required
  long long first = 0;    ///< >= 0
  long long samples = 0;  ///< 1 .. kMaxEnsembleSamples, required
  std::string out_dir;    ///< required
  bool force = false;     ///< replace a non-empty out_dir (cli/study_dir.hpp)
};

/// Checks --first and --samples (first >= 0, 1 <= samples <= cap, first + samples <= 2^63).
/// Throws InputError naming the option.
void CheckSampleRange(long long first, long long samples, long long cap);

/// Sample `index` of the ensemble file with --sample-time / --duration applied (validated).
/// drawn receives SampleToJson's "index" and "drawn" plus the ensemble's "file" and "seed".
Scenario ResolveEnsembleSample(const std::string& ensemble_file, long long index, const RunArgs& a,
                               Json* drawn);

/// Runs `sample`; prints what it wrote. Throws InputError before writing anything.
void RunSampleCommand(const SampleArgs& a, std::ostream& out);

}  // namespace smctune
