// The rows of a PRISM .tra after its header, into a Model: on two cores a large file's rows are cut in
// two parts at a state's first row, and each part is parsed and built on its own thread, the parts
// joined at the end. The model, and the first error in file order with its line, are those of one
// pass over the rows. Private to the PRISM reader (prism_explicit.cpp).
#pragma once

#include "gdcbf/tabular/file_io.hpp"
#include "gdcbf/tabular/model.hpp"
#include "gdcbf/tabular/state_labels.hpp"
#include "line_pieces.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace gdcbf::tabular::detail {

struct TraHeader {
  Index states = 0;
  std::size_t choices = 0, transitions = 0;
  bool nondeterministic = true;  // a choice column (MDP), or none (DTMC: one choice per state)
};

// Where a .tra's rows are: text in memory, or bytes [begin, end) of a file, read in pieces. Offsets
// count from the rows' first byte.
class TraRowsText {
 public:
  // `lines_before`: the file's lines before the rows (the header's, and comments before it). Rows in
  // memory are cut in two parts from 1 MiB on (not smaller ones: the fuzzer reads thousands of files a
  // second), a file's rows read in pieces always (the caller reads small files whole).
  TraRowsText(std::string_view text, std::size_t lines_before);
  TraRowsText(const OpenedFile& file, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes,
              std::size_t lines_before);

  std::uint64_t size() const { return size_; }
  std::size_t lines_before() const { return lines_before_; }
  bool may_cut() const { return may_cut_; }
  // Bytes [from, to) of the rows.
  TextPieces pieces(std::uint64_t from, std::uint64_t to) const;
  // Just after the first '\n' at or after `from`, or size() when there is none before the last byte.
  std::uint64_t line_start_after(std::uint64_t from) const;

 private:
  std::string_view text_;
  const OpenedFile* file_ = nullptr;
  std::uint64_t begin_ = 0, size_ = 0;
  std::size_t piece_bytes_ = 0, lines_before_ = 0;
  bool may_cut_ = false;
};

// The model of the rows (named after the .tra's stem), with `names` (empty: every state's default)
// and the initial states of `labels`' "init"; errors name `path` and the line.
Model read_tra_rows(const TraRowsText& rows, const std::string& path, const TraHeader& header, StateNames&& names,
                    const StateLabels& labels);

}  // namespace gdcbf::tabular::detail
