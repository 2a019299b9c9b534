// The batch entry's own exp. Every reward in the paper (examples/paper/)
// uses exp and no other transcendental function, so in a batched reward the
// exp calls are most of the time. Called through libmvec, each is a call
// that ends the vectoriser's view: live vectors are spilled around it, and
// the vector body (libmvec) and the scalar remainder (glibc) compute
// different last bits. Written out here as plain IEEE operations instead, it
// becomes part of the loop like any arithmetic: no call, the same bits in
// every lane and in the remainder (so an environment's result does not depend
// on N or on its position); each step is one correctly rounded IEEE
// operation, so other hosts should compute the same bits too.
//
// The method: k = roundeven(x / ln 2); r = x - k ln 2 in two FMA steps
// (Cody-Waite, ln 2 split so that k * hi is exact); exp(r) by its Taylor
// series to degree 13 in Horner form (|r| <= ln 2 / 2: truncation below
// 0.02 ulp); then scaled by 2^k as 2^(k/2) * 2^(k - k/2), so that both
// factors are normal numbers, the first product is exact and a subnormal
// result is rounded once. x is clamped to [-746, 710] first, which makes
// results beyond the range 0 and inf by the same arithmetic; NaN passes
// through. Measured within 1 ulp of glibc's exp over its whole range
// (tests/unit/batch_exp_test.cpp).
#pragma once

#include <array>

namespace llvm {
class Value;
class IRBuilderBase;
}  // namespace llvm

namespace rv::jit {

struct BatchExpConstants {
  static constexpr double kHigh = 710.0;    // exp(710) overflows
  static constexpr double kLow = -746.0;    // exp(-746) is below half the least subnormal
  static constexpr double kLog2e = 0x1.71547652b82fep0;
  static constexpr double kLn2Hi = 0x1.62e42fee00000p-1;   // 32 significant bits
  static constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;  // ln 2 - kLn2Hi
  static constexpr double kScaleBias = 0x1.8p52 + 1023;    // k + this holds k + 1023 in its low bits
  static constexpr int kDegree = 13;
  // 1/i!, as the repeated division computes it (the JIT and the reference use these same values).
  static constexpr std::array<double, kDegree + 1> taylor() {
    std::array<double, kDegree + 1> c{};
    c[0] = 1.0;
    for (int i = 1; i <= kDegree; ++i) c[i] = c[i - 1] / i;
    return c;
  }
};

// The method in C++, one double at a time: what the emitted code computes,
// bit for bit (tests compare the two).
double batch_exp_reference(double x);

// Emits the method for `x` (a double) at the builder's insertion point.
llvm::Value* emit_batch_exp(llvm::IRBuilderBase& b, llvm::Value* x);

}  // namespace rv::jit
