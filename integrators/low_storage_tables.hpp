#pragma once
// Low-storage Runge-Kutta methods that ARKode does not ship, as Butcher tables for ERKStep: the
// methods TrixiParticles.jl recommends for SPH. Each is given by its published low-storage
// coefficients and turned into (A, b, c) by running its register recurrence on symbols.
#include <cstdio>  // arkode_butcher.h needs FILE
#include <arkode/arkode_butcher.h>

#include <string>
#include <vector>

namespace sphfsi {

/// The names of the tables below.
const std::vector<std::string>& low_storage_table_names();

/// The table by name (owned by the caller: ARKodeButcherTable_Free), or nullptr for a name not
/// among low_storage_table_names().
ARKodeButcherTable load_low_storage_table(const std::string& name);

}  // namespace sphfsi
