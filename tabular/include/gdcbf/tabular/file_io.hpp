// The exact engine's file readers' helpers: checked opens, full reads (also at an offset, from several
// threads), and whole model files on huge pages. Small files and atomic writes are core's
// (core/text_file.hpp, core/atomic_file.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace gdcbf::tabular {

// An open file for reading, checked: errors name the path ("cannot open: <reason>", a directory too).
class OpenedFile {
 public:
  explicit OpenedFile(const std::string& path);
  OpenedFile(const OpenedFile&) = delete;
  OpenedFile& operator=(const OpenedFile&) = delete;
  ~OpenedFile();
  int descriptor() const { return fd_; }
  bool regular() const { return regular_; }
  std::size_t size() const { return size_; }  // of a regular file when opened
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  bool regular_ = false;
  std::size_t size_ = 0;
};

// Up to `capacity` bytes, fewer only at the end of the file: from the file's position (read(2)), or
// from `offset` (pread(2), which several threads may do at once). Errors name the path ("read error:
// <reason>").
std::size_t read_fully(const OpenedFile& file, char* into, std::size_t capacity);
std::size_t read_fully_at(const OpenedFile& file, char* into, std::size_t capacity, std::uint64_t offset);

// A whole file's bytes for the parsers, read with read(2): a regular file of 2 MiB and more into one
// buffer on transparent huge pages, anything smaller or not regular (a pipe, /dev/stdin) into a string.
// Not mapped: on this project's virtual machines each 4 KiB page a mapping (or a fresh buffer) touches
// costs about 18 us, so mapping a 66 MB file took twice as long as copying it into 2 MiB pages (71 against
// 35 ms, newlines counted). Errors name the path: "cannot open: <reason>", "read error: <reason>".
class FileText {
 public:
  explicit FileText(const std::string& path);
  explicit FileText(const OpenedFile& file);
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


}  // namespace gdcbf::tabular
