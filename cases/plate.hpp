#pragma once
// The cantilever plate of Gray, Monaghan & Swift (2001), METHOD §6.2, shared by
// oscillating-plate and plate-under-load: L x H, clamped at x = 0 by a held insert behind it.
#include <nlohmann/json.hpp>

#include "src/io/probes_csv.hpp"
#include "src/scene/scene.hpp"
#include "src/scene/settings.hpp"

namespace sphfsi {

struct PlateSettings {
  Real plate_length = 0.2, plate_thickness = 0.02, clamp_length = 0.08;
  void bind(ParameterBinding& b);
};

/// Plate geometry (PlateSettings), material (Gray's plate) and the settings a plate run needs.
void declare_plate_parameters(Parameters& p);

/// The plate at rest: free part [0, L] x [-H/2, H/2], clamped insert [-clamp_length, 0) x the same
/// thickness; particles at cell centres of spacing dx. Probes: tip_ux, tip_uy (the free end's
/// mid-thickness particle(s)), kinetic and elastic energy.
Scene<2> build_plate(const Parameters& p, const std::string& case_name);

/// Zero crossings of tip_uy - offset after t = 0, linearly interpolated.
std::vector<double> zero_crossings(const ProbeTable& probes, const std::string& column, double offset);
/// The same for a series u(t) given as two vectors.
std::vector<double> zero_crossings(const std::vector<double>& time, const std::vector<double>& u, double offset);

}  // namespace sphfsi
