// Box 13 batched by hand (handwritten_batch.h). Each line mirrors a line of
// examples/paper/box13_revolve_driving.rv, with the rewrites a careful
// engineer (and LLVM) makes that keep every bit: -x / 0.5 as -2 * x and
// -x / 0.1 as x / -0.1. Compiled with -O2 and an AVX-512 target attribute,
// so the rest of the bench needs no such flags.
#include "bench/handwritten_batch.h"

#include <immintrin.h>

#include "runtime/jit/batch_exp.h"

extern "C" __m512d _ZGVeN8v_exp(__m512d);

namespace rv::bench {

namespace {

#define RV_AVX512 __attribute__((target("avx512f")))

RV_AVX512 inline __m512d splat(double x) { return _mm512_set1_pd(x); }

// std of the four steering commands (slots 12..15), population form.
RV_AVX512 inline __m512d std4(const double* soa, long n, long i) {
  __m512d a0 = _mm512_loadu_pd(soa + 12 * n + i), a1 = _mm512_loadu_pd(soa + 13 * n + i);
  __m512d a2 = _mm512_loadu_pd(soa + 14 * n + i), a3 = _mm512_loadu_pd(soa + 15 * n + i);
  __m512d mean = _mm512_mul_pd(_mm512_add_pd(_mm512_add_pd(_mm512_add_pd(a0, a1), a2), a3), splat(0.25));
  __m512d d0 = _mm512_sub_pd(a0, mean), d1 = _mm512_sub_pd(a1, mean);
  __m512d d2 = _mm512_sub_pd(a2, mean), d3 = _mm512_sub_pd(a3, mean);
  __m512d ss = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(d0, d0), _mm512_mul_pd(d1, d1)), _mm512_mul_pd(d2, d2));
  ss = _mm512_add_pd(ss, _mm512_mul_pd(d3, d3));
  return _mm512_sqrt_pd(_mm512_mul_pd(ss, splat(0.25)));
}

using Exp = rv::jit::BatchExpConstants;

// 2^e for integral e in [-1022, 1023] (batch_exp.cpp's power_of_two).
RV_AVX512 inline __m512d power_of_two(__m512d e) {
  __m512i bits = _mm512_castpd_si512(_mm512_add_pd(e, splat(Exp::kScaleBias)));
  return _mm512_castsi512_pd(_mm512_slli_epi64(bits, 52));
}

