// Box 13 batched, written by hand: the reference the JIT's batch entry is
// judged against on this machine. It does what the compiled program does
// per environment (the same IEEE operations, and exp as the JIT computes
// it: written out as runtime/jit/batch_exp.h's operations, its default, or
// as libmvec's 8-wide call), with AVX-512 intrinsics, 8 environments per
// iteration, so that "ns per environment at N = 1024" can be read as a
// ratio to hand-written vector code measured in the same run, not only
// against a fixed number that the host's load moves. It is built twice, by
// g++ and by clang 16 (bench/CMakeLists.txt), since the two compilers make
// code of different speed from it.
#pragma once

namespace rv::bench {

// The driving reward of box 13 over `n` environments (a multiple of 8) in
// struct-of-arrays layout: slot s of environment i at soa[s * n + i], and
// output k (0 the total, then the five components) at out[k * n + i].
// `libmvec_exp`: call libmvec's exp instead of writing batch_exp.h's out.
// Call only when the CPU has AVX-512F.
void box13_avx512_batch(const double* soa, double* out, long n, bool libmvec_exp);

// The same source built by clang 16 (bench/CMakeLists.txt), when
// REVOLVEC_CLANG_HAND is defined.
void box13_avx512_batch_clang(const double* soa, double* out, long n, bool libmvec_exp);

}  // namespace rv::bench
