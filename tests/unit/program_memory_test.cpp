// The JIT's memory manager (runtime/jit/program_memory.h) on its own: one
// reservation per object, sections carved from it in order and aligned,
// nothing placed outside it, and code that runs once finalized.
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "runtime/jit/program_memory.h"

namespace rv::test {
namespace {

uintptr_t address(const uint8_t* p) { return reinterpret_cast<uintptr_t>(p); }

TEST_CASE("program memory: one reservation, aligned sections, nothing outside it") {
  jit::ProgramMemory memory;
  CHECK(memory.allocateCodeSection(16, 16, 1, ".text") == nullptr);  // nothing reserved yet
  memory.reserveAllocationSpace(100, llvm::Align(16), 40, llvm::Align(8), 24, llvm::Align(8));
  uint8_t* code = memory.allocateCodeSection(100, 16, 1, ".text");
  uint8_t* read_only = memory.allocateDataSection(40, 8, 2, ".rodata", true);
  uint8_t* read_write = memory.allocateDataSection(24, 8, 3, ".data", false);
  REQUIRE(code != nullptr);
  REQUIRE(read_only != nullptr);
  REQUIRE(read_write != nullptr);
  CHECK(address(code) % 16 == 0);
  CHECK(address(read_only) % 8 == 0);
  // One mapping, code first: every section within reach of the others.
  CHECK(address(code) < address(read_only));
  CHECK(address(read_only) < address(read_write));
  CHECK(address(read_write) + 24 - address(code) <= memory.mapped_bytes());
  // Room for the GOT entries RuntimeDyld adds after the fact (up to twice
  // the code size), then no more: an allocation that does not fit is
  // refused rather than placed in a mapping of its own.
  CHECK(memory.allocateDataSection(200, 8, 4, ".got", false) != nullptr);
  CHECK(memory.allocateCodeSection(memory.mapped_bytes(), 16, 5, ".text.big") == nullptr);
  CHECK(memory.allocateDataSection(memory.mapped_bytes(), 8, 6, ".rodata.big", true) == nullptr);
}

#if defined(__x86_64__)
TEST_CASE("program memory: code runs once finalized") {
  jit::ProgramMemory memory;
  memory.reserveAllocationSpace(16, llvm::Align(16), 0, llvm::Align(1), 0, llvm::Align(1));
  uint8_t* code = memory.allocateCodeSection(6, 16, 1, ".text");
  REQUIRE(code != nullptr);
  const uint8_t return_42[] = {0xB8, 42, 0, 0, 0, 0xC3};  // mov eax, 42; ret
  std::memcpy(code, return_42, sizeof return_42);
  std::string error;
  REQUIRE_FALSE(memory.finalizeMemory(&error));  // false: no error
  CHECK(error.empty());
  CHECK(reinterpret_cast<int (*)()>(code)() == 42);
}
#endif

}  // namespace
}  // namespace rv::test
