// Which of glibc's vector math functions (libmvec) the loop vectoriser may
// call in a program's batch entry. LLVM 16's built-in table lists only the
// 2- and 4-wide variants of exp, log, sin, cos and pow. glibc 2.35 added
// tanh, atan, atan2, expm1, log1p, log2 and log10, and every function has an
// 8-wide AVX-512 variant as well; rewards use tanh and friends often, and on
// an AVX-512 machine the 8-wide variants halve the cost of the transcendental
// calls that dominate a batched reward. This table adds the variants the
// running libmvec exports, the 8-wide ones only when the host has AVX-512.
#pragma once

#include <llvm/Analysis/TargetLibraryInfo.h>

#include <vector>

namespace rv::jit {

struct VectorLibrary {
  std::vector<llvm::VecDesc> extra;  // beyond LLVM's LIBMVEC_X86 table
  bool wide = false;                 // 8-wide variants in use: prefer 512-bit vectors
};

// Probed once per process; empty when libmvec is absent (scalar calls then).
const VectorLibrary& vector_library();

}  // namespace rv::jit
