// State names for the readers that resolve the names a file gives: the default name s<i> read back as
// its index, and an index of every name.
//
// NameIndex: an open-addressing
// table of state indices (linear probing, at most half full), each slot keeping 32 bits of its name's
// hash so that a probe compares names only when those agree. std::unordered_map does the same job with
// a heap node per name; on a model of 1.46e6 states, building it and looking up 5.8e6 names took 2.9 s
// (every step a miss on a node), this table a tenth of that (bench/io_bench.cpp, BM_load_dataset_named).
#pragma once

#include "gdcbf/tabular/model.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace gdcbf::tabular {

// i for a name of the form "s<i>" (what readers and gdcbf's writers give states without names of their
// own; no leading zeros), else the largest size_t.
inline std::size_t default_name_index(std::string_view name) {
  constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
  if (name.size() < 2 || name[0] != 's' || (name[1] == '0' && name.size() > 2)) return none;
  std::size_t i = none;
  const auto [end, error] = std::from_chars(name.data() + 1, name.data() + name.size(), i);
  return error == std::errc() && end == name.data() + name.size() ? i : none;
}

class NameIndex {
 public:
  static constexpr Index none = std::numeric_limits<Index>::max();

  // Where names repeat, a name finds the first state that has it.
  explicit NameIndex(const StateNames& names)
      : names_(names), slots_(std::bit_ceil(std::max<std::size_t>(2 * names.size(), 2)), Slot{none, 0, 0}) {
    const std::size_t mask = slots_.size() - 1;
    std::string scratch, other_scratch;
    for (Index s = 0; s < names.size(); ++s) {
      const std::uint64_t handle = names.handle(s);
      const std::string_view name = names.name_of(handle, s, scratch);
      const auto [first, tag] = probe(name);
      for (std::size_t at = first;; at = (at + 1) & mask) {
        Slot& slot = slots_[at];
        if (slot.state == none) {
          slot = {s, tag, handle};
          break;
        }
        if (slot.tag == tag && name_in(slot, other_scratch) == name) break;  // a repeat: the first keeps the name
      }
    }
  }

  // The first state named `name`, or `none`.
  Index find(std::string_view name) const {
    const std::size_t mask = slots_.size() - 1;
    const auto [first, tag] = probe(name);
    std::string scratch;
    for (std::size_t at = first;; at = (at + 1) & mask) {
      const Slot& slot = slots_[at];
      if (slot.state == none) return none;
      if (slot.tag == tag && name_in(slot, scratch) == name) return slot.state;
    }
  }

  // A lookup is two dependent misses on a large model (the slot, then the name it points to). A reader
  // that knows its next names can start both early, in two stages some lines apart: the slot first,
  // then, once the slot is likely in cache, the name of the first state whose tag agrees. Neither
  // changes anything a lookup returns.
  void prefetch_slot(std::string_view name) const { __builtin_prefetch(&slots_[probe(name).first]); }
  void prefetch_name(std::string_view name) const {
    const auto [first, tag] = probe(name);
    const Slot& slot = slots_[first];
    if (slot.state != none && slot.tag == tag) names_.prefetch_name(slot.name);
  }

 private:
  // A slot holds its state's name handle too, so that a probe goes from the slot to the name's text
  // directly: one miss fewer than through the names' own entries.
  struct Slot {
    Index state;
    std::uint32_t tag;
    std::uint64_t name;
  };
  std::string_view name_in(const Slot& slot, std::string& scratch) const { return names_.name_of(slot.name, slot.state, scratch); }
  // Where a name's probe starts, and the tag its slot would hold (the hash's high half).
  struct Probe {
    std::size_t first;
    std::uint32_t tag;
  };
  Probe probe(std::string_view name) const {
    const std::size_t hash = std::hash<std::string_view>{}(name);
    return {hash & (slots_.size() - 1), static_cast<std::uint32_t>(hash >> 32)};
  }
  const StateNames& names_;
  std::vector<Slot> slots_;
};

}  // namespace gdcbf::tabular
