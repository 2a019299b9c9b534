// The benchmark's baseline: three of the paper's rewards written by hand in
// C++ (compiled with -O2), with the same slot layout and output order as the
// compiled programs, so a call costs what a careful engineer's code costs.
#pragma once

namespace rv::bench {

void box13_handwritten(const double* slots, double* out);  // driving
void box15_handwritten(const double* slots, double* out);  // humanoid
void box17_handwritten(const double* slots, double* out);  // door

}  // namespace rv::bench
