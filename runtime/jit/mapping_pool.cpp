// The pool of program mappings (mapping_pool.h).
#include "runtime/jit/mapping_pool.h"

#include <cstring>

namespace rv::jit {

MappingPool::~MappingPool() {
  for (llvm::sys::MemoryBlock& block : kept_) llvm::sys::Memory::releaseMappedMemory(block);
}

llvm::sys::MemoryBlock MappingPool::take(std::size_t bytes, std::error_code& ec) {
  using M = llvm::sys::Memory;
  llvm::sys::MemoryBlock block;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = kept_.rbegin(); it != kept_.rend(); ++it) {  // newest first: its pages are warmest
      if (it->allocatedSize() == bytes) {
        block = *it;
        kept_.erase(std::next(it).base());
        break;
      }
    }
  }
  if (block.base() == nullptr) return M::allocateMappedMemory(bytes, nullptr, M::MF_READ | M::MF_WRITE, ec);
  if ((ec = M::protectMappedMemory(block, M::MF_READ | M::MF_WRITE))) {
    M::releaseMappedMemory(block);
    return {};
  }
  std::memset(block.base(), 0, block.allocatedSize());
  return block;
}

void MappingPool::give_back(llvm::sys::MemoryBlock block) {
  if (block.base() == nullptr) return;
  llvm::sys::MemoryBlock evicted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    kept_.push_back(block);
    if (kept_.size() > max_kept_) {  // the oldest goes (the block itself when max_kept_ is 0)
      evicted = kept_.front();
      kept_.pop_front();
    }
  }
  if (evicted.base() != nullptr) llvm::sys::Memory::releaseMappedMemory(evicted);
}

std::size_t MappingPool::kept() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return kept_.size();
}

MappingPool& program_mappings() {
  static MappingPool* pool = new MappingPool(32);  // never freed: see the header
  return *pool;
}

}  // namespace rv::jit
