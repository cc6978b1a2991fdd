// The drawing programs run without a shell (core/external_program.hpp): a quote in a picture's name is
// part of the name, gnuplot's own error reaches the error line, a missing gnuplot is named with its
// package, and a failed drawing leaves neither the picture nor a temporary behind.
#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/plots.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {

fs::path fresh_directory() {
  const fs::path dir = fs::temp_directory_path() / ("gdcbf_plots_test." + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::size_t entries(const fs::path& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  return n;
}

std::string failure_of(const std::string& png, const std::string& body) {
  try {
    gdcbf::experiments::draw_png(png, 320, 240, body);
  } catch (const gdcbf::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("a picture whose name holds a quote is drawn under that name") {
  const fs::path dir = fresh_directory();
  const std::string png = (dir / "it's a plot.png").string();
  gdcbf::experiments::draw_png(png, 320, 240, "plot x\n");
  std::ifstream in(png, std::ios::binary);
  std::string magic(4, '\0');
  in.read(magic.data(), 4);
  CHECK(magic == "\x89PNG");
  CHECK(entries(dir) == 1);  // no script or temporary left
  fs::remove_all(dir);
}

TEST_CASE("gnuplot's complaint reaches the error line, and nothing is left behind") {
  const fs::path dir = fresh_directory();
  const std::string png = (dir / "broken.png").string();
  const std::string message = failure_of(png, "plot no_such_function_anywhere(x)\n");
  INFO(message);
  CHECK(message.starts_with(png + ": gnuplot failed (exit "));
  CHECK(message.find("undefined function: no_such_function_anywhere") != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(entries(dir) == 0);
  fs::remove_all(dir);
}

TEST_CASE("a missing gnuplot is named with its package") {
  const fs::path dir = fresh_directory();
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent", 1);
  const std::string message = failure_of((dir / "none.png").string(), "plot x\n");
  setenv("PATH", path.c_str(), 1);
  CHECK(message == (dir / "none.png").string() + ": gnuplot is not installed (the Debian package gnuplot-nox)");
  CHECK(entries(dir) == 0);
  fs::remove_all(dir);
}

TEST_CASE("a picture in a missing directory is refused with the reason") {
  const fs::path dir = fresh_directory();
  const std::string png = (dir / "missing" / "plot.png").string();
  CHECK(failure_of(png, "plot x\n") == png + ": cannot write: No such file or directory");
  fs::remove_all(dir);
}
