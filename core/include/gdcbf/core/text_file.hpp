// A whole small file as text (configurations, JSON records, grid maps), with the one-line errors every
// reader gives: "PATH: cannot open: <reason>" (a directory too), "PATH: read error: <reason>". The exact
// engine's large model files have their own reader (tabular/file_io.hpp: FileText, on huge pages).
#pragma once

#include "gdcbf/core/input_error.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace gdcbf {

inline std::string read_text_file(const std::string& path) {
  const auto fail = [&](const char* what) { throw InputError(path, "", std::string(what) + std::strerror(errno)); };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail("cannot open: ");
  struct stat info {};
  if (::fstat(fd, &info) != 0 || S_ISDIR(info.st_mode)) {
    const int error = S_ISDIR(info.st_mode) ? EISDIR : errno;
    ::close(fd);
    errno = error;
    fail("cannot open: ");
  }
  std::string text;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t got = ::read(fd, buffer, sizeof buffer);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) {
      const int error = errno;
      ::close(fd);
      errno = error;
      fail("read error: ");
    }
    if (got == 0) break;
    text.append(buffer, std::size_t(got));
  }
  ::close(fd);
  return text;
}

}  // namespace gdcbf
