// The JIT's codegen pipeline, built once and run over many modules
// (runtime/jit/object_compiler.h), against a pipeline built afresh for
// each module: the objects must be the same bytes. State left over from
// one module (symbols, sections, exception-frame writers, the assembler's
// fragments) would show up as a difference in the next module's object.
#include <doctest/doctest.h>

#include <llvm/IR/LLVMContext.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Target/TargetMachine.h>

#include <memory>
#include <string>

#include "envs/schemas.h"
#include "runtime/jit/codegen.h"
#include "runtime/jit/object_compiler.h"
#include "tests/unit/runtime_test_support.h"

namespace rv::test {
namespace {

using Compiler = llvm::orc::IRCompileLayer::IRCompiler;

std::unique_ptr<Compiler> compiler(llvm::CodeGenOpt::Level level) {
  llvm::Expected<std::unique_ptr<Compiler>> c = jit::make_object_compiler(jit::host_machine(level));
  REQUIRE(static_cast<bool>(c));
  return std::move(*c);
}

// One object: the program's module for `entry`, unoptimised (the
// pipeline's job here is only instruction selection onwards).
std::string object(Compiler& c, llvm::TargetMachine& tm, const checked::Program& p,
                   jit::Entry entry, bool fast_isel) {
  llvm::LLVMContext ctx;
  std::unique_ptr<llvm::Module> m = jit::build_module(p, ctx, "p", entry, fast_isel).module;
  m->setDataLayout(tm.createDataLayout());
  m->setTargetTriple(tm.getTargetTriple().str());
  llvm::Expected<std::unique_ptr<llvm::MemoryBuffer>> bytes = c(*m);
  REQUIRE(static_cast<bool>(bytes));
  return std::string((*bytes)->getBuffer());
}

TEST_CASE("a reused codegen pipeline writes the objects a fresh one writes") {
  llvm::InitializeNativeTarget();
  llvm::InitializeNativeTargetAsmPrinter();
  for (llvm::CodeGenOpt::Level level : {llvm::CodeGenOpt::None, llvm::CodeGenOpt::Default}) {
    std::unique_ptr<Compiler> reused = compiler(level);
    std::unique_ptr<llvm::TargetMachine> tm =
        std::move(*jit::host_machine(level).createTargetMachine());
    int compared = 0;
    for (const Schema& schema : envs::builtin_schemas().all()) {
      for (uint64_t seed = 0; seed < 30; ++seed) {
        FrontendResult r = check_generated(schema, seed);
        REQUIRE(r.ok());
        for (jit::Entry entry : {jit::Entry::Step, jit::Entry::Batch}) {
          bool fast_isel = level == llvm::CodeGenOpt::None;
          std::string once = object(*reused, *tm, *r.checked, entry, fast_isel);
          std::string fresh = object(*compiler(level), *tm, *r.checked, entry, fast_isel);
          INFO(schema.name << " seed " << seed << (entry == jit::Entry::Step ? " step" : " batch"));
          REQUIRE(!once.empty());
          REQUIRE(once == fresh);
          ++compared;
        }
      }
    }
    CHECK(compared == 2 * 30 * static_cast<int>(envs::builtin_schemas().all().size()));
  }
}

}  // namespace
}  // namespace rv::test
