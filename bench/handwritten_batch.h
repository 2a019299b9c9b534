// Box 13 batched, written by hand: the reference the JIT's batch entry is
// judged against on this machine. It does what the compiled program does
// per environment (the same IEEE operations, the same three libmvec exp
// calls), with AVX-512 intrinsics, 8 environments per iteration, so that
// "ns per environment at N = 1024" can be read as a ratio to hand-written
// vector code measured in the same run, not only against a fixed number
// that the host's load moves.
#pragma once

namespace rv::bench {

// The driving reward of box 13 over `n` environments (a multiple of 8) in
// struct-of-arrays layout: slot s of environment i at soa[s * n + i], and
// output k (0 the total, then the five components) at out[k * n + i].
// Call only when the CPU has AVX-512F.
void box13_avx512_batch(const double* soa, double* out, long n);

}  // namespace rv::bench
