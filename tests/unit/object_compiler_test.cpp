// The JIT's codegen pipeline, built once and run over many modules
// (runtime/jit/object_compiler.h), against a pipeline built afresh for
// each module: the objects must be the same bytes. State left over from
// one module (symbols, sections, exception-frame writers, the assembler's
// fragments) would show up as a difference in the next module's object.
#include <doctest/doctest.h>

#include <llvm/IR/LLVMContext.h>
#include <llvm/AsmParser/Parser.h>
#include <llvm/IR/Module.h>
#include <llvm/Support/SourceMgr.h>
#include <llvm/Support/TargetSelect.h>
#include <llvm/Target/TargetMachine.h>

#include <filesystem>
#include <memory>
#include <string>

#include "compiler/frontend.h"
#include "envs/schemas.h"
#include "runtime/jit/compiled_reward.h"
#include "runtime/jit/codegen.h"
#include "runtime/jit/object_compiler.h"
#include "tests/unit/runtime_test_support.h"
#include "tests/unit/test_support.h"

namespace rv::test {
namespace {

using Compiler = llvm::orc::IRCompileLayer::IRCompiler;

std::unique_ptr<Compiler> compiler(llvm::CodeGenOpt::Level level) {
  llvm::InitializeNativeTarget();  // once per process; later calls do nothing
  llvm::InitializeNativeTargetAsmPrinter();
  llvm::Expected<std::unique_ptr<Compiler>> c = jit::make_object_compiler(jit::host_machine(level));
  REQUIRE(static_cast<bool>(c));
  return std::move(*c);
}

std::string bytes_of(Compiler& c, llvm::Module& m) {
  llvm::Expected<std::unique_ptr<llvm::MemoryBuffer>> bytes = c(m);
  REQUIRE(static_cast<bool>(bytes));
  return std::string((*bytes)->getBuffer());
}

// One object: the program's module for `entry`, unoptimised (the
// pipeline's job here is only instruction selection onwards).
std::string object(Compiler& c, llvm::TargetMachine& tm, const checked::Program& p,
                   jit::Entry entry, bool fast_isel) {
  llvm::LLVMContext ctx;
  std::unique_ptr<llvm::Module> m = jit::build_module(p, ctx, "p", entry, fast_isel).module;
  m->setDataLayout(tm.createDataLayout());
  m->setTargetTriple(tm.getTargetTriple().str());
  return bytes_of(c, *m);
}

TEST_CASE("a reused codegen pipeline writes the objects a fresh one writes") {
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

// The same over optimised modules (the JIT's O2 IR as `revolvec compile
// --emit llvm` prints it: the step entry and the vectorised batch entry),
// of the paper's programs, compiled in turn through one pipeline.
std::string object_of_ir(Compiler& c, const std::string& ir) {
  llvm::LLVMContext ctx;
  llvm::SMDiagnostic error;
  std::unique_ptr<llvm::Module> m = llvm::parseAssemblyString(ir, error, ctx);
  REQUIRE_MESSAGE(m != nullptr, error.getMessage().str());
  return bytes_of(c, *m);
}

TEST_CASE("a reused codegen pipeline writes the paper's optimised objects as a fresh one does") {
  std::unique_ptr<Compiler> reused = compiler(llvm::CodeGenOpt::Default);
  int compared = 0;
  for (const auto& entry : std::filesystem::directory_iterator(source_dir() / "examples/paper")) {
    FrontendResult r = check_file(entry.path().string(), envs::builtin_schemas());
    REQUIRE(r.ok());
    std::string ir = emit_llvm_ir(*r.checked, {OptLevel::O2});
    std::size_t batch = ir.find("; ModuleID", 1);  // the step module, then the batch module
    REQUIRE(batch != std::string::npos);
    for (const std::string& module : {ir.substr(0, batch), ir.substr(batch)}) {
      INFO(entry.path().filename().string());
      std::string once = object_of_ir(*reused, module);
      CHECK(once == object_of_ir(*compiler(llvm::CodeGenOpt::Default), module));
      ++compared;
    }
  }
  CHECK(compared == 20);
}

}  // namespace
}  // namespace rv::test
