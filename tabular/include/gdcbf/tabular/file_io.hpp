// Small file helpers shared by the readers and writers: whole-file reads with a clear error, and
// atomic writes (core's: temporary file, flushed, then renamed) so that a failure never leaves half a
// file behind.
#pragma once

#include "gdcbf/core/atomic_file.hpp"

#include <cstddef>
#include <string>
#include <string_view>

namespace gdcbf::tabular {

// A whole file's bytes for the parsers, read with read(2): a regular file of 2 MiB and more into one
// buffer on transparent huge pages, anything smaller or not regular (a pipe, /dev/stdin) into a string.
// Not mapped: on this project's virtual machines each 4 KiB page a mapping (or a fresh buffer) touches
// costs about 18 us, so mapping a 66 MB file took twice as long as copying it into 2 MiB pages (71 against
// 35 ms, newlines counted). Errors name the path: "cannot open: <reason>", "read error: <reason>".
class FileText {
 public:
  explicit FileText(const std::string& path);
  FileText(FileText&& other) noexcept;
  FileText& operator=(FileText&&) = delete;
  FileText(const FileText&) = delete;
  ~FileText();
  std::string_view text() const { return {data_, size_}; }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  char* buffer_ = nullptr;  // std::aligned_alloc'ed, for large regular files
  std::string copy_;
};

std::string read_text_file(const std::string& path);
using gdcbf::write_file_atomically;

}  // namespace gdcbf::tabular
