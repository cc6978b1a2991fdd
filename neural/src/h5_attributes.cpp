#include "h5_attributes.hpp"

#include "gdcbf/core/input_error.hpp"

#include <fmt/format.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>

namespace gdcbf::neural {
namespace {

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

bool write_text(int fd, const std::string& s) {
  const std::uint64_t n = s.size();
  return write_all(fd, &n, sizeof n) && write_all(fd, s.data(), s.size());
}

// In the child: every attribute as (flag byte, name, value); exits 0 when all were sent.
[[noreturn]] void send_attributes(const H5::H5File& file, int fd) {
  for (const int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);  // die quietly
  bool ok = true;
  try {
    const H5::Group root = file.openGroup("/");
    for (int i = 0; ok && i < root.getNumAttrs(); ++i) {
      const H5::Attribute attribute = root.openAttribute(unsigned(i));
      const char text = attribute.getTypeClass() == H5T_STRING;
      std::string value;
      if (text) attribute.read(attribute.getStrType(), value);
      ok = write_all(fd, &text, 1) && write_text(fd, attribute.getName()) && write_text(fd, value);
    }
  } catch (const H5::Exception& e) {
    const char failed = 2;
    ok = write_all(fd, &failed, 1) && write_text(fd, e.getDetailMsg()) && write_text(fd, "");
  }
  ::close(fd);
  ::_exit(ok ? 0 : 1);
}

}  // namespace

std::vector<H5Attribute> read_root_attributes(const H5::H5File& file, const std::string& path) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw InputError(path, "", fmt::format("cannot read the attributes ({})", std::strerror(errno)));
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(pipe_fds[0]);
    ::close(pipe_fds[1]);
    throw InputError(path, "", fmt::format("cannot read the attributes ({})", std::strerror(errno)));
  }
  if (child == 0) {
    ::close(pipe_fds[0]);
    send_attributes(file, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  // HDF5 can also loop for ever on some damaged files (found by fuzzing): the child gets 10 s.
  std::string bytes;
  char buffer[65536];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  bool hung = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd readable{pipe_fds[0], POLLIN, 0};
    const int ready = left.count() > 0 ? ::poll(&readable, 1, int(left.count())) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      hung = ready == 0;
      break;
    }
    const ssize_t n = ::read(pipe_fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    bytes.append(buffer, std::size_t(n));
  }
  ::close(pipe_fds[0]);
  if (hung) ::kill(child, SIGKILL);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (hung) throw InputError(path, "", "HDF5 did not finish reading the file's attributes in 10 s: the file is damaged");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError(path, "", "HDF5 failed reading the file's attributes: the file is damaged");
  std::vector<H5Attribute> attributes;
  std::size_t at = 0;
  const auto take_text = [&](std::string& out) {
    std::uint64_t n = 0;
    if (bytes.size() - at < sizeof n) return false;
    std::memcpy(&n, bytes.data() + at, sizeof n);
    at += sizeof n;
    if (bytes.size() - at < n) return false;
    out.assign(bytes, at, n);
    at += n;
    return true;
  };
  while (at < bytes.size()) {
    const char flag = bytes[at++];
    H5Attribute a;
    if (!take_text(a.name) || !take_text(a.value))
      throw InputError(path, "", "HDF5 failed reading the file's attributes: the file is damaged");
    if (flag == 2) throw InputError(path, "", fmt::format("not a readable HDF5 file ({})", a.name));
    a.text = flag == 1;
    attributes.push_back(std::move(a));
  }
  return attributes;
}

}  // namespace gdcbf::neural
