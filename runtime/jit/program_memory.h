// Where RuntimeDyld puts one compiled object's code and data: a single
// mapping per object, reserved before any section is placed.
//
// This is what lets the JIT compile for the small code model with PIC
// instead of the large code model. Small-model code reaches its constants,
// its stubs and its GOT with 32-bit PC-relative offsets, which is only safe
// when every section of an object lies within 2 GB of the others. LLVM's
// SectionMemoryManager maps each section separately and cannot promise
// that; one mapping per object can. With the small model, x86 FastISel
// lowers calls (O0 code no longer falls back to SelectionDAG at every libm
// call) and the code loads its constants in one instruction instead of two.
//
// Layout: [code | read-only data | read-write data], each region page
// aligned, writable until finalizeMemory, then code read+execute and
// read-only data read-only. The mapping goes back to a MappingPool, for the
// next program, when the object's code is removed (ORC destroys the memory
// manager with the object's resources).
#pragma once

#include <llvm/ExecutionEngine/RuntimeDyld.h>
#include <llvm/Support/Memory.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "runtime/jit/mapping_pool.h"

namespace rv::jit {

class ProgramMemory final : public llvm::RuntimeDyld::MemoryManager {
 public:
  explicit ProgramMemory(MappingPool& pool = program_mappings()) : pool_(pool) {}
  ProgramMemory(const ProgramMemory&) = delete;
  ProgramMemory& operator=(const ProgramMemory&) = delete;
  ~ProgramMemory() override;

  bool needsToReserveAllocationSpace() override { return true; }
  void reserveAllocationSpace(uintptr_t code_size, llvm::Align code_align, uintptr_t ro_size,
                              llvm::Align ro_align, uintptr_t rw_size, llvm::Align rw_align) override;

  uint8_t* allocateCodeSection(uintptr_t size, unsigned alignment, unsigned section_id,
                               llvm::StringRef name) override;
  uint8_t* allocateDataSection(uintptr_t size, unsigned alignment, unsigned section_id,
                               llvm::StringRef name, bool read_only) override;

  void registerEHFrames(uint8_t* address, uint64_t load_address, std::size_t size) override;
  void deregisterEHFrames() override;
  bool finalizeMemory(std::string* error) override;

  // Bytes mapped for this object (for tests).
  std::size_t mapped_bytes() const { return block_.allocatedSize(); }

 private:
  // A page-aligned part of the mapping, filled front to back.
  struct Region {
    uint8_t* begin = nullptr;
    std::size_t size = 0;
    std::size_t used = 0;
    uint8_t* take(uintptr_t bytes, unsigned alignment);
  };

  MappingPool& pool_;
  llvm::sys::MemoryBlock block_;
  Region code_, read_only_, read_write_;
  std::vector<std::pair<uint8_t*, std::size_t>> eh_frames_;
};

}  // namespace rv::jit
