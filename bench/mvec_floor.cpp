// A floor for box 13's batched cost: the three exponentials and one square
// root it computes per environment, through the same glibc vector functions
// (libmvec, 4 or 8 doubles per call) the JIT's batch entry calls, with
// nothing else. Compiled for AVX2 on its own (the 8-wide loop for AVX-512
// by a target attribute); callers check the CPU first.
#include "bench/mvec_floor.h"

#include <immintrin.h>

#include <algorithm>
#include <chrono>
#include <vector>

extern "C" __m256d _ZGVdN4v_exp(__m256d);
extern "C" __m512d _ZGVeN8v_exp(__m512d);

namespace {

struct Inputs {
  std::vector<double> a, b, c, d, out;
  explicit Inputs(int n) : a(n), b(n), c(n), d(n), out(n) {
    for (int i = 0; i < n; ++i) {
      a[i] = -0.001 * i;
      b[i] = -0.002 * i;
      c[i] = -0.5 + 0.0001 * i;
      d[i] = 0.01 * i;
    }
  }
};

void pass4(Inputs& v, int n) {
  for (int i = 0; i < n; i += 4) {
    __m256d x = _ZGVdN4v_exp(_mm256_loadu_pd(&v.a[i]));
    __m256d y = _ZGVdN4v_exp(_mm256_loadu_pd(&v.b[i]));
    __m256d z = _ZGVdN4v_exp(_mm256_loadu_pd(&v.c[i]));
    __m256d s = _mm256_sqrt_pd(_mm256_loadu_pd(&v.d[i]));
    _mm256_storeu_pd(&v.out[i], _mm256_add_pd(_mm256_add_pd(x, y), _mm256_add_pd(z, s)));
  }
}

__attribute__((target("avx512f"))) void pass8(Inputs& v, int n) {
  for (int i = 0; i < n; i += 8) {
    __m512d x = _ZGVeN8v_exp(_mm512_loadu_pd(&v.a[i]));
    __m512d y = _ZGVeN8v_exp(_mm512_loadu_pd(&v.b[i]));
    __m512d z = _ZGVeN8v_exp(_mm512_loadu_pd(&v.c[i]));
    __m512d s = _mm512_sqrt_pd(_mm512_loadu_pd(&v.d[i]));
    _mm512_storeu_pd(&v.out[i], _mm512_add_pd(_mm512_add_pd(x, y), _mm512_add_pd(z, s)));
  }
}

}  // namespace

double exp3_sqrt_floor_ns(int n, int width) {
  n -= n % 8;
  Inputs v(n);
  std::vector<double> ns;
  for (int rep = 0; rep < 31; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    for (int it = 0; it < 200; ++it) {
      if (width == 8) {
        pass8(v, n);
      } else {
        pass4(v, n);
      }
      asm volatile("" ::: "memory");
    }
    std::chrono::duration<double, std::nano> t = std::chrono::steady_clock::now() - t0;
    ns.push_back(t.count() / (200.0 * n));
  }
  std::sort(ns.begin(), ns.end());
  return ns[ns.size() / 2];
}