// batch_exp.h's method, operation for operation.
RV_AVX512 inline __m512d written_out_exp(__m512d x) {
  __m512d xc = _mm512_mask_mov_pd(x, _mm512_cmp_pd_mask(x, splat(Exp::kHigh), _CMP_GT_OQ), splat(Exp::kHigh));
  xc = _mm512_mask_mov_pd(xc, _mm512_cmp_pd_mask(xc, splat(Exp::kLow), _CMP_LT_OQ), splat(Exp::kLow));
  __m512d k = _mm512_roundscale_pd(_mm512_mul_pd(xc, splat(Exp::kLog2e)), _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512d r = _mm512_fmadd_pd(k, splat(-Exp::kLn2Hi), xc);
  r = _mm512_fmadd_pd(k, splat(-Exp::kLn2Lo), r);
  constexpr auto c = Exp::taylor();
  __m512d p = splat(c[Exp::kDegree]);
#pragma GCC unroll 16  // g++ -O2 keeps the loop otherwise (4.0 against 3.7 ns per environment)
  for (int i = Exp::kDegree - 1; i >= 0; --i) p = _mm512_fmadd_pd(p, r, splat(c[i]));
  __m512d k1 = _mm512_roundscale_pd(_mm512_mul_pd(k, splat(0.5)), _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
  __m512d y = _mm512_mul_pd(_mm512_mul_pd(p, power_of_two(k1)), power_of_two(_mm512_sub_pd(k, k1)));
  return _mm512_mask_mov_pd(y, _mm512_cmp_pd_mask(x, x, _CMP_UNORD_Q), x);
}

// clip(x, lo, hi) as the language defines it: NaN passes through.
RV_AVX512 inline __m512d clip(__m512d x, double lo, double hi) {
  __mmask8 below = _mm512_cmp_pd_mask(x, splat(lo), _CMP_LT_OQ);
  x = _mm512_mask_mov_pd(x, below, splat(lo));
  __mmask8 above = _mm512_cmp_pd_mask(x, splat(hi), _CMP_GT_OQ);
  return _mm512_mask_mov_pd(x, above, splat(hi));
}

// Driving slots: speed 6, collision 7, min_pos 8, action_list 12..15.
template <__m512d (*exp)(__m512d)>
RV_AVX512 void box13_batch(const double* soa, double* out, long n) {
  for (long i = 0; i < n; i += 8) {
    __m512d steering_std = std4(soa, n, i);  // first, as the JIT orders it: fewer values live across the calls
    __m512d speed = _mm512_loadu_pd(soa + 6 * n + i);
    __mmask8 collision = _mm512_cmp_pd_mask(_mm512_loadu_pd(soa + 7 * n + i), _mm512_setzero_pd(), _CMP_NEQ_UQ);
    __mmask8 slow = _mm512_cmp_pd_mask(speed, splat(4.5), _CMP_LT_OQ);
    __m512d collision_penalty = _mm512_maskz_mov_pd(collision, splat(-100.0));
    __m512d inactivity_penalty = _mm512_maskz_mov_pd(slow, splat(-10.0));
    __mmask8 in_range = _mm512_cmp_pd_mask(speed, splat(9.0), _CMP_GE_OQ) &
                        _mm512_cmp_pd_mask(speed, splat(10.5), _CMP_LE_OQ);
    __m512d score = _mm512_sub_pd(splat(1.0), _mm512_div_pd(_mm512_abs_pd(_mm512_sub_pd(speed, splat(9.75))), splat(1.75)));
    // -score / 0.5 is -2 * score exactly: the else branch (-1) becomes 2.
    __m512d e = exp(_mm512_mask_mul_pd(splat(2.0), in_range, score, splat(-2.0)));
    __m512d speed_reward = _mm512_mul_pd(splat(2.0), _mm512_div_pd(splat(1.0), _mm512_add_pd(splat(1.0), e)));
    __m512d position_reward = exp(_mm512_div_pd(_mm512_loadu_pd(soa + 8 * n + i), splat(-0.1)));
    __m512d smoothness_reward = _mm512_mul_pd(splat(0.5), exp(_mm512_div_pd(steering_std, splat(-0.1))));
    __m512d raw = _mm512_add_pd(_mm512_add_pd(collision_penalty, inactivity_penalty), speed_reward);
    raw = _mm512_add_pd(_mm512_add_pd(raw, position_reward), smoothness_reward);
    raw = _mm512_mask_mov_pd(raw, slow, inactivity_penalty);
    raw = _mm512_mask_mov_pd(raw, collision, collision_penalty);
    _mm512_storeu_pd(out + i, clip(raw, -1.0, 1.0));
    _mm512_storeu_pd(out + 1 * n + i, collision_penalty);
    _mm512_storeu_pd(out + 2 * n + i, inactivity_penalty);
    _mm512_storeu_pd(out + 3 * n + i, speed_reward);
    _mm512_storeu_pd(out + 4 * n + i, position_reward);
    _mm512_storeu_pd(out + 5 * n + i, smoothness_reward);
  }
}

}  // namespace

void box13_avx512_batch(const double* soa, double* out, long n, bool libmvec_exp) {
  if (libmvec_exp) {
    box13_batch<_ZGVeN8v_exp>(soa, out, n);
  } else {
    box13_batch<written_out_exp>(soa, out, n);
  }
}

}  // namespace rv::bench
