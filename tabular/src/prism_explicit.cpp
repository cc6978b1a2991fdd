#include "gdcbf/tabular/prism_explicit.hpp"

#include "gdcbf/core/block_output.hpp"
#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/tabular/model_builder.hpp"
#include "line_pieces.hpp"
#include "pending_choice.hpp"
#include "text_lines.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <thread>
#include <unordered_map>
#include <utility>
#include <optional>
#include <filesystem>
#include <ostream>

namespace gdcbf::tabular {
namespace {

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

struct TraHeader {
  Index states = 0;
  std::size_t choices = 0, transitions = 0;
  bool nondeterministic = true;
};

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

// One row of a .tra as the parsing thread hands it to the building one.
struct TraRow {
  Index src = 0, dst = 0;
  std::size_t choice = 0;
  double probability = 0.0;
  const std::string* action = nullptr;  // none given: nullptr
  std::size_t line = 0;
};

// The action names one parser met, each kept once: rows point at them, since the text they came from
// is overwritten by the file's next piece. The building thread reads them through those pointers
// only, never this table, which the parser keeps adding to meanwhile (a deque's elements stay put).
class ActionNames {
 public:
  const std::string* intern(std::string_view text) {
    if (text.empty()) return nullptr;
    // Rows repeat their choice's action, and choices often alternate between two.
    for (const std::string* recent : recent_)
      if (recent && same_text(text, *recent)) return recent;
    auto it = index_.find(text);
    if (it == index_.end()) {
      const std::string& name = names_.emplace_back(text);
      it = index_.emplace(name, &name).first;
    }
    recent_[1] = recent_[0];
    recent_[0] = it->second;
    return it->second;
  }

 private:
  std::deque<std::string> names_;
  std::unordered_map<std::string_view, const std::string*> index_;
  const std::string* recent_[2] = {nullptr, nullptr};
};

// Rows go from the thread that parses them to the one that builds the model in blocks, at most a few
// in flight. A block may end with the exception the parser met on the row after its last one: the
// builder rethrows it once it has checked every row before it, so that the error reported is the
// first in file order, exactly as a single pass finds it.
struct TraBlock {
  std::vector<TraRow> rows;
  std::exception_ptr error;
  std::size_t error_line = 0;  // the line `error` names
  std::size_t end_line = 0;    // in the last block, the last line of the text parsed
  bool last = false;
};

class TraPipe {
 public:
  explicit TraPipe(std::size_t capacity) : capacity_(capacity) {}
  // Blocks until there is room; false once the builder has stopped listening.
  bool put(TraBlock&& block) {
    std::unique_lock lock(mutex_);
    room_.wait(lock, [&] { return stopped_ || queue_.size() < capacity_; });
    if (stopped_) return false;
    queue_.push_back(std::move(block));
    ready_.notify_one();
    return true;
  }
  TraBlock take() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [&] { return !queue_.empty(); });
    TraBlock block = std::move(queue_.front());
    queue_.pop_front();
    room_.notify_one();
    return block;
  }
  void stop() {
    const std::lock_guard lock(mutex_);
    stopped_ = true;
    room_.notify_all();
  }
  // Emptied row buffers go back to the parser: a fresh block for every block of rows cost thousands
  // of page faults (memory the allocator had just returned to the system).
  void recycle(std::vector<TraRow>&& rows) {
    rows.clear();
    const std::lock_guard lock(mutex_);
    spare_.push_back(std::move(rows));
  }
  std::vector<TraRow> spare_rows(std::size_t reserve) {
    {
      const std::lock_guard lock(mutex_);
      if (!spare_.empty()) {
        std::vector<TraRow> rows = std::move(spare_.back());
        spare_.pop_back();
        return rows;
      }
    }
    std::vector<TraRow> rows;
    rows.reserve(reserve);
    return rows;
  }

 private:
  std::size_t capacity_;
  std::vector<std::vector<TraRow>> spare_;
  std::deque<TraBlock> queue_;
  std::mutex mutex_;
  std::condition_variable room_, ready_;
  bool stopped_ = false;
};

