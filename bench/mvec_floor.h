// The cost of box 13's transcendental functions alone, batched: a lower
// bound to compare the JIT's batched driving reward with (bench_reward).
#pragma once

// Median ns per element of exp, exp, exp and sqrt over n doubles with
// libmvec's AVX2 functions. Call only when the CPU has AVX2.
double exp3_sqrt_floor_ns(int n);
