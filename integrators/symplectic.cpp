#include "integrators/symplectic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>


namespace sphfsi {

namespace {
const char* scheme_name(SymplecticScheme::Kind kind) {
  switch (kind) {
    case SymplecticScheme::Kind::kdk: return "kdk";
    case SymplecticScheme::Kind::kdk2: return "kdk2";
    case SymplecticScheme::Kind::symplectic: return "symplectic";
    case SymplecticScheme::Kind::verlet: return "verlet";
    case SymplecticScheme::Kind::dual: return "dual";
  }
  return "";
}
}  // namespace

std::optional<SymplecticScheme::Kind> SymplecticScheme::kind_named(const std::string& name) {
  for (Kind kind : {Kind::kdk, Kind::kdk2, Kind::symplectic, Kind::verlet, Kind::dual})
    if (name == scheme_name(kind)) return kind;
  return std::nullopt;
}

SymplecticScheme::SymplecticScheme(Kind kind, const IntegratorSettings& settings)
    : kind_(kind),
      implicit_(settings.implicit),
      verlet_steps_(settings.verlet_steps),
      advection_cfl_(settings.advection_cfl),
      substeps_(settings.substeps) {
  lattice_.step = settings.fixed_step;
  if (multirate() && kind_ != Kind::kdk2 && kind_ != Kind::dual)
    throw InputError("substeps = " + std::to_string(substeps_) + ": of the SPH codes' schemes only kdk2 and dual sub-cycle a fast part");
  if (substeps_ < 0) throw InputError("substeps = " + std::to_string(substeps_) + ": sub-steps are 0 (from the limits) or more");
  if (kind_ == Kind::verlet && verlet_steps_ < 1)
    throw InputError("verlet_steps = " + std::to_string(verlet_steps_) + ": the verlet scheme needs a forward-Euler step every 1 or more steps");
  if (kind_ == Kind::dual && !(advection_cfl_ > 0.0))
    throw InputError("advection_cfl = " + std::to_string(advection_cfl_) + ": the dual scheme needs advection steps above zero");
}

std::string SymplecticScheme::name() const { return scheme_name(kind_); }

std::string SymplecticScheme::notes() const {
  std::ostringstream out;
  if (kind_ == Kind::kdk)
    out << "rates taken at the half-kicked velocities and densities and reused by the next kick: first order in the terms that depend on them";
  if (kind_ == Kind::kdk2)
    out << "velocities kicked, positions, densities and stresses drifted with their rates at the half-kicked velocities; forces' velocity terms lagged";
  if (kind_ == Kind::verlet) out << "a forward-Euler step every " << verlet_steps_ << " steps";
  if (kind_ == Kind::dual)
    out << "kdk2 acoustic steps inside advection steps of " << advection_cfl_
        << " h / max(|v|, v_ref); the pair configuration (neighbours, kernel values and gradients) held over each "
           "advection step from its start: an approximation of f";
  if (multirate()) {
    out << (out.tellp() > 0 ? "; " : "") << "multi-rate: the fast part sub-cycled ";
    if (substeps_ > 0) out << substeps_ << " times a step";
    else out << "as often as its limit needs";
    out << " (r-RESPA), the slow rate's kicks at the step's ends";
  }
  if (implicit_) out << (out.tellp() > 0 ? "; " : "") << "ImEx: the system's implicit part by backward Euler over each kick that ends a stage";
  return out.str();
}

template <class F> void SymplecticScheme::for_each_position(F f) const {
  for (std::size_t r = 0; r < kinematics_.positions.size(); ++r) {
    const std::size_t q = kinematics_.positions[r].begin, v = kinematics_.velocities[r].begin;
    const std::size_t n = kinematics_.positions[r].end - q;
#pragma omp parallel for schedule(static) if (worth_a_team(n))
    for (std::size_t k = 0; k < n; ++k) f(q + k, v + k);
  }
}

void SymplecticScheme::start(OdeSystem& system, double t0, Real* y) {
  system_ = &system;
  y_ = y;
  lattice_.t0 = t_ = t0;
  kinematics_ = system.kinematics();
  const auto& q = kinematics_.positions;
  const auto& v = kinematics_.velocities;
  bool paired = !q.empty() && q.size() == v.size();
  for (std::size_t r = 0; paired && r < q.size(); ++r) paired = q[r].end - q[r].begin == v[r].end - v[r].begin;
  if (!paired) throw InputError("integrator " + name() + " needs a system whose state has positions and their velocities");
  if (implicit_ && !system.has_implicit_part()) throw InputError("ImEx " + name() + " needs a system with an implicit part");
  if (kind_ == Kind::dual && !system.can_hold_configuration())
    throw InputError("integrator dual needs a system that can hold its pair configuration (a scene with fluid)");
  ComponentRanges fixed = q;  // the components the kick leaves alone
  if (kind_ == Kind::symplectic) fixed.insert(fixed.end(), kinematics_.densities.begin(), kinematics_.densities.end());
  std::sort(fixed.begin(), fixed.end(), [](const ComponentRange& a, const ComponentRange& b) { return a.begin < b.begin; });
  kicked_ = kind_ == Kind::kdk2 || kind_ == Kind::dual ? v : complement(fixed, system.size());
  drifted_ = complement(kicked_, system.size());
  if (multirate()) {
    if (!system.has_fast_part()) throw InputError("multi-rate " + name() + " (substeps != 1) needs a system with a fast part");
    const ComponentRanges fast = system.fast_components();
    fast_kicked_ = intersection(kicked_, fast);
    fast_drifted_ = intersection(drifted_, fast);
    slow_drifted_ = intersection(drifted_, complement(fast, system.size()));
    slow_.assign(system.size(), 0.0);
    fast_.assign(system.size(), 0.0);
  }
  rate_.assign(system.size(), 0.0);
  implicit_rate_.assign(system.size(), 0.0);
  point_.assign(y, y + system.size());
  scratch_.assign(system.size(), 0.0);
}

void SymplecticScheme::evaluate(double t, const Real* y) {
  if (implicit_) system_->rhs_explicit(t, y, rate_.data());
  else system_->rhs(t, y, rate_.data());
  ++stats_.rhs_evaluations;
}

void SymplecticScheme::evaluate_slow(double t, const Real* y) {
  if (implicit_) system_->rhs_slow_explicit(t, y, slow_.data());
  else system_->rhs_slow(t, y, slow_.data());
  ++stats_.rhs_evaluations;
}

void SymplecticScheme::evaluate_fast(double t, const Real* y) {
  system_->rhs_fast(t, y, fast_.data());
  ++stats_.fast_evaluations;
}

void SymplecticScheme::add_implicit_rate() {
  std::vector<Real>& rate = multirate() ? slow_ : rate_;
  if (implicit_) for_each_component(system_->all_components(), [&](std::size_t k) { rate[k] += implicit_rate_[k]; });
}

double SymplecticScheme::stable_step() {
  return multirate() ? system_->max_multirate_step(t_, y_, substeps_) : system_->max_stable_step(t_, y_);
}

void SymplecticScheme::initialize(OdeSystem& system, double t0, Real* y) {
  start(system, t0, y);
  stats_ = {};
  lattice_.taken = 0;
  // kdk's first kick and verlet's first drift take f_I at y_0.
  if (implicit_ && kind_ != Kind::symplectic) system.rhs_implicit(t0, y, implicit_rate_.data());
  if (kind_ == Kind::dual) hold_configuration();
  if (multirate()) {
    evaluate_fast(t0, y);
    evaluate_slow(t0, y);
    add_implicit_rate();
  } else if (kind_ == Kind::kdk || kind_ == Kind::kdk2 || kind_ == Kind::dual) {
    evaluate(t0, y);
    add_implicit_rate();
  }
}

void SymplecticScheme::hold_configuration() {
  system_->hold_configuration(y_);
  configuration_.assign(y_, y_ + system_->size());
}

void SymplecticScheme::kdk_step(double dt) {
  const double t = t_ + dt;
  system_->increment(y_, 0.5 * dt, rate_.data(), y_, kicked_);
  if (kind_ == Kind::kdk) {
    for_each_position([&](std::size_t q, std::size_t v) { y_[q] += dt * (y_[v] + rate_[q] - point_[v]); });
  } else {
    evaluate(t_ + 0.5 * dt, y_);
    system_->increment(y_, dt, rate_.data(), y_, drifted_);
  }
  // The fields recomputed from the positions (density summation) at the drifted ones, before f
  // reads them; the last kick changes no position.
  system_->finish_stage(t, y_);
  std::copy(y_, y_ + system_->size(), point_.begin());
  evaluate(t, y_);
  system_->increment(y_, 0.5 * dt, rate_.data(), y_, kicked_);
  if (implicit_) {
    implicit_stage(*system_, t, 0.5 * dt, y_, implicit_rate_);
    add_implicit_rate();
  }
}

void SymplecticScheme::multirate_kdk_step(double dt, int m) {
  const double t = t_ + dt, h = dt / m;
  // The slow kick of every velocity; the slow part's drift with its rates at the half-kicked
  // velocities, which also give the fast part's slow drift rates (held over the sub-steps).
  system_->increment(y_, 0.5 * dt, slow_.data(), y_, kicked_);
  evaluate_slow(t_ + 0.5 * dt, y_);
  system_->increment(y_, dt, slow_.data(), y_, slow_drifted_);
  // kdk2 sub-steps; each end's fast rate kicks twice: the end of its sub-step, the next one's start.
  for (int k = 0; k < m; ++k) {
    system_->increment(y_, 0.5 * h, fast_.data(), y_, fast_kicked_);
    evaluate_fast(t_ + (k + 0.5) * h, y_);
    for_each_component(fast_drifted_, [&](std::size_t c) { rate_[c] = fast_[c] + slow_[c]; });
    system_->increment(y_, h, rate_.data(), y_, fast_drifted_);
    if (k + 1 == m) break;
    evaluate_fast(t_ + (k + 1) * h, y_);
    system_->increment(y_, 0.5 * h, fast_.data(), y_, fast_kicked_);
  }
  system_->finish_stage(t, y_);
  // Both rates at one point (the checkpoint's): the last fast kick and the slow one from there.
  std::copy(y_, y_ + system_->size(), point_.begin());
  evaluate_fast(t, y_);
  evaluate_slow(t, y_);
  system_->increment(y_, 0.5 * h, fast_.data(), y_, fast_kicked_);
  system_->increment(y_, 0.5 * dt, slow_.data(), y_, kicked_);
  if (implicit_) {
    implicit_stage(*system_, t, 0.5 * dt, y_, implicit_rate_);
    add_implicit_rate();
  }
}

void SymplecticScheme::symplectic_step(double dt) {
  // The predictor as pc's, into point_ (the midpoint).
  const double g = 0.5 * dt;
  system_->increment(y_, g, rate_.data(), point_.data(), system_->all_components());
  if (implicit_) implicit_stage(*system_, t_ + g, g, point_.data(), implicit_rate_);
  system_->finish_stage(t_ + g, point_.data());
  evaluate(t_ + g, point_.data());
  add_implicit_rate();
  const Real* half = point_.data();
  system_->increment(y_, dt, rate_.data(), y_, kicked_);
  for_each_component(kinematics_.densities, [&](std::size_t k) {
    const Real e = -dt * rate_[k] / half[k];
    y_[k] *= (2.0 - e) / (2.0 + e);
  });
  for_each_position([&](std::size_t q, std::size_t v) { y_[q] = half[q] + g * (y_[v] + rate_[q] - half[v]); });
  system_->finish_stage(t_ + dt, y_);
}

void SymplecticScheme::verlet_step(double dt) {
  const bool euler = stats_.steps % verlet_steps_ == 0;
  // From p_{n-1} over both steps: 2 dt at fixed steps, and consistent where the step changes.
  const double h = euler ? dt : stats_.last_step + dt;
  std::copy(y_, y_ + system_->size(), scratch_.begin());  // p_n: the next step's p_{n-1}
  for_each_position([&](std::size_t q, std::size_t v) {
    y_[q] += dt * rate_[q] + 0.5 * dt * dt * (rate_[v] + implicit_rate_[v]);
  });
  system_->increment(euler ? y_ : point_.data(), h, rate_.data(), y_, kicked_);
  if (implicit_) implicit_stage(*system_, t_ + dt, h, y_, implicit_rate_);
  point_.swap(scratch_);
  system_->finish_stage(t_ + dt, y_);
}

bool SymplecticScheme::advance_to(double t_out, const StopRequest& stop) {
  while (t_ < t_out) {
    try {
      step_to(t_out);
    } catch (const DivergenceError& e) {
      std::ostringstream msg;
      msg << e.what() << " (" << name() << " step " << stats_.steps + 1 << ", t = " << t_ << " s)";
      throw DivergenceError(msg.str());
    }
    if (t_ < t_out && stop && stop()) return false;
  }
  return true;
}

void SymplecticScheme::step_to(double t_out) {
  if (kind_ != Kind::dual) {
    acoustic_step(t_out);
    return;
  }
  hold_configuration();
  const double advection = advection_cfl_ * system_->max_advection_step(t_, y_);
  // A whole number of acoustic steps, at least one, that fits in the advection step: at the
  // fixed dt, or planned 1 % below the present limit, so that the limit's drift over the
  // advection step does not cost a step more (the steps are then made equal to its end).
  double t_end = t_out, limit = 0.0;
  if (lattice_.step > 0.0) {
    const long steps = std::max(1L, long(advection / lattice_.step + 1e-9));
    t_end = std::min(t_out, lattice_.t0 + double(lattice_.taken + steps) * lattice_.step);
  } else {
    limit = stable_step();  // the first acoustic step's too
    const double step = 0.99 * limit;
    const double planned = advection < step ? advection : std::floor(advection / step) * step;
    if (t_ + planned < t_out - 1e-9 * planned) t_end = t_ + planned;
  }
  acoustic_step(t_end, limit);
  while (t_ < t_end) acoustic_step(t_end);
  ++stats_.advection_steps;
}

void SymplecticScheme::acoustic_step(double t_end, double known_limit) {
  // kdk, kdk2 and dual reuse the last evaluation; the others take the rate at y_n first.
  if (kind_ == Kind::symplectic || kind_ == Kind::verlet) evaluate(t_, y_);
  const NextStep next = lattice_.next(t_, t_end, [&] {
    ++stats_.stability_limited;
    const double limit = known_limit > 0.0 ? known_limit : stable_step();
    if (kind_ != Kind::dual) return limit;
    // Equal steps to the advection step's end.
    const double rest = t_end - t_;
    return rest / std::ceil(rest / limit - 1e-9);
  });
  const double dt = next.t_next - t_;
  switch (kind_) {
    case Kind::kdk:
    case Kind::kdk2:
    case Kind::dual:
      if (multirate())
        multirate_kdk_step(dt, substeps_ > 0 ? substeps_ : std::max(1, int(std::ceil(dt / system_->max_fast_step(t_, y_) - 1e-9))));
      else
        kdk_step(dt);
      break;
    case Kind::symplectic: symplectic_step(dt); break;
    case Kind::verlet: verlet_step(dt); break;
  }
  ++stats_.steps;
  ++stats_.attempts;
  stats_.last_step = dt;
  lattice_.passed(next);
  t_ = next.t_next;
}

IntegratorState SymplecticScheme::save() const {
  IntegratorState s{{"t", t_}};
  lattice_.save(s);
  save_stats(stats_, s);
  return s;
}

IntegratorVectors SymplecticScheme::save_vectors() const {
  IntegratorVectors v;
  if (kind_ == Kind::kdk || kind_ == Kind::kdk2 || kind_ == Kind::dual) v["rate_point"] = point_;
  if (kind_ == Kind::dual) v["configuration"] = configuration_;
  if (kind_ == Kind::verlet) v["previous_state"] = point_;
  if (implicit_ && kind_ != Kind::symplectic) v["implicit_rate"] = implicit_rate_;
  return v;
}

void SymplecticScheme::restore(OdeSystem& system, const IntegratorState& s, const IntegratorVectors& vectors, Real* y) {
  start(system, s.at("t0"), y);
  t_ = s.at("t");
  lattice_.restore(s);
  stats_ = restore_stats(s);
  auto vector = [&](const char* name, std::vector<Real>& into) {
    const auto it = vectors.find(name);
    if (it == vectors.end() || it->second.size() != system.size())
      throw InputError(std::string("the checkpoint lacks the ") + this->name() + " integrator's vector '" + name + "'");
    into = it->second;
  };
  if (implicit_ && kind_ != Kind::symplectic) vector("implicit_rate", implicit_rate_);
  if (kind_ == Kind::verlet) vector("previous_state", point_);
  if (kind_ == Kind::dual) {
    // The configuration the kick's rate was taken with.
    vector("configuration", configuration_);
    system.hold_configuration(configuration_.data());
  }
  if (kind_ == Kind::kdk || kind_ == Kind::kdk2 || kind_ == Kind::dual) {
    // The kick's rate again, where it was taken (the system's state for increment with it).
    vector("rate_point", point_);
    const IntegratorStats counted = stats_;
    if (multirate()) {
      evaluate_fast(t_, point_.data());
      evaluate_slow(t_, point_.data());
    } else {
      evaluate(t_, point_.data());
    }
    stats_ = counted;
    add_implicit_rate();
  }
}

}  // namespace sphfsi
