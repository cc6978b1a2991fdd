#include "gdcbf/tabular/prism_explicit.hpp"

#include "gdcbf/core/block_output.hpp"
#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "line_pieces.hpp"
#include "text_lines.hpp"
#include "tra_rows.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <utility>
#include <optional>
#include <filesystem>
#include <ostream>

namespace gdcbf::tabular {
namespace {

using detail::TraHeader;

std::string sibling(const std::string& tra_path, std::string_view extension) {
  return std::filesystem::path(tra_path).replace_extension(extension).string();
}

bool exists(const std::string& path) { return std::filesystem::exists(path); }

// `12: rest` lines of .sta and .lab: the state index (checked against the .tra's count) and the rest.
std::pair<Index, std::string_view> split_state_prefix(const TextLines& lines, std::string_view line, Index num_states,
                                                      std::string_view expected) {
  const auto colon = line.find(':');
  if (colon == std::string_view::npos) lines.fail(fmt::format("expected `{}`, got '{}'", expected, line));
  const auto s = parse_integer<Index>(lines, trim(line.substr(0, colon)), "a state index");
  if (s >= num_states) lines.fail(fmt::format("state {} is not in the model (the .tra has {} states)", s, num_states));
  return {s, trim(line.substr(colon + 1))};
}

// .sta: the header names the variables, every row gives one state's values: `12:(3,0,true)`. The
// values are copied, so the text may come in pieces; `text_bytes` bounds the names' text.
StateNames read_state_names(PieceLines& lines, std::size_t text_bytes, Index num_states, std::string& variables) {
  const std::string& path = lines.source();
  std::string_view line;
  if (!lines.next_content(line, "#")) lines.fail("empty file, expected the variables line `(x,y,...)`");
  if (!line.starts_with('(') || !line.ends_with(')'))
    lines.fail(fmt::format("expected the variables line `(x,y,...)`, got '{}'", line));
  variables = std::string(line);
  StateNames names;
  names.reserve(num_states);
  for (Index s = 0; s < num_states; ++s) names.push_back({});
  names.reserve_text(text_bytes);  // the names are part of the text
  std::vector<std::uint8_t> seen(num_states, 0);
  while (lines.next_content(line, "#")) {
    const auto [s, values] = split_state_prefix(lines, line, num_states, "state:(values)");
    if (seen[s]) lines.fail(fmt::format("state {} is listed twice", s));
    seen[s] = 1;
    names.set(s, values);
  }
  for (Index s = 0; s < num_states; ++s)
    if (!seen[s]) throw InputError(path, "", fmt::format("state {} has no values (the .tra has {} states)", s, num_states));
  return names;
}

// .lab: `0="init" 1="deadlock" 2="goal"` then `5: 0 2` lines.
StateLabels read_labels(std::string_view text, const std::string& path, Index num_states) {
  TextLines lines(text, path);
  std::string_view line;
  StateLabels labels;
  if (!lines.next_content(line, "#")) return labels;
  std::vector<std::size_t> label_of_id;
  for (std::string_view rest = line; !trim(rest).empty();) {
    rest = trim(rest);
    const auto equals = rest.find("=\"");
    if (equals == std::string_view::npos) lines.fail(fmt::format("expected `id=\"name\"`, got '{}'", rest));
    const auto id = parse_integer<std::size_t>(lines, rest.substr(0, equals), "a label id");
    const auto close = rest.find('"', equals + 2);
    if (close == std::string_view::npos) lines.fail("unterminated label name");
    if (id != label_of_id.size()) lines.fail(fmt::format("label ids must count up from 0; expected {}, got {}", label_of_id.size(), id));
    label_of_id.push_back(labels.index(rest.substr(equals + 2, close - equals - 2)));
    rest = rest.substr(close + 1);
  }
  while (lines.next_content(line, "#")) {
    auto [s, ids] = split_state_prefix(lines, line, num_states, "state: label ids");
    while (!ids.empty()) {
      const auto id = parse_integer<std::size_t>(lines, next_field(ids), "a label id");
      if (id >= label_of_id.size()) lines.fail(fmt::format("label id {} is not declared on the first line", id));
      auto& members = labels.states[label_of_id[id]];
      if (!members.empty() && members.back() >= s) lines.fail("states must appear in increasing order, each once");
      members.push_back(s);
    }
  }
  return labels;
}

constexpr std::string_view tra_header = "states choices transitions";

// The header `line`, which `lines` has just read.
TraHeader parse_header(const TextLines& lines, std::string_view line, std::string_view what) {
  TraHeader header;
  const auto a = next_field(line), b = next_field(line), c = next_field(line);
  if (!next_field(line).empty() || b.empty()) lines.fail(fmt::format("expected the header `{}`", what));
  const auto states = parse_integer<std::uint64_t>(lines, a, "the number of states");
  if (c.empty()) {
    header.nondeterministic = false;
    header.transitions = parse_integer<std::size_t>(lines, b, "the number of transitions");
    header.choices = states;
  } else {
    header.choices = parse_integer<std::size_t>(lines, b, "the number of choices");
    header.transitions = parse_integer<std::size_t>(lines, c, "the number of transitions");
  }
  if (states == 0) lines.fail("the model has no states");
  check_model_size(double(states), double(header.choices), double(header.transitions), lines.source(),
                   fmt::format("line {}", lines.line_number()));
  header.states = Index(states);
  return header;
}

TraHeader read_header(TextLines& lines, std::string_view what) {
  std::string_view line;
  if (!lines.next_content(line, "#")) lines.fail(fmt::format("empty file, expected the header `{}`", what));
  return parse_header(lines, line, what);
}

// .srew: `states nonzero` then `state reward`; added to every choice of the state.
void add_state_rewards(std::string_view text, const std::string& path, Model& model) {
  TextLines lines(text, path);
  std::string_view line;
  if (!lines.next_content(line, "#")) lines.fail("empty file, expected the header `states nonzero`");
  const auto states = parse_integer<std::size_t>(lines, next_field(line), "the number of states");
  if (states != model.num_states())
    lines.fail(fmt::format("the header says {} states, the .tra has {}", states, model.num_states()));
  while (lines.next_content(line, "#")) {
    const auto s = parse_integer<Index>(lines, next_field(line), "a state index");
    const double r = parse_real(lines, next_field(line), "the reward");
    if (s >= model.num_states()) lines.fail(fmt::format("state {} is not in the model", s));
    for (Index c = model.first_choice(s); c < model.end_choice(s); ++c) model.reward[c] += r;
  }
}

// .trew: `states choices transitions` then `src choice dst reward`. A choice whose rows all carry one
// value (PRISM's state-action rewards repeat it on every transition) earns that value exactly; other
// choices earn their transition rewards weighted by the probabilities.
void add_transition_rewards(std::string_view text, const std::string& path, Model& model) {
  TextLines lines(text, path);
  const TraHeader header = read_header(lines, tra_header);
  if (header.states != model.num_states())
    throw InputError(path, "line 1", fmt::format("the header says {} states, the .tra has {}", header.states, model.num_states()));
  const std::size_t nc = model.num_choices();
  std::vector<double> first(nc, 0.0), weighted(nc, 0.0);
  std::vector<Index> rows(nc, 0);
  std::vector<std::uint8_t> uniform(nc, 1);
  std::string_view line;
  while (lines.next_content(line, "#")) {
    const auto s = parse_integer<Index>(lines, next_field(line), "the source state");
    const auto k = header.nondeterministic ? parse_integer<Index>(lines, next_field(line), "the choice index") : 0;
    const auto dst = parse_integer<Index>(lines, next_field(line), "the successor state");
    const double r = parse_real(lines, next_field(line), "the reward");
    if (s >= model.num_states()) lines.fail(fmt::format("state {} is not in the model", s));
    if (k >= model.end_choice(s) - model.first_choice(s)) lines.fail(fmt::format("state {} has no choice {}", s, k));
    const Index c = model.first_choice(s) + k;
    const auto successors = model.successors(c);
    const auto it = std::find(successors.begin(), successors.end(), dst);
    if (it == successors.end()) lines.fail(fmt::format("state {} choice {} has no transition to {}", s, k, dst));
    if (rows[c] == 0) first[c] = r;
    uniform[c] = uniform[c] && r == first[c];
    ++rows[c];
    weighted[c] += r * model.probabilities(c)[static_cast<std::size_t>(it - successors.begin())];
  }
  for (Index c = 0; c < nc; ++c) {
    if (rows[c] == 0) continue;
    const bool every_row_same = uniform[c] && rows[c] == model.end_transition(c) - model.first_transition(c);
    model.reward[c] += every_row_same ? first[c] : weighted[c];
  }
}

// Action names PRISM can read back: identifiers without blanks.
bool writable_action(const std::string& name) {
  return !name.empty() && name.find_first_of(" \t\r\n") == std::string::npos;
}

// The rest of one model's files once the .tra's header is read (files.tra itself is not read again).
// A large .sta comes as `sta_pieces` rather than as files.sta.
struct StaPieces {
  PieceLines lines;
  std::size_t bytes;
};

LabelledModel parse_after_header(const PrismTexts& files, const TraHeader& header, const TextRange& rows,
                                 std::optional<StaPieces> sta_pieces) {
  LabelledModel result;
  const Index n = header.states;
  const auto path_of = [&](std::string_view extension) { return sibling(files.tra_path, extension); };
  if (files.sta) sta_pieces.emplace(StaPieces{PieceLines(TextPieces(*files.sta), path_of(".sta")), files.sta->size()});
  StateNames names;
  if (sta_pieces) names = read_state_names(sta_pieces->lines, sta_pieces->bytes, n, result.state_variables);
  if (files.lab) result.labels = read_labels(*files.lab, path_of(".lab"), n);
  result.model = detail::read_tra_rows(rows, files.tra_path, header, std::move(names), result.labels);
  // The rows were checked as they were read (ModelBuilder::finish_checked); rewards added from files
  // are checked with the whole model.
  if (files.srew) add_state_rewards(*files.srew, path_of(".srew"), result.model);
  if (files.trew) add_transition_rewards(*files.trew, path_of(".trew"), result.model);
  if (files.srew || files.trew) validate(result.model, files.tra_path);
  return result;
}

// A .tra whose whole text is in files.tra.
LabelledModel parse_whole_tra(const PrismTexts& files, std::optional<StaPieces> sta_pieces) {
  // The state count comes from the .tra header; the labels and names must be known before its rows.
  TextLines lines(files.tra, files.tra_path);
  const TraHeader header = read_header(lines, tra_header);
  return parse_after_header(files, header, TextRange(lines.rest(), lines.line_number()), std::move(sta_pieces));
}

}  // namespace

LabelledModel parse_prism_explicit(const PrismTexts& files) { return parse_whole_tra(files, std::nullopt); }

LabelledModel read_prism_explicit(const std::string& tra_path) {
  return detail::read_prism_explicit(tra_path, default_piece_bytes, pieces_from_bytes);
}

LabelledModel detail::read_prism_explicit(const std::string& tra_path, std::size_t piece_bytes,
                                          std::size_t pieces_from_bytes) {
  PrismTexts files;
  files.tra_path = tra_path;
  const OpenedFile tra(tra_path);
  std::vector<FileText> siblings;  // kept open while the views are parsed
  siblings.reserve(4);
  const auto optional_file = [&](std::string_view extension) -> std::optional<std::string_view> {
    const std::string path = sibling(tra_path, extension);
    if (!exists(path)) return std::nullopt;
    return siblings.emplace_back(path).text();
  };
  // A large .sta (a name per state, often as large as half the .tra) is read in pieces too.
  std::optional<OpenedFile> sta;
  std::optional<StaPieces> sta_pieces;
  if (const std::string sta_path = sibling(tra_path, ".sta"); exists(sta_path)) {
    sta.emplace(sta_path);
    if (sta->regular() && sta->size() >= pieces_from_bytes)
      sta_pieces.emplace(StaPieces{PieceLines(TextPieces(LinePieces(*sta, 0, sta->size(), piece_bytes)), sta_path), sta->size()});
    else
      files.sta = siblings.emplace_back(*sta).text();
  }
  files.lab = optional_file(".lab");
  files.srew = optional_file(".srew");
  files.trew = optional_file(".trew");
  if (!tra.regular() || tra.size() < pieces_from_bytes) {
    const FileText text(tra);
    files.tra = text.text();
    return parse_whole_tra(files, std::move(sta_pieces));
  }

  // A large .tra is parsed as it is read, in pieces: the header from the first ones, then the rows.
  const std::uint64_t size = tra.size();
  PieceLines head(TextPieces(LinePieces(tra, 0, size, piece_bytes)), tra_path);
  std::string_view line;
  if (!head.next_content(line, "#")) head.fail(fmt::format("empty file, expected the header `{}`", tra_header));
  const TraHeader header = parse_header(head, line, tra_header);
  const TextRange rows(tra, head.offset_of_next_line(), size, piece_bytes, head.line_number());
  return parse_after_header(files, header, rows, std::move(sta_pieces));
}

void write_prism_explicit(const Model& m, const StateLabels& labels, const std::string& state_variables,
                          const std::string& tra_path) {
  write_file_atomically(tra_path, [&](std::ostream& out) {
    BlockOutput text(out);
    text.print("{} {} {}\n", m.num_states(), m.num_choices(), m.num_transitions());
    std::vector<std::string> suffix(m.action_names.size());  // " action", or nothing where PRISM could not read it
    for (std::size_t a = 0; a < suffix.size(); ++a)
      if (writable_action(m.action_names[a])) suffix[a] = " " + m.action_names[a];
    for (Index s = 0; s < m.num_states(); ++s)
      for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
        for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
          text.print("{} {} {} {}{}\n", s, c - m.first_choice(s), m.successor[t], m.probability[t], suffix[m.choice_action[c]]);
    text.flush();
  });

  // init and deadlock come first, as PRISM writes them; a model never has deadlocks (every state has a choice).
  StateLabels all;
  const std::size_t init = all.index("init");
  all.index("deadlock");
  for (Index s = 0; s < m.num_states(); ++s)
    if (m.initial[s]) all.states[init].push_back(s);
  for (std::size_t i = 0; i < labels.names.size(); ++i)
    if (labels.names[i] != "init" && labels.names[i] != "deadlock") all.states[all.index(labels.names[i])] = labels.states[i];
  std::vector<std::vector<std::size_t>> of_state(m.num_states());
  for (std::size_t l = 0; l < all.names.size(); ++l)
    for (Index s : all.states[l]) of_state[s].push_back(l);
  write_file_atomically(sibling(tra_path, ".lab"), [&](std::ostream& out) {
    BlockOutput text(out);
    for (std::size_t l = 0; l < all.names.size(); ++l) text.print("{}{}=\"{}\"", l ? " " : "", l, all.names[l]);
    text.write("\n");
    for (Index s = 0; s < m.num_states(); ++s)
      if (!of_state[s].empty()) text.print("{}: {}\n", s, fmt::join(of_state[s], " "));
    text.flush();
  });

  const bool has_rewards = std::any_of(m.reward.begin(), m.reward.end(), [](double r) { return r != 0.0; });
  if (has_rewards) {
    std::size_t rows = 0;
    for (Index c = 0; c < m.num_choices(); ++c)
      if (m.reward[c] != 0.0) rows += m.end_transition(c) - m.first_transition(c);
    write_file_atomically(sibling(tra_path, ".trew"), [&](std::ostream& out) {
      BlockOutput text(out);
      text.print("{} {} {}\n", m.num_states(), m.num_choices(), rows);
      for (Index s = 0; s < m.num_states(); ++s)
        for (Index c = m.first_choice(s); c < m.end_choice(s); ++c)
          if (m.reward[c] != 0.0)
            for (Index t = m.first_transition(c); t < m.end_transition(c); ++t)
              text.print("{} {} {} {}\n", s, c - m.first_choice(s), m.successor[t], m.reward[c]);
      text.flush();
    });
  }
  if (!state_variables.empty()) {
    write_file_atomically(sibling(tra_path, ".sta"), [&](std::ostream& out) {
      BlockOutput text(out);
      text.print("{}\n", state_variables);
      for (Index s = 0; s < m.num_states(); ++s) text.print("{}:{}\n", s, m.state_names[s]);
      text.flush();
    });
  }
}

}  // namespace gdcbf::tabular
