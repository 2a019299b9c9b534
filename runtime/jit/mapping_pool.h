// Page mappings kept for reuse by the next compiled program.
//
// Every compiled program used to get a fresh mapping (ProgramMemory): an
// mmap, a page fault on the first touch of each page (three per program),
// and an munmap when the program was freed. On the virtual machines this
// project is measured on, those cost about 35 us of system time per
// compile, and compile latency p50 was 2.5-6% higher (docs/runtime.md). A
// freed program's mapping now goes to this pool, and the next program of
// the same size takes it: one mprotect back to read+write, its pages
// already present.
//
// A block taken from the pool is read+write and zeroed, like a fresh
// mapping; it is never writable and executable at once. The pool keeps at
// most `max_kept` blocks and releases the oldest beyond that, so it holds
// the mappings of the last few programs freed, not of every program ever.
#pragma once

#include <llvm/Support/Memory.h>

#include <cstddef>
#include <deque>
#include <mutex>
#include <system_error>

namespace rv::jit {

class MappingPool {
 public:
  explicit MappingPool(std::size_t max_kept) : max_kept_(max_kept) {}
  MappingPool(const MappingPool&) = delete;
  MappingPool& operator=(const MappingPool&) = delete;
  ~MappingPool();

  // A read+write, zeroed block of exactly `bytes` (a multiple of the page
  // size): a kept one of that size if there is one, else a new mapping.
  // On failure, an empty block and `ec` set.
  llvm::sys::MemoryBlock take(std::size_t bytes, std::error_code& ec);

  // Keeps `block` for a later take (whatever its protection now); a pool
  // of max_kept 0 releases it at once.
  void give_back(llvm::sys::MemoryBlock block);

  std::size_t kept() const;

 private:
  const std::size_t max_kept_;
  mutable std::mutex mutex_;
  std::deque<llvm::sys::MemoryBlock> kept_;  // oldest first
};

// The process's pool, shared by every JIT. Never destroyed, so that
// programs freed during static destruction can still give their mapping
// back.
MappingPool& program_mappings();

}  // namespace rv::jit
