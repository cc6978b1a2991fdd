#include "gdcbf/tabular/file_io.hpp"

#include "gdcbf/tabular/input_error.hpp"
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

struct Descriptor {
  int fd;
  ~Descriptor() { ::close(fd); }
};

[[noreturn]] void fail(const std::string& path, const char* what) {
  throw InputError(path, "", std::string(what) + std::strerror(errno));
}

}  // namespace

FileText::FileText(const std::string& path) {
  const Descriptor file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (file.fd < 0) fail(path, "cannot open: ");
  struct stat info {};
  if (::fstat(file.fd, &info) != 0) fail(path, "cannot open: ");
  if (S_ISDIR(info.st_mode)) {
    errno = EISDIR;
    fail(path, "cannot open: ");
  }
  constexpr std::size_t huge = std::size_t{2} << 20;
  const auto read_all = [&](char* into, std::size_t capacity) {  // up to capacity or the end; returns the count
    std::size_t got = 0;
    while (got < capacity) {
      const ssize_t n = ::read(file.fd, into + got, capacity - got);
      if (n == 0) break;
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(path, "read error: ");
      }
      got += static_cast<std::size_t>(n);
    }
    return got;
  };
  if (S_ISREG(info.st_mode) && static_cast<std::size_t>(info.st_size) >= huge) {
    const auto size = static_cast<std::size_t>(info.st_size);
    const std::size_t capacity = (size + huge - 1) & ~(huge - 1);
    buffer_ = static_cast<char*>(std::aligned_alloc(huge, capacity));
    if (!buffer_) throw std::bad_alloc();
    advise_huge_pages(buffer_, capacity);
    try {
      size_ = read_all(buffer_, size);  // a file that shrank meanwhile ends where its bytes do
    } catch (...) {
      std::free(buffer_);
      throw;
    }
    data_ = buffer_;
    return;
  }
  if (S_ISREG(info.st_mode)) copy_.reserve(static_cast<std::size_t>(info.st_size));
  char block[1 << 16];
  for (std::size_t got; (got = read_all(block, sizeof block)) > 0;) copy_.append(block, got);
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

std::string read_text_file(const std::string& path) { return std::string(FileText(path).text()); }

}  // namespace gdcbf::tabular
