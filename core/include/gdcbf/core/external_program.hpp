// Running the drawing programs (Graphviz, gnuplot) that write a picture: without a shell, so that a
// file name is passed as it is (a quote in `--out` used to break the command line), and with the
// program's standard error kept, so that its own complaint reaches the one error line.
#pragma once

#include "gdcbf/core/atomic_file.hpp"
#include "gdcbf/core/input_error.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

extern char** environ;

namespace gdcbf {

// Runs argv[0] (looked up on PATH) with the rest as its arguments, its input and output on /dev/null,
// and waits for it. Throws InputError(target, "", ...) when it is not installed (naming the Debian
// package), cannot be started, or fails (with the last line it wrote to standard error).
inline void run_drawing_program(const std::vector<std::string>& argv, const std::string& target, std::string_view package) {
  int pipe_ends[2];
  if (::pipe2(pipe_ends, O_CLOEXEC) != 0) throw InputError(target, "", std::string("cannot run ") + argv[0] + ": " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_ends[1], STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_ends[1]);
  if (spawned != 0) {
    ::close(pipe_ends[0]);
    if (spawned == ENOENT)
      throw InputError(target, "", argv[0] + " is not installed (the Debian package " + std::string(package) + ")");
    throw InputError(target, "", std::string("cannot run ") + argv[0] + ": " + std::strerror(spawned));
  }
  std::string errors;
  char buffer[4096];
  for (ssize_t got; (got = ::read(pipe_ends[0], buffer, sizeof buffer)) != 0;) {
    if (got < 0) {
      if (errno == EINTR) continue;
      break;
    }
    if (errors.size() < 65536) errors.append(buffer, std::size_t(got));
  }
  ::close(pipe_ends[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  // The last line that says something: gnuplot puts its message after an empty line, Graphviz on one.
  std::string said;
  for (std::size_t begin = 0; begin < errors.size();) {
    const std::size_t end = std::min(errors.find('\n', begin), errors.size());
    std::string line = errors.substr(begin, end - begin);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
    line.erase(0, line.find_first_not_of(" \t"));
    if (!line.empty()) said = line;
    begin = end + 1;
  }
  const std::string how = WIFSIGNALED(status) ? "was killed by signal " + std::to_string(WTERMSIG(status))
                                              : "failed (exit " + std::to_string(WEXITSTATUS(status)) + ")";
  throw InputError(target, "", argv[0] + " " + how + (said.empty() ? std::string() : ": " + said));
}

// The two temporaries of a picture drawn beside `target`: the program's input (`input_suffix`) and
// its output (`output_suffix`), which only a success moves over `target`.
struct DrawingFiles {
  std::string input, output;
};

inline DrawingFiles drawing_files(const std::string& target, std::string_view input_suffix, std::string_view output_suffix) {
  const std::string stem = temporary_path_of(target);
  return {stem + std::string(input_suffix), stem + std::string(output_suffix)};
}

// Writes `input` to files.input, runs `argv` (which reads it and writes files.output) and moves the
// output over `target`. Any failure removes both temporaries and throws InputError naming `target`.
inline void draw_picture(const DrawingFiles& files, const std::string& input, const std::vector<std::string>& argv,
                         const std::string& target, std::string_view package) {
  const auto remove_temporaries = [&] {
    std::remove(files.input.c_str());
    std::remove(files.output.c_str());
  };
  {
    std::ofstream out(files.input, std::ios::binary | std::ios::trunc);
    if (!(out << input) || !out.flush()) {
      const int error = errno;
      remove_temporaries();
      throw InputError(target, "", std::string("cannot write: ") + std::strerror(error));
    }
  }
  try {
    run_drawing_program(argv, target, package);
  } catch (...) {
    remove_temporaries();
    throw;
  }
  std::remove(files.input.c_str());
  commit_temporary(files.output, target);
}

}  // namespace gdcbf
