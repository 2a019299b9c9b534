// Helpers for the runtime tests: checking generated programs, random
// environment inputs with the awkward values (zeros of both signs,
// subnormals, huge values, infinities, NaN), and comparing outputs.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "compiler/checked/checked.h"
#include "compiler/frontend.h"
#include "compiler/generate/random_program.h"
#include "compiler/schema/schema.h"
#include "compiler/support/random.h"

namespace rv::test {

// Prints a generated program and runs the front end on the text.
FrontendResult check_generated(const Schema& schema, uint64_t seed, const GeneratorOptions& generator = {});

// One random slot array for `schema`, with special values mixed in.
std::vector<double> random_slots(const Schema& schema, rv::Rng& rng);

// A struct-of-arrays batch from per-environment slot arrays: slot s of
// environment i at [s * stride + i].
std::vector<double> soa(const std::vector<std::vector<double>>& envs, uint32_t slots, int stride);

// Equal bits, or both NaN.
bool same_value(double a, double b);

// Distance in units in the last place (both finite), huge when signs differ.
uint64_t ulp_distance(double a, double b);

// Evaluates `expr` (a float expression over the driving task's speed and
// episode_step_counter) with the interpreter and the JIT at O0 and O2,
// requires agreement bit for bit, and returns the value.
double eval_on_driving(const std::string& expr, double speed = 0.0, double steps = 0.0);

}  // namespace rv::test