// The parsing half: every content line of the rows into blocks of TraRow, the checked helpers taking
// over from the fast path wherever a row is not plain numbers (so that they name the problem).
// `lines_before`: the lines of the file before `text`.
void parse_tra_rows(TextPieces& text, const std::string& path, std::size_t lines_before, bool nondeterministic,
                    ActionNames& actions, TraPipe& pipe) {
  constexpr std::size_t rows_per_block = 1 << 15;  // 1.3 MB: on huge pages (huge_page_new.cpp)
  TraBlock block;
  block.rows = pipe.spare_rows(rows_per_block);
  TextLines lines({}, path, lines_before);
  RepeatedProbability probability_field;
  try {
    for (std::string_view piece; text.next(piece);) {
      lines = TextLines(piece, path, lines.line_number());
      for (;;) {
        // Fields go to scalar locals and the row is stored once, from registers: a row assembled in
        // memory field by field and then copied whole waits on those stores (store forwarding), which
        // was most of the parser's time.
        Index src = 0, dst = 0;
        std::size_t k = 0;
        double probability = 0.0;
        std::string_view action;
        // A plain row (numbers, one blank or more between fields, an action or none, then the line's
        // end) is parsed straight from the text, finding the line's end on the way; anything else (a
        // comment, a blank line, '\r', surplus fields, a malformed number) goes through the line reader
        // and the checked helpers below, which name the problem exactly as they always have.
        const std::string_view rest = lines.rest();
        const char* at = rest.data();
        const char* const text_end = at + rest.size();
        bool plain = at != text_end && *at >= '0' && *at <= '9' && take_field(at, text_end, src, false) &&
                     (!nondeterministic || take_field(at, text_end, k, false)) && take_field(at, text_end, dst, false) &&
                     probability_field.take(at, text_end, probability);
        if (plain) {
          const char* action_end = at;
          while (action_end != text_end && *action_end != '\n' && !is_blank(*action_end) && *action_end != '\r') ++action_end;
          plain = action_end == text_end || *action_end == '\n';
          if (plain) {
            action = std::string_view(at, static_cast<std::size_t>(action_end - at));
            lines.skip_line(action_end);
          }
        }
        if (!plain) {
          std::string_view line;
          if (!lines.next_content(line, "#")) break;
          k = 0;
          src = parse_integer<Index>(lines, next_field(line), "the source state");
          if (nondeterministic) k = parse_integer<std::size_t>(lines, next_field(line), "the choice index");
          dst = parse_integer<Index>(lines, next_field(line), "the successor state");
          probability = parse_real(lines, next_field(line), "the probability");
          action = next_field(line);
          if (!line.empty()) lines.fail(fmt::format("unexpected text after the action: '{}'", line));
        }
        block.rows.push_back(TraRow{src, dst, k, probability, actions.intern(action), lines.line_number()});
        if (block.rows.size() == rows_per_block) {
          if (!pipe.put(std::move(block))) return;
          block = TraBlock{};
          block.rows = pipe.spare_rows(rows_per_block);
        }
      }
    }
  } catch (...) {
    block.error = std::current_exception();  // the rows before the one that failed are in the block
    block.error_line = lines.line_number();
  }
  block.end_line = lines.line_number();
  block.last = true;
  pipe.put(std::move(block));
}

// A .tra's rows for read_transitions: the first half's text, from line lines_before + 1 on, and the
// second half's (empty unless `two_parsers`), from a line start after the middle of the rows; its line
// numbers count from its own start until the first half's end is known.
struct TraRows {
  TextPieces first, second;
  std::size_t lines_before = 0;
  bool threads = false, two_parsers = false;
};

// Files of 1 MiB and more are parsed on other threads than the one that builds: not smaller ones (the
// fuzzer reads thousands of them a second), and by two parsers where there are two cores.
constexpr std::size_t threaded_bytes = std::size_t(1) << 20;
bool two_cores() { return std::thread::hardware_concurrency() >= 2; }

