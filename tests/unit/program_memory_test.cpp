// The JIT's memory manager (runtime/jit/program_memory.h) on its own: one
// reservation per object, sections carved from it in order and aligned,
// nothing placed outside it, and code that runs once finalized; and the
// pool its mappings go back to (runtime/jit/mapping_pool.h).
#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <system_error>

#include <llvm/Support/Process.h>

#include "runtime/jit/mapping_pool.h"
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

// The executable code of a finalized object, whose mapping then goes back
// to `pool`; returns the code's address.
uint8_t* run_and_free(jit::MappingPool& pool, uint8_t value) {
  jit::ProgramMemory memory(pool);
  memory.reserveAllocationSpace(16, llvm::Align(16), 8, llvm::Align(8), 8, llvm::Align(8));
  uint8_t* code = memory.allocateCodeSection(6, 16, 1, ".text");
  uint8_t* data = memory.allocateDataSection(8, 8, 2, ".data", false);
  REQUIRE(code != nullptr);
  REQUIRE(data != nullptr);
  const uint8_t return_value[] = {0xB8, value, 0, 0, 0, 0xC3};  // mov eax, value; ret
  std::memcpy(code, return_value, sizeof return_value);
  std::memset(data, 0xAB, 8);
  REQUIRE_FALSE(memory.finalizeMemory(nullptr));
  CHECK(reinterpret_cast<int (*)()>(code)() == value);
  return code;
}

TEST_CASE("program memory: a freed program's mapping is reused, writable and zeroed, by the next") {
  jit::MappingPool pool(4);
  uint8_t* first = run_and_free(pool, 7);
  CHECK(pool.kept() == 1);
  // The next object of the same size gets the same pages back, read+write
  // (the code page was read+execute) and cleared of the old code and data.
  jit::ProgramMemory memory(pool);
  memory.reserveAllocationSpace(16, llvm::Align(16), 8, llvm::Align(8), 8, llvm::Align(8));
  CHECK(pool.kept() == 0);
  uint8_t* code = memory.allocateCodeSection(6, 16, 1, ".text");
  CHECK(code == first);
  for (std::size_t i = 0; i < memory.mapped_bytes(); ++i) {
    if (code[i] != 0) FAIL_CHECK("byte " << i << " of a reused mapping is " << int{code[i]});
  }
  const uint8_t return_9[] = {0xB8, 9, 0, 0, 0, 0xC3};
  std::memcpy(code, return_9, sizeof return_9);  // would crash if the page were still read+execute
  REQUIRE_FALSE(memory.finalizeMemory(nullptr));
  CHECK(reinterpret_cast<int (*)()>(code)() == 9);
}

TEST_CASE("program memory: the pool keeps only the newest mappings, and only of the size asked for") {
  jit::MappingPool pool(2);
  std::error_code ec;
  std::size_t page = llvm::sys::Process::getPageSizeEstimate();
  llvm::sys::MemoryBlock a = pool.take(page, ec), b = pool.take(page, ec), c = pool.take(2 * page, ec);
  REQUIRE(!ec);
  pool.give_back(a);
  pool.give_back(b);
  pool.give_back(c);  // the oldest, a, is released
  CHECK(pool.kept() == 2);
  llvm::sys::MemoryBlock again = pool.take(page, ec);
  CHECK(again.base() == b.base());
  llvm::sys::MemoryBlock three = pool.take(3 * page, ec);  // no kept block of that size: a new mapping
  CHECK(three.base() != c.base());
  CHECK(pool.kept() == 1);
  pool.give_back(again);
  pool.give_back(three);

  jit::MappingPool none(0);  // keeps nothing
  none.give_back(none.take(page, ec));
  CHECK(none.kept() == 0);
}
#endif

}  // namespace
}  // namespace rv::test
