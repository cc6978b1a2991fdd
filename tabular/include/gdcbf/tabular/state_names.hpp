// The names of a model's states. A state a file does not name has the default name "s<i>" (what every
// reader gives it and every writer spells); while every state has its default name none is stored, so a
// model of 1e7 unnamed states carries no 320 MB of strings. Stored names share one buffer of text, each
// state an 8-byte entry into it, so that a file naming every state (PRISM's .sta, Storm's valuations)
// costs no allocation per state and no 32-byte string object per state.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::tabular {

// "s<i>": the name of state i where a file names none.
std::string default_state_name(std::size_t s);

class StateNames {
 public:
  StateNames() = default;
  // Every name as given, an empty one included (implicit, so that a vector of names assigns as one
  // would expect).
  StateNames(const std::vector<std::string>& names);  // NOLINT(google-explicit-constructor)

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  // A copy, since a default name is made when asked for; const, so that `names[s] = x` does not compile
  // (it would assign to the copy): set() names a state.
  const std::string operator[](std::size_t s) const {
    std::string scratch;
    return std::string(view(s, scratch));
  }
  // State s's name without a copy where it is stored (for writers and lookups): a view of the stored
  // text, or of `scratch` holding the default name. Valid while both are unchanged.
  std::string_view view(std::size_t s, std::string& scratch) const {
    if (!entries_.empty() && entries_[s] != default_entry) return stored(entries_[s]);
    scratch = default_state_name(s);
    return scratch;
  }
  // For an index over the names (NameIndex): a handle to state s's name, valid while the names are
  // unchanged, so that a lookup reaches the name's text without reading this state's entry first.
  std::uint64_t handle(std::size_t s) const { return entries_.empty() ? default_entry : entries_[s]; }
  std::string_view name_of(std::uint64_t handle, std::size_t s, std::string& scratch) const {
    if (handle != default_entry) return stored(handle);
    scratch = default_state_name(s);
    return scratch;
  }
  void prefetch_name(std::uint64_t handle) const {
    if (handle != default_entry) __builtin_prefetch(stored(handle).data());
  }
  // True while no name is stored: state i is then named default_state_name(i).
  bool all_default() const { return entries_.empty(); }

  void reserve(std::size_t n);
  // Room for this many bytes of names (a reader that knows its text's size).
  void reserve_text(std::size_t bytes) { text_.reserve(bytes); }
  // Appends a state's name; an empty name, or the state's default spelled out, is its default.
  void push_back(std::string_view name);
  // Names state s; its default spelled out is its default, an empty name is stored as given.
  void set(std::size_t s, std::string_view name);
  // Appends rest's states: a default name stays a default (of the state's new index), a stored one is
  // set as above.
  void append(const StateNames& rest);
  std::vector<std::string> to_vector() const;
  std::size_t memory_bytes() const;

  // Equal when every state has the same name, stored or default.
  friend bool operator==(const StateNames& a, const StateNames& b);

 private:
  // An entry: where the name starts in text_ (the low 40 bits) and its length (the high 24).
  static constexpr std::uint64_t default_entry = ~std::uint64_t(0);
  static constexpr int length_shift = 40;
  std::string_view stored(std::uint64_t entry) const {
    return {text_.data() + (entry & ((std::uint64_t(1) << length_shift) - 1)), std::size_t(entry >> length_shift)};
  }
  std::uint64_t append(std::string_view name);
  void start_storing();

  std::string text_;
  std::vector<std::uint64_t> entries_;  // one per state once a name is stored, else empty
  std::size_t size_ = 0;
  std::size_t reserved_ = 0;  // what reserve asked for, should names come to be stored
};

}  // namespace gdcbf::tabular
