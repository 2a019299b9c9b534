// The batch entry's exp (batch_exp.h): the method twice, in C++ and as IR.
#include "runtime/jit/batch_exp.h"

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Intrinsics.h>

#include <bit>
#include <cmath>
#include <cstdint>

namespace rv::jit {

namespace {
using C = BatchExpConstants;

// 2^k for an integral k in [-1022, 1023], from the low bits of k + kScaleBias.
double power_of_two(double k) {
  return std::bit_cast<double>(std::bit_cast<uint64_t>(k + C::kScaleBias) << 52);
}
}  // namespace

double batch_exp_reference(double x) {
  double xc = x > C::kHigh ? C::kHigh : x;
  xc = xc < C::kLow ? C::kLow : xc;
  double k = std::nearbyint(xc * C::kLog2e);  // default rounding: to nearest, ties to even
  double r = std::fma(k, -C::kLn2Hi, xc);
  r = std::fma(k, -C::kLn2Lo, r);
  constexpr auto c = C::taylor();
  double p = c[C::kDegree];
  for (int i = C::kDegree - 1; i >= 0; --i) p = std::fma(p, r, c[i]);
  double k1 = std::floor(k * 0.5);
  double y = p * power_of_two(k1) * power_of_two(k - k1);
  return std::isnan(x) ? x : y;
}

llvm::Value* emit_batch_exp(llvm::IRBuilderBase& b, llvm::Value* x) {
  llvm::Type* f64 = b.getDoubleTy();
  auto k = [&](double v) { return llvm::ConstantFP::get(f64, v); };
  auto fma = [&](llvm::Value* p, llvm::Value* q, llvm::Value* s) {
    return b.CreateIntrinsic(llvm::Intrinsic::fma, {f64}, {p, q, s});
  };
  auto power_of_two = [&](llvm::Value* e) {
    llvm::Value* bits = b.CreateBitCast(b.CreateFAdd(e, k(C::kScaleBias)), b.getInt64Ty());
    return b.CreateBitCast(b.CreateShl(bits, 52), f64);
  };
  llvm::Value* xc = b.CreateSelect(b.CreateFCmpOGT(x, k(C::kHigh)), k(C::kHigh), x);
  xc = b.CreateSelect(b.CreateFCmpOLT(xc, k(C::kLow)), k(C::kLow), xc);
  llvm::Value* n = b.CreateUnaryIntrinsic(llvm::Intrinsic::roundeven, b.CreateFMul(xc, k(C::kLog2e)));
  llvm::Value* r = fma(n, k(-C::kLn2Hi), xc);
  r = fma(n, k(-C::kLn2Lo), r);
  constexpr auto c = C::taylor();
  llvm::Value* p = k(c[C::kDegree]);
  for (int i = C::kDegree - 1; i >= 0; --i) p = fma(p, r, k(c[i]));
  llvm::Value* n1 = b.CreateUnaryIntrinsic(llvm::Intrinsic::floor, b.CreateFMul(n, k(0.5)));
  llvm::Value* y = b.CreateFMul(b.CreateFMul(p, power_of_two(n1)), power_of_two(b.CreateFSub(n, n1)));
  return b.CreateSelect(b.CreateFCmpUNO(x, x), x, y);
}

}  // namespace rv::jit
