#include "cell_grid.hpp"

#include "gdcbf/core/input_error.hpp"
#include "gdcbf/experiments/certify_run.hpp"

#include <charconv>
#include <string_view>

namespace gdcbf::app {

std::pair<unsigned, unsigned> cell_grid(const std::string& text, const std::string& option) {
  const auto fail = [&] { throw InputError(option, text, "expected PxV with at least 2 cells per axis, such as 161x161"); };
  const auto x = text.find('x');
  if (x == std::string::npos) fail();
  const auto axis = [&](std::string_view digits) {
    unsigned n = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec != std::errc{} || end != digits.data() + digits.size()) fail();
    return n;
  };
  const unsigned p = axis(std::string_view(text).substr(0, x)), v = axis(std::string_view(text).substr(x + 1));
  experiments::check_certification_grid(p, v, option, text);
  return {p, v};
}

}  // namespace gdcbf::app
