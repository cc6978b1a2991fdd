// Storm's DRN ("direct encoding") format, as `storm --prism m.nm --exportbuild m.drn` writes it:
// header sections `@type: MDP` (or DTMC), `@value_type`, `@parameters`, `@placeholders`,
// `@reward_models`, `@nr_states`, `@nr_choices`, then `@model` with `state ID [rewards] labels...`,
// `action NAME [rewards]` and `target : probability` lines; `//` starts a comment line. Values may be
// decimals, rationals `p/q` or `$placeholders` that stand for one. The first reward model gives the
// reward: a choice earns its state's reward plus its own. Errors name the file and the line.
#pragma once

#include "gdcbf/tabular/state_labels.hpp"

#include <cstddef>
#include <iosfwd>
#include <string>
#include <string_view>

namespace gdcbf::tabular {

LabelledModel parse_drn(std::string_view text, const std::string& source);
LabelledModel read_drn(const std::string& path);

namespace detail {
// As read_drn, which reads a file of 1 MiB or more in pieces of 256 KiB as it parses. Tests read small
// files so, in tiny pieces, so that lines straddle pieces and outgrow them everywhere.
LabelledModel read_drn(const std::string& path, std::size_t piece_bytes, std::size_t pieces_from_bytes);
}  // namespace detail

// Writes an MDP with one reward model ("reward", as action rewards), `init` and the given labels.
void write_drn(const Model& model, const StateLabels& labels, std::ostream& out);

}  // namespace gdcbf::tabular
