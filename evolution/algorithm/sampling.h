// The random choices of the loop: seeded streams and fitness-weighted picks.
//
// Determinism: every choice draws from a stream derived from the run seed
// and the place it serves (generation, slot, attempt, purpose), never from a
// generator that advances through the run. A resumed run therefore makes
// exactly the choices an uninterrupted one would, wherever it was killed.
//
// Weighting (docs/evolution.md): scores are normalised to [0, 1] over the
// candidates, z = (f - min) / (max - min) (all 0 when they are equal), and
// candidate i is drawn with probability proportional to exp(z_i / T). With
// T = 0.5 the fittest candidate is e^2 = 7.4 times as likely as the least
// fit; any fitness scale (Eq. 2 in [-1, 1], velocities, Elo around 1500)
// gives the same preferences.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "compiler/support/random.h"

namespace rv::evo {


enum class Purpose : uint64_t { Plan = 1, Operator = 2, Init = 3, Feedback = 4, TrainSeed = 5, FinalSeed = 6 };

// The stream for one decision.
Rng stream(uint64_t run_seed, int generation, int slot, int attempt, Purpose purpose);

// exp(z_i / temperature) with z the min-max normalised scores; sums to 1.
std::vector<double> softmax_weights(std::span<const double> scores, double temperature);

// An index drawn with probability weights[i] / sum(weights).
std::size_t weighted_pick(std::span<const double> weights, Rng& rng);

}  // namespace rv::evo
