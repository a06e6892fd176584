#pragma once
// ARKode's vector operations on all cores. ARKode steps a serial N_Vector; its element-wise
// operations and norms then ran on one thread, a fifth of a BS3 dam break's time
// (docs/performance.md, "ARKode's vector operations threaded"). These replace them on a serial vector: the element-
// wise ones split over the threads (each component computed as the serial code computes it),
// the sums of the norms over fixed blocks added in block order, so that a run's adaptive steps,
// and its results, do not depend on the number of threads.
#include <sundials/sundials_nvector.h>

namespace sphfsi {

/// Gives `v`, a serial vector, the threaded operations; its clones (ARKode's work vectors)
/// inherit them.
void use_threaded_operations(N_Vector v);

}  // namespace sphfsi
