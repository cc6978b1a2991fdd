// A byte range of a text file read in pieces of whole lines, into one buffer that every piece reuses:
// a large .tra is parsed while it is read, as `wc -l` reads it, rather than copied first into as much
// fresh memory as the file (the kernel clearing those pages cost more than parsing a fifth of them).
#pragma once

#include "gdcbf/tabular/file_io.hpp"
#include "text_lines.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>

namespace gdcbf::tabular {

// The readers read files of pieces_from_bytes and more in pieces of default_piece_bytes: some ten
// thousand lines, inside the L2 cache with what is made from them. Smaller files are read whole.
inline constexpr std::size_t default_piece_bytes = std::size_t(1) << 18;
inline constexpr std::size_t pieces_from_bytes = std::size_t(1) << 20;

class LinePieces {
 public:
  // Bytes [begin, end) of `file` (kept open by the caller), in pieces of about `piece_bytes`.
  LinePieces(const OpenedFile& file, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes);

  // The next piece: whole lines ending in '\n', but for the range's last line, which may lack it. A
  // line longer than a piece makes the buffer grow to hold it. False once the range is read (or the
  // file ends early, as a file that shrank meanwhile does). The piece stays valid until the next call.
  bool next(std::string_view& piece);

  // Where in the file a byte of the last piece is, and where the range starts.
  std::uint64_t offset_of(const char* byte) const { return piece_offset_ + std::uint64_t(byte - buffer_.get()); }
  std::uint64_t range_begin() const { return begin_; }

 private:
  const OpenedFile* file_;
  std::uint64_t begin_;
  std::uint64_t at_, end_;        // the range's part not read yet
  std::uint64_t piece_offset_;    // the file offset of buffer_[0]
  std::unique_ptr<char[]> buffer_;
  std::size_t capacity_, kept_begin_ = 0, kept_end_ = 0;  // the partial line after the last piece
};

// A reader's text: a view of text in memory (one piece), or a range of a file read in pieces.
class TextPieces {
 public:
  explicit TextPieces(std::string_view text) : text_(text), text_begin_(text.data()) {}
  explicit TextPieces(LinePieces pieces) : pieces_(std::move(pieces)) {}
  bool next(std::string_view& piece) {
    if (pieces_) return pieces_->next(piece);
    if (text_.empty()) return false;
    piece = std::exchange(text_, std::string_view{});
    return true;
  }
  // Where in the file a byte of the last piece is (a range of a file only).
  std::uint64_t offset_of(const char* byte) const { return pieces_->offset_of(byte); }
  // Where a byte of the last piece is from the start of the text, or of the file's range.
  std::uint64_t offset_in_range(const char* byte) const {
    return pieces_ ? pieces_->offset_of(byte) - pieces_->range_begin() : std::uint64_t(byte - text_begin_);
  }

 private:
  std::string_view text_;
  const char* text_begin_ = nullptr;
  std::optional<LinePieces> pieces_;
};

// TextLines over text in pieces, for a reader that keeps no view of a line once it has read the next:
// the same line numbers, and the checked helpers fail through the current piece's TextLines.
class PieceLines {
 public:
  // `lines_before`: the lines of the file before the pieces.
  PieceLines(TextPieces pieces, std::string source, std::size_t lines_before = 0)
      : pieces_(std::move(pieces)), lines_({}, std::move(source), lines_before) {}

  bool next(std::string_view& line) {
    while (!lines_.next(line)) {
      if (!pieces_.next(piece_)) return false;
      lines_ = TextLines(piece_, lines_.source(), lines_.line_number());
    }
    return true;
  }
  bool next_content(std::string_view& line, std::string_view comment) {
    while (next(line))
      if (!line.empty() && !line.starts_with(comment)) return true;
    return false;
  }

  operator const TextLines&() const { return lines_; }  // NOLINT(google-explicit-constructor): for the helpers
  std::size_t line_number() const { return lines_.line_number(); }
  const std::string& source() const { return lines_.source(); }
  std::string where() const { return lines_.where(); }
  [[noreturn]] void fail(const std::string& problem) const { lines_.fail(problem); }
  // Where in the file the line after the last one read starts (a range of a file only, once a line is read).
  std::uint64_t offset_of_next_line() const { return pieces_.offset_of(next_line_start()); }
  // The same from the start of the text, or of the file's range: for text in memory too.
  std::uint64_t range_offset_of_next_line() const { return pieces_.offset_in_range(next_line_start()); }

 private:
  const char* next_line_start() const {
    const std::string_view rest = lines_.rest();
    return rest.empty() ? piece_.data() + piece_.size() : rest.data();
  }

  TextPieces pieces_;
  std::string_view piece_;  // the current piece
  TextLines lines_;
};

// The offset just after the first '\n' at or after `from` in [from, end), or `end` when there is none
// or it is the range's last byte: where a second parser can start on the same file.
std::uint64_t line_start_after(const OpenedFile& file, std::uint64_t from, std::uint64_t end);

// A text a reader may cut in two parts, each read on its own thread: text in memory, or bytes
// [begin, end) of a file, read in pieces. Offsets count from the text's first byte.
class TextRange {
 public:
  // `lines_before`: the file's lines before the text. Text in memory may be cut from 1 MiB on (not
  // smaller: the fuzzer reads thousands of files a second), a file's range always (the readers read
  // small files whole).
  TextRange(std::string_view text, std::size_t lines_before);
  TextRange(const OpenedFile& file, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes, std::size_t lines_before);

  std::uint64_t size() const { return size_; }
  std::size_t lines_before() const { return lines_before_; }
  bool may_cut() const { return may_cut_; }
  // Bytes [from, to) of the text.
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

}  // namespace gdcbf::tabular
