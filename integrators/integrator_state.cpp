#include "integrators/integrator.hpp"

namespace sphfsi {

namespace {
// One list of the statistics' names, for both directions.
template <class Stats, class F> void for_each_stat(Stats& s, F&& f) {
  f("steps", s.steps);
  f("attempts", s.attempts);
  f("error_failures", s.error_failures);
  f("stability_limited", s.stability_limited);
  f("accuracy_limited", s.accuracy_limited);
  f("rhs_evaluations", s.rhs_evaluations);
  f("fast_evaluations", s.fast_evaluations);
  f("advection_steps", s.advection_steps);
}
}  // namespace

void save_stats(const IntegratorStats& stats, IntegratorState& state) {
  for_each_stat(stats, [&](const char* name, long v) { state[std::string("stats.") + name] = double(v); });
  state["stats.last_step"] = stats.last_step;
}

IntegratorStats restore_stats(const IntegratorState& state) {
  IntegratorStats s;
  // A statistic a checkpoint of an older version lacks starts at 0.
  for_each_stat(s, [&](const char* name, long& v) {
    const auto it = state.find(std::string("stats.") + name);
    v = it == state.end() ? 0 : long(it->second);
  });
  s.last_step = state.at("stats.last_step");
  return s;
}

}  // namespace sphfsi
