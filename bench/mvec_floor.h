// The cost of box 13's transcendental functions alone, batched: a lower
// bound to compare the JIT's batched driving reward with (bench_reward).
#pragma once

// Median ns per element of exp, exp, exp and sqrt over n doubles with
// libmvec's 4-wide AVX2 (`width` 4) or 8-wide AVX-512 (`width` 8)
// functions. Call only when the CPU has AVX2, or AVX-512F for width 8.
double exp3_sqrt_floor_ns(int n, int width);
