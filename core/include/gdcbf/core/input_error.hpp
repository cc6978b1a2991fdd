// The one exception type for bad input: it carries where (file and JSON path or line) and what was
// wrong, so the command line prints a single line a user can act on.
#pragma once

#include <stdexcept>
#include <string>

namespace gdcbf {

class InputError : public std::runtime_error {
 public:
  InputError(std::string source, std::string position, std::string problem)
      : std::runtime_error(compose(source, position, problem)),
        source_(std::move(source)),
        position_(std::move(position)),
        problem_(std::move(problem)) {}

  const std::string& source() const { return source_; }
  const std::string& position() const { return position_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string compose(const std::string& source, const std::string& position, const std::string& problem) {
    std::string text = source;
    if (!position.empty()) text += (text.empty() ? "" : ": ") + position;
    return text + (text.empty() ? "" : ": ") + problem;
  }
  std::string source_, position_, problem_;
};

}  // namespace gdcbf
