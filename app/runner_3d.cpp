// The 2D and 3D drivers compile in separate units so the build runs them in parallel.
#include "app/run_scene.hpp"

namespace sphfsi {
template int run_scene<3>(const RunSetup&);
}
