#include "runtime/jit/program_memory.h"

#include <llvm/ExecutionEngine/RTDyldMemoryManager.h>
#include <llvm/Support/MathExtras.h>
#include <llvm/Support/Process.h>

namespace rv::jit {

namespace {

std::size_t page_size() {
  static const std::size_t size = llvm::sys::Process::getPageSizeEstimate();
  return size;
}

std::size_t round_to_pages(std::size_t bytes) { return llvm::alignTo(bytes, page_size()); }

}  // namespace

uint8_t* ProgramMemory::Region::take(uintptr_t bytes, unsigned alignment) {
  std::size_t start = llvm::alignTo(used, std::max(alignment, 1u));
  if (begin == nullptr || start + bytes > size) return nullptr;  // RuntimeDyld reports it
  used = start + bytes;
  return begin + start;
}

// RuntimeDyld's sizes already include each section's stubs and padding,
// rounded to the largest alignment. Its read-write size leaves out one
// thing: the GOT entry (8 bytes) behind every call stub, which it places
// after the fact. Stubs live in the code sections and take at least 6 bytes
// each, so those entries need less than twice the code size; that much more
// is reserved (address space only: pages never touched cost nothing).
void ProgramMemory::reserveAllocationSpace(uintptr_t code_size, llvm::Align code_align,
                                           uintptr_t ro_size, llvm::Align ro_align,
                                           uintptr_t rw_size, llvm::Align rw_align) {
  std::size_t code = round_to_pages(code_size + code_align.value());
  std::size_t ro = round_to_pages(ro_size + ro_align.value());
  std::size_t rw = round_to_pages(rw_size + rw_align.value() + 2 * code_size + 16);
  std::error_code ec;
  block_ = pool_.take(code + ro + rw, ec);
  if (ec) {
    block_ = {};
    return;  // every allocation then fails, and RuntimeDyld says so
  }
  auto* base = static_cast<uint8_t*>(block_.base());
  code_ = {base, code, 0};
  read_only_ = {base + code, ro, 0};
  read_write_ = {base + code + ro, rw, 0};
}

uint8_t* ProgramMemory::allocateCodeSection(uintptr_t size, unsigned alignment, unsigned,
                                            llvm::StringRef) {
  return code_.take(size, alignment);
}

uint8_t* ProgramMemory::allocateDataSection(uintptr_t size, unsigned alignment, unsigned,
                                            llvm::StringRef, bool read_only) {
  return (read_only ? read_only_ : read_write_).take(size, alignment);
}

void ProgramMemory::registerEHFrames(uint8_t* address, uint64_t, std::size_t size) {
  llvm::RTDyldMemoryManager::registerEHFramesInProcess(address, size);
  eh_frames_.emplace_back(address, size);
}

void ProgramMemory::deregisterEHFrames() {
  for (auto& [address, size] : eh_frames_) {
    llvm::RTDyldMemoryManager::deregisterEHFramesInProcess(address, size);
  }
  eh_frames_.clear();
}

bool ProgramMemory::finalizeMemory(std::string* error) {
  auto protect = [&](const Region& r, unsigned flags) {
    if (r.used == 0) return true;
    llvm::sys::MemoryBlock part(r.begin, round_to_pages(r.used));
    if (std::error_code ec = llvm::sys::Memory::protectMappedMemory(part, flags)) {
      if (error) *error = "revolvec JIT: cannot protect code memory: " + ec.message();
      return false;
    }
    return true;
  };
  using M = llvm::sys::Memory;
  if (!protect(code_, M::MF_READ | M::MF_EXEC) || !protect(read_only_, M::MF_READ)) return true;
  M::InvalidateInstructionCache(code_.begin, code_.used);
  return false;  // RuntimeDyld's convention: true means failure
}

ProgramMemory::~ProgramMemory() {
  deregisterEHFrames();
  pool_.give_back(block_);
}

}  // namespace rv::jit
