#include "gdcbf/tabular/file_io.hpp"

#include "gdcbf/core/input_error.hpp"
#include "huge_pages.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <new>

namespace gdcbf::tabular {
namespace {

[[noreturn]] void fail(const std::string& path, const char* what) {
  throw InputError(path, "", std::string(what) + std::strerror(errno));
}

}  // namespace

OpenedFile::OpenedFile(const std::string& path) : path_(path), fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
  if (fd_ < 0) fail(path, "cannot open: ");
  struct stat info {};
  if (::fstat(fd_, &info) != 0 || S_ISDIR(info.st_mode)) {
    if (S_ISDIR(info.st_mode)) errno = EISDIR;
    const int error = errno;
    ::close(fd_);
    errno = error;
    fail(path, "cannot open: ");
  }
  regular_ = S_ISREG(info.st_mode);
  size_ = regular_ ? static_cast<std::size_t>(info.st_size) : 0;
}

OpenedFile::~OpenedFile() { ::close(fd_); }

namespace {

// Up to `capacity` bytes, one system call `read_some(done)` after another (each given the bytes done so
// far), retried where a signal interrupted it, until the capacity or the file's end.
template <class ReadSome>
std::size_t read_until_full(const OpenedFile& file, std::size_t capacity, ReadSome read_some) {
  std::size_t got = 0;
  while (got < capacity) {
    const ssize_t n = read_some(got);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(file.path(), "read error: ");
    }
    got += static_cast<std::size_t>(n);
  }
  return got;
}

}  // namespace

std::size_t read_fully(const OpenedFile& file, char* into, std::size_t capacity) {
  return read_until_full(file, capacity, [&](std::size_t got) { return ::read(file.descriptor(), into + got, capacity - got); });
}

std::size_t read_fully_at(const OpenedFile& file, char* into, std::size_t capacity, std::uint64_t offset) {
  return read_until_full(file, capacity, [&](std::size_t got) {
    return ::pread(file.descriptor(), into + got, capacity - got, static_cast<off_t>(offset + got));
  });
}

FileText::FileText(const std::string& path) : FileText(OpenedFile(path)) {}

FileText::FileText(const OpenedFile& file) {
  constexpr std::size_t huge = std::size_t{2} << 20;
  if (file.regular() && file.size() >= huge) {
    const std::size_t size = file.size();
    const std::size_t capacity = (size + huge - 1) & ~(huge - 1);
    buffer_ = static_cast<char*>(std::aligned_alloc(huge, capacity));
    if (!buffer_) throw std::bad_alloc();
    advise_huge_pages(buffer_, capacity);
    try {
      size_ = read_fully(file, buffer_, size);  // a file that shrank meanwhile ends where its bytes do
    } catch (...) {
      std::free(buffer_);
      throw;
    }
    data_ = buffer_;
    return;
  }
  if (file.regular()) copy_.reserve(file.size());
  char block[1 << 16];
  for (std::size_t got; (got = read_fully(file, block, sizeof block)) > 0;) copy_.append(block, got);
  data_ = copy_.data();
  size_ = copy_.size();
}

FileText::FileText(FileText&& other) noexcept
    : data_(other.data_), size_(other.size_), buffer_(other.buffer_), copy_(std::move(other.copy_)) {
  if (!buffer_) data_ = copy_.data();
  other.buffer_ = nullptr;
  other.data_ = nullptr;
  other.size_ = 0;
}

FileText::~FileText() { std::free(buffer_); }

}  // namespace gdcbf::tabular