// The rows of `text` after the header, which `lines` has read.
TraRows rows_in_memory(const TextLines& lines, std::size_t text_bytes) {
  const std::string_view rows = lines.rest();
  const bool threads = text_bytes >= threaded_bytes;
  std::size_t split = std::string_view::npos;
  if (threads && two_cores()) {
    const std::size_t newline = rows.find('\n', rows.size() / 2);
    if (newline != std::string_view::npos && newline + 1 != rows.size()) split = newline + 1;
  }
  const bool two_parsers = split != std::string_view::npos;
  return TraRows{TextPieces(rows.substr(0, two_parsers ? split : rows.size())),
                 TextPieces(two_parsers ? rows.substr(split) : std::string_view{}), lines.line_number(), threads,
                 two_parsers};
}

// The rows of a .tra. Parsing the rows takes about twice as long as building the model from them, so
// on large files two threads parse (one the first half of the rows, one the second, holding its rows
// until the builder reaches them) while this one builds; the result, and the error of a bad file, are
// those of one pass (bench/io_bench.cpp measures it).
Model read_transitions(TraRows& rows, const std::string& path, const TraHeader& header, StateNames&& names,
                       const StateLabels& labels) {
  const Index n = header.states;
  std::vector<std::uint8_t> initial(n, 0);
  if (const auto* init = labels.find("init"))
    for (Index s : *init) initial[s] = 1;

  ModelBuilder builder(std::filesystem::path(path).stem().string());
  builder.reserve(n, header.choices, header.transitions);
  detail::PendingChoice pending;
  Index state = 0;
  std::size_t choice = 0, transitions = 0;
  bool any = false;
  // Whether the choice's first row left its action out: the choice is then named a<k>, and later rows
  // without an action match without formatting that name again.
  bool choice_unnamed = false;

  // Small files are parsed first and then built, on this thread.
  const bool threads = rows.threads, two_parsers = rows.two_parsers;
  ActionNames first_actions, second_actions;  // outlive the parsers and every row that points into them
  TraPipe first(threads ? 4 : std::numeric_limits<std::size_t>::max());
  TraPipe second(std::numeric_limits<std::size_t>::max());
  std::thread first_parser, second_parser;
  const bool nondeterministic = header.nondeterministic;
  if (two_parsers)
    second_parser = std::thread([&] { parse_tra_rows(rows.second, path, 0, nondeterministic, second_actions, second); });
  const auto parse_first = [&] { parse_tra_rows(rows.first, path, rows.lines_before, nondeterministic, first_actions, first); };
  if (threads) first_parser = std::thread(parse_first);
  else parse_first();
  // Whatever ends the building (an error included), the parsers are told to stop and are waited for.
  struct Join {
    TraPipe& pipe;
    std::thread& thread;
    ~Join() {
      pipe.stop();
      if (thread.joinable()) thread.join();
    }
  } join_first{first, first_parser}, join_second{second, second_parser};

  TraPipe* source = &first;
  std::size_t line_offset = 0;  // added to the line numbers of the rows from `source`
  for (bool last = false; !last;) {
    TraBlock block = source->take();
    last = block.last;
    for (const TraRow& row : block.rows) {
      const std::size_t line = row.line + line_offset;
      const auto fail = [&](std::string problem) { throw InputError(path, line_position(line), std::move(problem)); };
      const Index src = row.src;
      const std::size_t k = row.choice;
      const std::string_view action = row.action ? std::string_view(*row.action) : std::string_view{};
      if (src >= n) fail(fmt::format("state {} is not in the model (the header says {} states)", src, n));
      const bool same_choice = any && src == state && k == choice;
      if (!same_choice) {
        const bool next_choice = any && src == state && k == choice + 1;
        const bool next_state = (!any && src == 0) || (any && src == state + 1);
        if (!next_choice && !(next_state && k == 0)) {
          if (any && (src < state || (src == state && k < choice))) fail("rows must be sorted by state, then choice");
          fail(fmt::format("expected state {} choice {} or state {} choice 0 (every state needs a choice, "
                           "choices count up from 0), got state {} choice {}",
                           state, choice + 1, any ? state + 1 : 0, src, k));
        }
        pending.close(builder, path);
        if (next_state) {
          builder.add_state({}, initial[src] != 0);  // the names, if any, are handed over whole below
          state = src;
        }
        choice = k;
        any = true;
        choice_unnamed = action.empty();
        if (action.empty()) pending.start(unnamed_action(k), line);
        else pending.start(action, line);
      } else if (!same_text(action, pending.action()) &&
                 !(action.empty() && (choice_unnamed || pending.action() == unnamed_action(k)))) {
        fail(fmt::format("action '{}' differs from '{}' given earlier for this choice", action, pending.action()));
      }
      pending.add(path, line, row.dst, n, row.probability);
      ++transitions;
    }
    if (block.error) {
      if (source == &first) std::rethrow_exception(block.error);
      try {
        std::rethrow_exception(block.error);
      } catch (const InputError& e) {  // the second half's parser named its own line number
        throw InputError(e.source(), line_position(block.error_line + line_offset), e.problem());
      }
    }
    source->recycle(std::move(block.rows));  // the second parser may still be making blocks
    if (last && source == &first && two_parsers) {
      source = &second;
      line_offset = block.end_line;
      last = false;
    }
  }
  pending.close(builder, path);
  if (builder.num_states() != n)
    throw InputError(path, "", fmt::format("the header says {} states but rows stop at state {} (every state needs a choice)",
                                           n, builder.num_states()));
  if (!names.empty()) builder.set_state_names(std::move(names));
  Model model = builder.finish(path);
  if (model.num_choices() != header.choices || transitions != header.transitions)
    throw InputError(path, "line 1", fmt::format("the header says {} choices and {} transitions, the rows have {} and {}",
                                                 header.choices, header.transitions, model.num_choices(), transitions));
  return model;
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

LabelledModel parse_after_header(const PrismTexts& files, const TraHeader& header, TraRows& rows,
                                 std::optional<StaPieces> sta_pieces) {
  LabelledModel result;
  const Index n = header.states;
  const auto path_of = [&](std::string_view extension) { return sibling(files.tra_path, extension); };
  if (files.sta) sta_pieces.emplace(StaPieces{PieceLines(TextPieces(*files.sta), path_of(".sta")), files.sta->size()});
  StateNames names;
  if (sta_pieces) names = read_state_names(sta_pieces->lines, sta_pieces->bytes, n, result.state_variables);
  if (files.lab) result.labels = read_labels(*files.lab, path_of(".lab"), n);
  result.model = read_transitions(rows, files.tra_path, header, std::move(names), result.labels);
  // The builder has validated the model; only rewards added from files need checking again.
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
  TraRows rows = rows_in_memory(lines, files.tra.size());
  return parse_after_header(files, header, rows, std::move(sta_pieces));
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

  // A large .tra is parsed as it is read, in pieces: the header from the first ones, then each half of
  // the rows by its own parser.
  const std::uint64_t size = tra.size();
  PieceLines head(TextPieces(LinePieces(tra, 0, size, piece_bytes)), tra_path);
  std::string_view line;
  if (!head.next_content(line, "#")) head.fail(fmt::format("empty file, expected the header `{}`", tra_header));
  const TraHeader header = parse_header(head, line, tra_header);
  const std::uint64_t rows_begin = head.offset_of_next_line();
  const std::uint64_t split = two_cores() ? line_start_after(tra, rows_begin + (size - rows_begin) / 2, size) : size;
  TraRows rows{TextPieces(LinePieces(tra, rows_begin, split, piece_bytes)), TextPieces(LinePieces(tra, split, size, piece_bytes)),
               head.line_number(), true, split < size};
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
