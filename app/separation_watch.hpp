#pragma once
// A solid particle breaking away from its body, looked for after every step: the first one
// seen is reported (stderr and run.json's `separation`), the progress line shows how many there
// are, and with on_separation = stop the run ends there.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "rhs/sph_rhs.hpp"

namespace sphfsi {

template <int D> class SeparationWatch {
 public:
  SeparationWatch(const Scene<D>& scene, const SphRhs<D>& rhs, bool progress_line)
      : scene_(scene), rhs_(rhs), progress_line_(progress_line) {}

  /// Looks at state y at time t; true when the run is to stop here (on_separation = stop).
  bool check(const Real* y, double t) {
    if (!scene_.has_solid()) return false;
    const SolidOptions& so = scene_.solid_options;
    const auto s = rhs_.separated_solid(y, so.separation_distance);
    now_ = s.count;
    max_ = std::max(max_, s.count);
    if (s.count > 0 && first_.is_null()) {
      first_ = {{"time_s", t}, {"particle", s.particle}, {"nearest_over_spacing", s.nearest},
                {"body", scene_.bodies[std::size_t(scene_.particles.body[s.particle])]}};
      std::ostringstream msg;
      msg << "solid particle " << s.particle << " broke away from its body at t = " << t
          << " s (its nearest particle of the " << first_["body"].get<std::string>() << " " << s.nearest
          << " spacings away, over separation_distance = " << so.separation_distance << ")";
      first_["message"] = msg.str();
      if (!so.stop_on_separation) {  // else the run's last line says it
        if (progress_line_) std::fprintf(stderr, "\n");
        std::cerr << "sphfsi: warning: " << msg.str() << "; the run goes on (on_separation = stop ends it there)\n";
      }
    }
    stop_ = so.stop_on_separation && s.count > 0;
    return stop_;
  }
  bool stop() const { return stop_; }
  bool seen() const { return !first_.is_null(); }
  Index now() const { return now_; }
  std::string message() const { return first_["message"].get<std::string>(); }
  /// run.json's `separation`: the first, the most at once, how many at the end.
  nlohmann::json record() const { return {{"first", first_}, {"count_max", max_}, {"count_at_end", now_}}; }

 private:
  const Scene<D>& scene_;
  const SphRhs<D>& rhs_;
  bool progress_line_;
  Index now_ = 0, max_ = 0;
  nlohmann::json first_;
  bool stop_ = false;
};

}  // namespace sphfsi
