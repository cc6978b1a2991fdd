#include "line_pieces.hpp"

#include <algorithm>
#include <cstring>

namespace gdcbf::tabular {

LinePieces::LinePieces(const OpenedFile& file, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes)
    : file_(&file), begin_(begin), at_(begin), end_(std::max(begin, end)), piece_offset_(begin),
      buffer_(std::make_unique_for_overwrite<char[]>(std::max<std::size_t>(piece_bytes, 1))),
      capacity_(std::max<std::size_t>(piece_bytes, 1)) {}

bool LinePieces::next(std::string_view& piece) {
  // The partial line the last piece left goes to the front, and the rest of the buffer is filled.
  const std::size_t kept = kept_end_ - kept_begin_;
  piece_offset_ = at_ - kept;
  if (kept > 0 && kept_begin_ > 0) std::memmove(buffer_.get(), buffer_.get() + kept_begin_, kept);
  std::size_t filled = kept;
  kept_begin_ = kept_end_ = 0;
  for (;;) {
    if (at_ < end_ && filled < capacity_) {
      const std::size_t want = std::size_t(std::min<std::uint64_t>(capacity_ - filled, end_ - at_));
      const std::size_t got = read_fully_at(*file_, buffer_.get() + filled, want, at_);
      at_ += got;
      filled += got;
      if (got < want) end_ = at_;  // the file is shorter than it was
    }
    if (filled == 0) return false;
    if (at_ == end_) {  // the range's last line, '\n' or not
      piece = std::string_view(buffer_.get(), filled);
      return true;
    }
    const char* const begin = buffer_.get();
    const char* last_newline = nullptr;
    for (const char* p = begin + filled; p != begin;)
      if (*--p == '\n') {
        last_newline = p;
        break;
      }
    if (last_newline) {
      const std::size_t length = std::size_t(last_newline - begin) + 1;
      kept_begin_ = length;
      kept_end_ = filled;
      piece = std::string_view(begin, length);
      return true;
    }
    // One line fills the buffer: twice the room, the line kept.
    auto larger = std::make_unique_for_overwrite<char[]>(capacity_ * 2);
    std::memcpy(larger.get(), buffer_.get(), filled);
    buffer_ = std::move(larger);
    capacity_ *= 2;
  }
}

std::uint64_t line_start_after(const OpenedFile& file, std::uint64_t from, std::uint64_t end) {
  char block[1 << 12];
  for (std::uint64_t at = from; at < end;) {
    const std::size_t want = std::size_t(std::min<std::uint64_t>(sizeof block, end - at));
    const std::size_t got = read_fully_at(file, block, want, at);
    if (const void* newline = std::memchr(block, '\n', got)) {
      const std::uint64_t start = at + std::uint64_t(static_cast<const char*>(newline) - block) + 1;
      return std::min(start, end);
    }
    if (got < want) break;
    at += got;
  }
  return end;
}

TextRange::TextRange(std::string_view text, std::size_t lines_before)
    : text_(text), size_(text.size()), lines_before_(lines_before), may_cut_(text.size() >= (std::size_t(1) << 20)) {}

TextRange::TextRange(const OpenedFile& file, std::uint64_t begin, std::uint64_t end, std::size_t piece_bytes,
                     std::size_t lines_before)
    : file_(&file), begin_(begin), size_(end - begin), piece_bytes_(piece_bytes), lines_before_(lines_before), may_cut_(true) {}

TextPieces TextRange::pieces(std::uint64_t from, std::uint64_t to) const {
  if (!file_) return TextPieces(text_.substr(std::size_t(from), std::size_t(to - from)));
  return TextPieces(LinePieces(*file_, begin_ + from, begin_ + to, piece_bytes_));
}

std::uint64_t TextRange::line_start_after(std::uint64_t from) const {
  if (file_) return tabular::line_start_after(*file_, begin_ + from, begin_ + size_) - begin_;
  const std::size_t newline = text_.find('\n', std::size_t(from));
  return newline == std::string_view::npos || newline + 1 >= text_.size() ? size_ : newline + 1;
}

}  // namespace gdcbf::tabular
