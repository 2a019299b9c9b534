// Checked program to LLVM IR: the module the JIT compiles.
//
// Two modules per program, named with a unique prefix, one per entry point:
//   <p>_step(ptr noalias slots, ptr noalias out)            one environment step
//   <p>_batch(ptr noalias in, ptr noalias out, i64 n, i64 stride)
//     with <p>_body(ptr noalias in, ptr noalias out, i64 stride), internal,
//     always inlined into the batch loop
// (separate modules because only the batch entry may use vector libm: the
// step entry must agree with the interpreter bit for bit).
// The body reads slot s of an environment at in[s * stride] and writes
// output k at out[k * stride]; the step entry is the same code with stride
// 1, and the batch entry calls the body for in + i, out + i over a
// struct-of-arrays layout (slot s of environment i at in[s * stride + i]),
// which the loop vectoriser can turn into SIMD code. Every operation mirrors
// runtime/semantics.h.
//
// `inline_exp` (batch entry only, for a loop the vectoriser will widen)
// writes exp out as batch_exp.h's plain operations instead of calling libm.
//
// `fast_isel` (for O0, which runs no IR passes) spells the few operations
// x86 FastISel cannot select (fabs, floor, copysign, frem, saturating
// conversion, ...) with instructions and libm calls it can, with the same
// results, so that none of them sends its block to the SelectionDAG
// selector. (Calls still do: under the large code model, LLVM's JIT default
// on x86-64, FastISel lowers no call.)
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

struct LoweredModule {
  std::unique_ptr<llvm::Module> module;
  // Whether the code has a loop: always for the batch entry; for the step
  // entry only when a vector operation spans more than a few elements
  // (shorter ones are written out), and otherwise O2 skips its loop passes.
  bool has_loops = false;
};

LoweredModule build_module(const checked::Program& program, llvm::LLVMContext& context,
                           const std::string& prefix, Entry entry, bool fast_isel = false,
                           bool inline_exp = false);

}  // namespace rv::jit
