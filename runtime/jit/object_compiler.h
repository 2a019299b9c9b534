// Machine code from optimised IR: LLVM's code generator pipeline, built once
// per JIT and run again for every module.
//
// ORC's SimpleCompiler builds a new legacy pass manager with the whole
// codegen pipeline (instruction selection, register allocation, the
// assembler) for every module it compiles. For a reward program that was a
// sixth of the compile time at O0 and a fifth at O2, and most of a small
// program's: the pipeline's construction, pass scheduling and
// analysis-usage queries are the same every time. This
// compiler builds the pipeline once and keeps it. LLVM supports running one
// codegen pass manager over many modules: the machine module info resets its
// MC context at the end of each run, the assembly printer re-initialises the
// object file sections and drops its per-module handlers, and the object
// streamer resets its assembler after writing each object. The object bytes
// are written into a buffer that is handed to the linker and replaced.
// Runs are serialised by a mutex (the pipeline is one object).
#pragma once

#include <llvm/ExecutionEngine/Orc/IRCompileLayer.h>
#include <llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h>

#include <memory>

namespace rv::jit {

// The machine every reward is compiled for: this host's CPU and features,
// IEEE arithmetic without contraction into FMA, the small code model with
// PIC (program_memory.h says why that is safe).
llvm::orc::JITTargetMachineBuilder host_machine(llvm::CodeGenOpt::Level level);

// For LLJITBuilder::setCompileFunctionCreator: a compiler for the target
// the builder describes, or the error that kept the pipeline from being
// built.
llvm::Expected<std::unique_ptr<llvm::orc::IRCompileLayer::IRCompiler>> make_object_compiler(
    llvm::orc::JITTargetMachineBuilder machine);

}  // namespace rv::jit
