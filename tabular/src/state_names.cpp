#include "gdcbf/tabular/state_names.hpp"

#include "name_index.hpp"

#include <algorithm>
#include <charconv>
#include <stdexcept>

namespace gdcbf::tabular {

std::string default_state_name(std::size_t s) {
  char digits[24] = {'s'};  // fmt::format would cost 5x more, once per state of a file without names
  return {digits, std::to_chars(digits + 1, digits + sizeof digits, s).ptr};
}

StateNames::StateNames(std::vector<std::string> names) : stored_(std::move(names)), size_(stored_.size()) {}

void StateNames::reserve(std::size_t n) {
  reserved_ = std::max(reserved_, n);
  if (!stored_.empty()) stored_.reserve(n);
}

void StateNames::store_defaults() {
  stored_.reserve(std::max(reserved_, size_ + 1));
  for (std::size_t s = 0; s < size_; ++s) stored_.push_back(default_state_name(s));
}

void StateNames::push_back(std::string name) {
  // A file that spells a state's default name (as gdcbf's writers do) names it no more than one that
  // leaves it out.
  if (name.empty() || default_name_index(name) == size_) {
    if (!stored_.empty()) stored_.push_back(default_state_name(size_));
  } else {
    if (stored_.empty()) store_defaults();
    stored_.push_back(std::move(name));
  }
  ++size_;
}

void StateNames::set(std::size_t s, std::string name) {
  if (s >= size_) throw std::out_of_range("StateNames::set: no such state");
  if (stored_.empty()) store_defaults();
  stored_[s] = std::move(name);
}

std::vector<std::string> StateNames::to_vector() const {
  if (!stored_.empty()) return stored_;
  std::vector<std::string> names;
  names.reserve(size_);
  for (std::size_t s = 0; s < size_; ++s) names.push_back(default_state_name(s));
  return names;
}

std::size_t StateNames::memory_bytes() const {
  std::size_t bytes = stored_.capacity() * sizeof(std::string);
  for (const auto& n : stored_) bytes += n.capacity() > 15 ? n.capacity() : 0;  // beyond the string's own buffer
  return bytes;
}

bool operator==(const StateNames& a, const StateNames& b) {
  if (a.size_ != b.size_) return false;
  if (a.all_default() && b.all_default()) return true;
  if (!a.all_default() && !b.all_default()) return a.stored_ == b.stored_;
  for (std::size_t s = 0; s < a.size_; ++s)
    if (a[s] != b[s]) return false;
  return true;
}

}  // namespace gdcbf::tabular
