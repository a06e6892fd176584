#include "integrators/low_storage_tables.hpp"

#include <array>
#include <cmath>
#include <stdexcept>

namespace sphfsi {

namespace {

/// A linear combination of y_n (entry 0) and dt times the stage rates k_1..k_s (entries 1..s):
/// what one register of a low-storage scheme holds.
using Combination = std::vector<double>;

Combination scaled(double a, const Combination& x) {
  Combination r(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) r[i] = a * x[i];
  return r;
}
Combination& add(Combination& x, double a, const Combination& y) {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += a * y[i];
  return x;
}

/// The table whose stage i (0-based) is Y_i = y_n + dt sum_j A_ij k_j, from each stage's
/// combination (whose y_n coefficient must be 1: the scheme is consistent).
ARKodeButcherTable table_from(const std::vector<Combination>& stages, const Combination& solution,
                              const Combination* embedding, int q, int p) {
  const int s = int(stages.size());
  ARKodeButcherTable t = ARKodeButcherTable_Alloc(s, embedding != nullptr);
  t->q = q;
  t->p = embedding ? p : 0;
  auto check = [](const Combination& x) {
    if (std::abs(x[0] - 1.0) > 1e-12) throw std::logic_error("a low-storage scheme's stage is not consistent");
  };
  for (int i = 0; i < s; ++i) {
    check(stages[i]);
    double c = 0.0;
    for (int j = 0; j < s; ++j) c += t->A[i][j] = stages[i][1 + j];
    t->c[i] = c;
    t->b[i] = solution[1 + i];
    if (embedding) t->d[i] = (*embedding)[1 + i];
  }
  check(solution);
  return t;
}

/// Carpenter & Kennedy (1994), "Fourth-order 2N-storage Runge-Kutta schemes", NASA TM-109112,
/// solution 3: five stages, order 4, no embedded method. The recurrence:
///   dU_i = A_i dU_{i-1} + dt f(U_{i-1});   U_i = U_{i-1} + B_i dU_i,   U_0 = y_n, U_5 = y_{n+1}.
ARKodeButcherTable carpenter_kennedy_2n54() {
  constexpr std::array<double, 5> A = {0.0, -567301805773.0 / 1357537059087.0, -2404267990393.0 / 2016746695238.0,
                                       -3550918686646.0 / 2091501179385.0, -1275806237668.0 / 842570457699.0};
  constexpr std::array<double, 5> B = {1432997174477.0 / 9575080441755.0, 5161836677717.0 / 13612068292357.0,
                                       1720146321549.0 / 2090206949498.0, 3134564353537.0 / 4481467310338.0,
                                       2277821191437.0 / 14882151754819.0};
  const std::size_t s = A.size();
  Combination u(1 + s, 0.0), du(1 + s, 0.0);
  u[0] = 1.0;
  std::vector<Combination> stages;
  for (std::size_t i = 0; i < s; ++i) {
    stages.push_back(u);  // k_{i+1} = f(U_i)
    du = scaled(A[i], du);
    du[1 + i] += 1.0;
    add(u, B[i], du);
  }
  return table_from(stages, u, nullptr, 4, 0);
}

/// Ranocha, Dalcin, Parsani & Ketcheson (2021), "Optimized Runge-Kutta methods with automatic
/// step size control for compressible computational fluid dynamics", Commun. Appl. Math.
/// Comput. 4, arXiv:2104.06836: RDPK3SpFSAL35, five stages, order 3, an embedded order-2 method
/// that uses f(y_{n+1}) (first same as last). The 3S*+ recurrence, with S1 the stage, S2 a
/// second register and y_n kept:
///   S1 = y_n + beta_1 dt k_1, S2 = y_n;  for i = 2..5: k_i = f(S1), S2 += delta_{i-1} S1,
///   S1 = gamma1_i S1 + gamma2_i S2 + gamma3_i y_n + beta_i dt k_i;  y_{n+1} = S1.
/// The FSAL stage becomes a sixth stage at y_{n+1} with b = 0 and only the embedding using it.
ARKodeButcherTable rdpk3sp_fsal35() {
  constexpr std::array<double, 4> gamma1 = {2.587771979725733308135192812685323706e-01, -1.324380360140723382965420909764953437e-01,
                                            5.056033948190826045833606441415585735e-02, 5.670532000739313812633197158607642990e-01};
  constexpr std::array<double, 4> gamma2 = {5.528354909301389892439698870483746541e-01, 6.731871608203061824849561782794643600e-01,
                                            2.803103963297672407841316576323901761e-01, 5.521525447020610386070346724931300367e-01};
  constexpr std::array<double, 4> gamma3 = {0.0, 0.0, 2.752563273304676380891217287572780582e-01,
                                            -8.950526174674033822276061734289327568e-01};
  constexpr std::array<double, 4> delta = {3.407655879334525365094815965895763636e-01, 3.414382655003386206551709871126405331e-01,
                                           7.229275366787987419692007421895451953e-01, 0.0};
  constexpr std::array<double, 5> beta = {2.300298624518076223899418286314123354e-01, 3.021434166948288809034402119555380003e-01,
                                          8.025606185416310937583009085873554681e-01, 4.362158943603440930655148245148766471e-01,
                                          1.129272530455059129782111662594436580e-01};
  // The embedded method's weights on k_1..k_5 and on f(y_{n+1}).
  constexpr std::array<double, 6> bhat = {9.484166705035703392326247283838082847e-02, 1.726371339430353766966762629176676070e-01,
                                          3.998243189084371024483169698618455770e-01, 1.718016807580178450618829007973835152e-01,
                                          5.881914422155740300718268359027168467e-02, 1.020760551185952388626787099944507877e-01};
  const std::size_t s = 6;  // the five stages and the FSAL one
  Combination yn(1 + s, 0.0);
  yn[0] = 1.0;
  Combination s1 = yn, s2 = yn;
  std::vector<Combination> stages = {yn};
  s1[1] += beta[0];
  for (std::size_t i = 0; i < 4; ++i) {
    stages.push_back(s1);  // k_{i+2} = f(S1)
    add(s2, delta[i], s1);
    Combination next = scaled(gamma1[i], s1);
    add(next, gamma2[i], s2);
    add(next, gamma3[i], yn);
    next[2 + i] += beta[1 + i];
    s1 = next;
  }
  stages.push_back(s1);  // the FSAL stage: f(y_{n+1})
  Combination embedding(1 + s, 0.0);
  embedding[0] = 1.0;
  for (std::size_t j = 0; j < s; ++j) embedding[1 + j] = bhat[j];
  return table_from(stages, s1, &embedding, 3, 2);
}

}  // namespace

const std::vector<std::string>& low_storage_table_names() {
  static const std::vector<std::string> names = {"CarpenterKennedy2N54", "RDPK3SpFSAL35"};
  return names;
}

ARKodeButcherTable load_low_storage_table(const std::string& name) {
  if (name == "CarpenterKennedy2N54") return carpenter_kennedy_2n54();
  if (name == "RDPK3SpFSAL35") return rdpk3sp_fsal35();
  return nullptr;
}

}  // namespace sphfsi
