// The names of a model's states. A state a file does not name has the default name "s<i>" (what every
// reader gives it and every writer spells); while every state has its default name none is stored, so a
// model of 1e7 unnamed states carries no 320 MB of strings. The first named state stores them all.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::tabular {

// "s<i>": the name of state i where a file names none.
std::string default_state_name(std::size_t s);

class StateNames {
 public:
  StateNames() = default;
  // Every name as given (implicit, so that a vector of names assigns as one would expect).
  StateNames(std::vector<std::string> names);  // NOLINT(google-explicit-constructor)

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // A copy, since a default name is made when asked for; const, so that `names[s] = x` does not compile
  // (it would assign to the copy): set() names a state.
  const std::string operator[](std::size_t s) const { return stored_.empty() ? default_state_name(s) : stored_[s]; }
  // State s's name without a copy where it is stored (for writers, once per state): a view of the
  // stored name, or of `scratch` holding the default one. Valid while both are unchanged.
  std::string_view view(std::size_t s, std::string& scratch) const {
    if (!stored_.empty()) return stored_[s];
    scratch = default_state_name(s);
    return scratch;
  }
  // True while no name is stored: state i is then named default_state_name(i).
  bool all_default() const { return stored_.empty(); }
  // The stored names, one per state; empty while all_default().
  const std::vector<std::string>& stored() const { return stored_; }

  void reserve(std::size_t n);
  // Appends a state's name; an empty name, or the state's default spelled out, is its default.
  void push_back(std::string name);
  void set(std::size_t s, std::string name);
  std::vector<std::string> to_vector() const;
  std::size_t memory_bytes() const;

  // Equal when every state has the same name, stored or default.
  friend bool operator==(const StateNames& a, const StateNames& b);

 private:
  void store_defaults();

  std::vector<std::string> stored_;
  std::size_t size_ = 0;
  std::size_t reserved_ = 0;  // what reserve asked for, should names come to be stored
};

}  // namespace gdcbf::tabular
