// The --psi option of every verb: the spellings parse_psi_kind accepts (maximum/max, smooth,
// additive/add), checked while parsing so that a wrong one is a usage error.
#pragma once

#include "gdcbf/core/psi.hpp"

#include <CLI/CLI.hpp>

#include <string>

namespace gdcbf::app {

inline CLI::Validator psi_spelling() {
  return CLI::Validator(
      [](const std::string& text) {
        return parse_psi_kind(text) ? std::string() : "unknown psi '" + text + "' (" + std::string(psi_spellings()) + ")";
      },
      "PSI", "psi");
}

}  // namespace gdcbf::app
