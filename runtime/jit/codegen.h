// Checked program to LLVM IR: the module the JIT compiles.
//
// Two modules per program, named with a unique prefix, each holding the
// program's body and one entry point:
//   <p>_body(ptr noalias in, ptr noalias out, i64 stride)   internal, always inlined
//   <p>_step(ptr noalias slots, ptr noalias out)            one environment step
//   <p>_batch(ptr noalias in, ptr noalias out, i64 n, i64 stride)
// (separate modules because only the batch entry may use vector libm: the
// step entry must agree with the interpreter bit for bit).
// The body reads slot s of an environment at in[s * stride] and writes
// output k at out[k * stride], so the step entry calls it with stride 1 and
// the batch entry calls it for in + i, out + i over a struct-of-arrays layout
// (slot s of environment i at in[s * stride + i]), which the loop vectoriser
// can turn into SIMD code. Every operation mirrors runtime/semantics.h.
#pragma once

#include <memory>
#include <string>

#include "compiler/checked/checked.h"

namespace llvm {
class LLVMContext;
class Module;
}  // namespace llvm

namespace rv::jit {

enum class Entry { Step, Batch };

std::unique_ptr<llvm::Module> build_module(const checked::Program& program,
                                           llvm::LLVMContext& context, const std::string& prefix,
                                           Entry entry);

}  // namespace rv::jit
