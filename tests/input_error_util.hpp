#pragma once
// The one test helper for "this call is refused with this message": runs f and returns the
// InputError's one-line message, or "<no InputError>" when f returns normally (so a test that
// expects a message fails visibly instead of passing on an empty string).
#include <functional>
#include <string>

#include "core/math.hpp"

namespace smctune::testing_util {

inline std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

}  // namespace smctune::testing_util
