// A reward program compiled to native code by LLVM's ORC JIT.
//
// This is what the training loop calls on every environment step, so the
// handle is a thin wrapper over two function pointers: calls take no lock,
// allocate nothing, and are safe from any number of threads (the code is
// pure: it reads the slots and writes the outputs, nothing else). The
// handle is move-only and owns its code through one ResourceTracker per
// compiled program, shared with the process-wide compile cache: compiling
// the same program twice (same checked form, same options) returns the same
// code, and the code is freed when the last handle to it dies.
//
// No LLVM header is included here; runtime/jit/jit.cpp holds all of it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "compiler/checked/checked.h"

namespace rv {

enum class OptLevel { O0, O2 };

struct CompileOptions {
  OptLevel opt = OptLevel::O2;  // O0: fastest compile (checks, `revolvec eval`); O2: training
  // Let the batch entry use vector math at O2: libmvec's vector log, sin,
  // cos, tanh, ... (within 4 ulp of libm) and exp as below. The step entry
  // always calls scalar libm.
  bool vector_math = true;
  // With vector_math: the batch entry's exp written out as plain operations
  // (runtime/jit/batch_exp.h: within 1 ulp of libm, no call, the same bits
  // in every lane) instead of libmvec's vector exp.
  bool inline_exp = true;
  // O2 only: run the step entry through LLVM's whole per-module O2 pipeline
  // instead of jit.cpp's short step pipelines. Slower to compile, and no
  // faster on the paper's programs; bench_pipeline compares the two.
  bool whole_pipeline = false;
};

namespace jit {
struct CodeBlock;  // the JIT-owned code of one program
}

class CompiledReward {
 public:
  using StepFn = void (*)(const double* slots, double* out);
  using BatchFn = void (*)(const double* in, double* out, int64_t n, int64_t stride);

  CompiledReward(CompiledReward&&) noexcept;
  CompiledReward& operator=(CompiledReward&&) noexcept;
  CompiledReward(const CompiledReward&) = delete;
  CompiledReward& operator=(const CompiledReward&) = delete;
  ~CompiledReward();

  // out[0] = total, out[1 + k] = component k; a `success = c` output is
  // the last, named "success" (1.0 or 0.0).
  const std::vector<std::string>& output_names() const { return output_names_; }
  bool has_success_output() const { return success_output_; }
  std::size_t output_count() const { return output_names_.size(); }
  uint32_t slot_count() const { return slot_count_; }

  // One environment step: `slots` holds slot_count() values, `out`
  // output_count().
  void evaluate(const double* slots, double* out) const { step_(slots, out); }

  // n environments at once, struct of arrays: slot s of environment i at
  // in[s * stride + i], output k at out[k * stride + i]; stride >= n. The
  // batch entry is compiled on the first call (thread-safe).
  void evaluate_batch(const double* in, double* out, int64_t n, int64_t stride) const;

  StepFn step_function() const { return step_; }

 private:
  friend CompiledReward compile_reward(const checked::Program&, const CompileOptions&);
  CompiledReward(std::shared_ptr<jit::CodeBlock> code, std::vector<std::string> names,
                 uint32_t slots, bool success_output);

  std::shared_ptr<jit::CodeBlock> code_;
  std::vector<std::string> output_names_;
  uint32_t slot_count_ = 0;
  bool success_output_ = false;
  StepFn step_ = nullptr;
};

// Compiles `program` (or returns the cached code for an identical program
// and options). Throws std::runtime_error if LLVM fails, which is a bug.
CompiledReward compile_reward(const checked::Program& program, const CompileOptions& options = {});

// The optimised LLVM IR, or the host assembly, of a program (for
// `revolvec compile --emit llvm|asm`).
std::string emit_llvm_ir(const checked::Program& program, const CompileOptions& options = {});
std::string emit_assembly(const checked::Program& program, const CompileOptions& options = {});

struct JitStats {
  std::size_t compiles = 0;    // programs compiled by LLVM
  std::size_t cache_hits = 0;  // compile_reward calls answered from the cache
  std::size_t live = 0;        // programs whose code is currently loaded
};
JitStats jit_stats();

}  // namespace rv
