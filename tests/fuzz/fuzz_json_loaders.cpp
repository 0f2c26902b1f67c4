// libFuzzer target for the JSON loaders: any byte string is parsed as JSON and read as a gain
// set and as a scenario. A loader may reject its input only with InputError (bad input); any
// other exception, a crash, a sanitizer report or a hang is a bug.
//
//   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSMCTUNE_FUZZ=ON
//   cmake --build build-fuzz --target smctune_fuzz_json
//   build-fuzz/tests/fuzz/smctune_fuzz_json -max_total_time=60 tests/fuzz/corpus
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/math.hpp"
#include "results/json_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  smctune::Json j;
  try {
    j = smctune::ParseJsonText(text, "fuzz input");
  } catch (const smctune::InputError&) {
    return 0;
  }
  try {
    (void)smctune::GainSetFromJson(j);
  } catch (const smctune::InputError&) {
  }
  try {
    (void)smctune::ScenarioFromJson(j);
  } catch (const smctune::InputError&) {
  }
  return 0;
}
