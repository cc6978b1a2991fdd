// The message of the InputError an action throws, or "no error": for tests of one-line error messages.
#pragma once

#include "gdcbf/core/input_error.hpp"

#include <functional>
#include <string>

namespace gdcbf::test {

inline std::string input_error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace gdcbf::test
