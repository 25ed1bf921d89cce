// The N_Vector of a CVODES run: a serial vector (SUNDIALS's own storage, clone and destroy)
// whose arithmetic is replaced by tight loops for the few states of a quarter car.
//
// With 4 to 10 states, SUNDIALS's serial operations cost their dispatch and special-case
// branches, not their arithmetic: an Adams step makes some 60 of them (the Nordsieck
// prediction alone q (q + 1) / 2). These replacements compute the same element-wise
// expressions without the branches, and provide the fused operations (linear combination,
// scale-add-multi, scale of a vector array) so that CVODES updates the whole Nordsieck array in
// one call instead of one call per column. Clones inherit the operations, so every vector of
// the run (corrections, weights, sensitivities) uses them.
#pragma once

#include <sundials/sundials_context.h>
#include <sundials/sundials_nvector.h>

namespace shockheat {

// A new serial N_Vector of length n with the small-vector operations (null when out of memory).
N_Vector new_small_vector(int n, SUNContext ctx);

}  // namespace shockheat
