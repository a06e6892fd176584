#include "cases/user_probes.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "cases/common.hpp"
#include "src/kernels/cubic_spline.hpp"
#include "src/kernels/wendland_c2.hpp"

namespace sphfsi {
namespace {

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

/// W(r) of the scene's kernel at its (largest) smoothing length.
template <int D> std::function<Real(Real)> scene_kernel(const Scene<D>& s) {
  const Real h = s.options.smoothing_length;
  if (s.options.kernel == KernelKind::wendland_c2) return [k = WendlandC2<D>(h)](Real r) { return k.value(r); };
  return [k = CubicSpline<D>(h)](Real r) { return k.value(r); };
}

/// Kernel sums at x over the particles `take` accepts: sum V W f(i) and sum V W, with V = m / rho.
template <int D, class Take, class Field>
std::pair<Real, Real> kernel_sums(const ProbeContext<D>& c, const std::function<Real(Real)>& W, Real support,
                                  const Vec<D>& x, Take take, Field field) {
  Real sum = 0.0, weight = 0.0;
  for (Index i = 0; i < c.scene.particles.size(); ++i) {
    if (!take(c.scene.particles.kind[i])) continue;
    const Real r = (c.position[i] - x).norm();
    if (r >= support) continue;
    const Real w = W(r) * c.scene.particles.mass[i] / c.density[i];
    sum += w * field(i);
    weight += w;
  }
  return {sum, weight};
}

}  // namespace

template <int D> void add_user_probes(Scene<D>& s, const std::string& spec) {
  std::set<std::string> columns;
  for (const auto& p : s.probes) columns.insert(p.name);
  std::stringstream items(spec);
  std::string item;
  int number = 0;
  while (std::getline(items, item, ';')) {
    item = trimmed(item);
    if (item.empty()) continue;
    ++number;
    const std::string where = "probes: '" + item + "': ";
    const auto open = item.find('('), close = item.rfind(')');
    if (open == std::string::npos || close != item.size() - 1 || close < open)
      throw InputError(where + "write it as [NAME=]KIND(ARGS), KIND pressure, level or velocity");
    std::string head = trimmed(item.substr(0, open)), name;
    if (const auto eq = head.find('='); eq != std::string::npos) name = trimmed(head.substr(0, eq)), head = trimmed(head.substr(eq + 1));
    const std::string& kind = head;
    if (kind != "pressure" && kind != "level" && kind != "velocity")
      throw InputError(where + "unknown kind '" + kind + "' (pressure, level or velocity)");
    if (name.empty()) name = kind + std::to_string(number);
    if (!std::all_of(name.begin(), name.end(), [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; }))
      throw InputError(where + "a name is letters, digits and '_'");
    std::vector<Real> args;
    std::stringstream list(item.substr(open + 1, close - open - 1));
    for (std::string a; std::getline(list, a, ',');) {
      a = trimmed(a);
      std::size_t used = 0;
      Real v = 0.0;
      try {
        v = std::stod(a, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != a.size() || !std::isfinite(v)) throw InputError(where + "'" + a + "' is not a number");
      args.push_back(v);
    }
    const std::size_t wanted = kind == "pressure" ? 2 * D : kind == "level" ? 1 : D;
    if (args.size() != wanted)
      throw InputError(where + kind + " takes " + std::to_string(wanted) + " numbers in " + std::to_string(D) + "D (" +
                       (kind == "pressure" ? (D == 2 ? "x, y, size_x, size_y" : "x, y, z, size_x, size_y, size_z")
                                           : kind == "level" ? "x" : (D == 2 ? "x, y" : "x, y, z")) + ")");
    Vec<D> x = s.domain_min;  // a level gauge's point: x and the domain's bottom
    for (int d = 0; d < (kind == "level" ? 1 : D); ++d) x[d] = args[std::size_t(d)];
    if ((x.array() < s.domain_min.array()).any() || (x.array() > s.domain_max.array()).any())
      throw InputError(where + "the point is outside the domain");
    auto add_column = [&](const std::string& column, std::function<Real(const ProbeContext<D>&)> f) {
      if (!columns.insert(column).second) throw InputError(where + "a column " + column + " is there already");
      s.probes.push_back({column, std::move(f)});
    };
    const auto W = scene_kernel(s);
    const Real support = 2.0 * s.options.smoothing_length;
    const auto fluid = [](Kind k) { return k == Kind::fluid; };
    if (kind == "level") {
      add_column(name + "_m", water_level_probe<D>(args[0], s.spacing));
    } else if (kind == "pressure") {
      // Sample points about a half spacing apart (one along an axis of zero extent) over the
      // sensor's box.
      std::vector<Vec<D>> points(1, x);
      for (int d = 0; d < D; ++d) {
        const Real size = args[std::size_t(D + d)];
        if (!(size >= 0.0)) throw InputError(where + "the sensor's extents must not be negative");
        const int n = int(std::ceil(size / (0.5 * s.spacing) - 1e-9)) + 1;
        std::vector<Vec<D>> spread;
        for (const auto& q : points)
          for (int k = 0; k < n; ++k) {
            Vec<D> r = q;
            if (n > 1) r[d] += size * (Real(k) / Real(n - 1) - 0.5);
            spread.push_back(r);
          }
        points = std::move(spread);
      }
      add_column(name + "_Pa", [W, support, points, fluid](const ProbeContext<D>& c) {
        Real total = 0.0;
        for (const auto& q : points) {
          const auto [sum, weight] = kernel_sums(c, W, support, q, fluid, [&](Index i) { return c.pressure[i]; });
          if (weight > 0.0) total += sum / weight;  // else dry: 0 Pa
        }
        return total / Real(points.size());
      });
    } else {
      const char* axes[] = {"u", "v", "w"};
      for (int d = 0; d < D; ++d)
        add_column(name + "_" + axes[d] + "_mps", [W, support, x, d, fluid](const ProbeContext<D>& c) {
          const auto [sum, weight] = kernel_sums(c, W, support, x, fluid, [&](Index i) { return c.velocity[i][d]; });
          return weight < 0.5 ? 0.0 : sum / weight;  // a filled support weighs about 1
        });
    }
  }
}

template void add_user_probes<2>(Scene<2>&, const std::string&);
template void add_user_probes<3>(Scene<3>&, const std::string&);

}  // namespace sphfsi
