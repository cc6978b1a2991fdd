// A byte range of a text file read in pieces of whole lines, into one buffer that every piece reuses:
// a large .tra is parsed while it is read, as `wc -l` reads it, rather than copied first into as much
// fresh memory as the file (the kernel clearing those pages cost more than parsing a fifth of them).
#pragma once

#include "gdcbf/tabular/file_io.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string_view>

namespace gdcbf::tabular {

class LinePieces {
 public:
  // Bytes [begin, end) of `file` (kept open by the caller), in pieces of about `piece_bytes`.
  LinePieces(const OpenedFile& file, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes);

  // The next piece: whole lines ending in '\n', but for the range's last line, which may lack it. A
  // line longer than a piece makes the buffer grow to hold it. False once the range is read (or the
  // file ends early, as a file that shrank meanwhile does). The piece stays valid until the next call.
  bool next(std::string_view& piece);

  // Where in the file a byte of the last piece is.
  std::uint64_t offset_of(const char* byte) const { return piece_offset_ + std::uint64_t(byte - buffer_.get()); }

 private:
  const OpenedFile* file_;
  std::uint64_t at_, end_;        // the range's part not read yet
  std::uint64_t piece_offset_;    // the file offset of buffer_[0]
  std::unique_ptr<char[]> buffer_;
  std::size_t capacity_, kept_begin_ = 0, kept_end_ = 0;  // the partial line after the last piece
};

// The offset just after the first '\n' at or after `from` in [from, end), or `end` when there is none
// or it is the range's last byte: where a second parser can start on the same file.
std::uint64_t line_start_after(const OpenedFile& file, std::uint64_t from, std::uint64_t end);

}  // namespace gdcbf::tabular
