// The right-hand side compiled once for 3D (its declaration in sph_rhs.hpp keeps other units
// from instantiating it again); the 2D and 3D units build in parallel.
#include "rhs/sph_rhs.hpp"

namespace sphfsi {
template class SphRhs<3>;
}
