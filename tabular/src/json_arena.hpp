// A bump allocator for a JSON document that is parsed, read once and dropped (the gdcbf-mdp/1 reader):
// nlohmann's tree makes a heap block per object member, array and number pair, and on this project's
// virtual machines malloc's small blocks, their 4 KiB pages and their one-by-one release cost far more
// than parsing. Nodes come from 64 MiB chunks that start on 2 MiB boundaries and are advised onto huge
// pages whole (malloc's own large blocks start just past a page boundary, which left up to 2 MiB at either
// end of each on 4 KiB pages), and are released all at once with the arena. Only for documents whose whole life lies inside one
// JsonArena's scope on one thread; outside any arena the allocator is std::allocator.
#pragma once

#include "huge_pages.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

namespace gdcbf::tabular {

class JsonArena {
 public:
  JsonArena() : previous_(active_) { active_ = this; }
  JsonArena(const JsonArena&) = delete;
  JsonArena& operator=(const JsonArena&) = delete;
  ~JsonArena() {
    active_ = previous_;
    for (void* chunk : chunks_) std::free(chunk);
  }

  static JsonArena* active() { return active_; }

  void* allocate(std::size_t bytes) {
    bytes = (bytes + alignment - 1) & ~(alignment - 1);
    if (bytes > chunk_bytes / 4) return take_chunk(bytes);  // a large array: a chunk of its own
    if (bytes > std::size_t(end_ - next_)) {
      next_ = static_cast<char*>(take_chunk(chunk_bytes));
      end_ = next_ + chunk_bytes;
    }
    void* p = next_;
    next_ += bytes;
    return p;
  }

 private:
  static constexpr std::size_t alignment = alignof(std::max_align_t), chunk_bytes = std::size_t{64} << 20;
  void* take_chunk(std::size_t bytes) {
    constexpr std::size_t huge = std::size_t{2} << 20;
    chunks_.reserve(chunks_.size() + 1);  // so that the push below cannot throw after the allocation
    const std::size_t rounded = (bytes + huge - 1) & ~(huge - 1);
    void* chunk = std::aligned_alloc(huge, rounded);
    if (!chunk) throw std::bad_alloc();
    advise_huge_pages(chunk, rounded);
    chunks_.push_back(chunk);
    return chunk;
  }

  static inline thread_local JsonArena* active_ = nullptr;
  JsonArena* previous_;
  std::vector<void*> chunks_;
  char* next_ = nullptr;
  char* end_ = nullptr;
};

template <class T>
struct JsonArenaAllocator {
  using value_type = T;
  using is_always_equal = std::true_type;

  JsonArenaAllocator() = default;
  template <class U>
  JsonArenaAllocator(const JsonArenaAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (JsonArena* arena = JsonArena::active()) return static_cast<T*>(arena->allocate(n * sizeof(T)));
    return std::allocator<T>{}.allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (!JsonArena::active()) std::allocator<T>{}.deallocate(p, n);
  }
  template <class U>
  bool operator==(const JsonArenaAllocator<U>&) const noexcept { return true; }
};

// nlohmann::json with its nodes in the active arena.
using ArenaJson = nlohmann::basic_json<std::map, std::vector, std::string, bool, std::int64_t, std::uint64_t, double,
                                       JsonArenaAllocator>;

}  // namespace gdcbf::tabular
