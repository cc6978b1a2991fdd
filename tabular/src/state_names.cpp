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

StateNames::StateNames(const std::vector<std::string>& names) {
  reserve(names.size());
  for (const std::string& name : names) {
    push_back({});
    set(size_ - 1, name);
  }
}

void StateNames::reserve(std::size_t n) {
  reserved_ = std::max(reserved_, n);
  if (!entries_.empty()) entries_.reserve(n);
}

std::uint64_t StateNames::append(std::string_view name) {
  // Entries hold 40 bits of position and 24 of length: 1 TiB of names, 16 MiB each.
  if (name.size() >= (std::size_t(1) << (64 - length_shift)) || text_.size() + name.size() >= (std::uint64_t(1) << length_shift) - 1)
    throw std::length_error("StateNames: a state name longer than 16 MiB, or 1 TiB of names");
  const std::uint64_t entry = std::uint64_t(text_.size()) | (std::uint64_t(name.size()) << length_shift);
  text_.append(name);
  return entry;
}

void StateNames::start_storing() {
  entries_.reserve(std::max(reserved_, size_ + 1));
  entries_.assign(size_, default_entry);
}

void StateNames::push_back(std::string_view name) {
  // A file that spells a state's default name (as gdcbf's writers do) names it no more than one that
  // leaves it out.
  if (name.empty() || default_name_index(name) == size_) {
    if (!entries_.empty()) entries_.push_back(default_entry);
  } else {
    if (entries_.empty()) start_storing();
    entries_.push_back(append(name));
  }
  ++size_;
}

void StateNames::set(std::size_t s, std::string_view name) {
  if (s >= size_) throw std::out_of_range("StateNames::set: no such state");
  if (default_name_index(name) == s) {
    if (!entries_.empty()) entries_[s] = default_entry;
    return;
  }
  if (entries_.empty()) start_storing();
  entries_[s] = append(name);  // a renamed state's old text stays, unused: renaming is rare
}

void StateNames::append(const StateNames& rest) {
  if (rest.all_default() && all_default()) {
    size_ += rest.size_;
    return;
  }
  reserve(size_ + rest.size_);
  for (std::size_t s = 0; s < rest.size_; ++s) {
    push_back({});
    if (!rest.entries_.empty() && rest.entries_[s] != default_entry) set(size_ - 1, rest.stored(rest.entries_[s]));
  }
}

std::vector<std::string> StateNames::to_vector() const {
  std::vector<std::string> names;
  names.reserve(size_);
  std::string scratch;
  for (std::size_t s = 0; s < size_; ++s) names.emplace_back(view(s, scratch));
  return names;
}

std::size_t StateNames::memory_bytes() const {
  return all_default() ? 0 : text_.capacity() + entries_.capacity() * sizeof(std::uint64_t);
}

bool operator==(const StateNames& a, const StateNames& b) {
  if (a.size_ != b.size_) return false;
  if (a.all_default() && b.all_default()) return true;
  std::string scratch_a, scratch_b;
  for (std::size_t s = 0; s < a.size_; ++s)
    if (a.view(s, scratch_a) != b.view(s, scratch_b)) return false;
  return true;
}

}  // namespace gdcbf::tabular
