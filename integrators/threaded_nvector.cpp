#include "integrators/threaded_nvector.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "src/core/parallel.hpp"

namespace sphfsi {
namespace {

using Length = sunindextype;

// The sums of the norms: each block of this many components in order, then the blocks in order.
constexpr Length block = 4096;

realtype* data(N_Vector v) { return NV_DATA_S(v); }
Length length(N_Vector v) { return NV_LENGTH_S(v); }

/// z[k] = f(k) for every component.
template <class F> void each(N_Vector z, F f) {
  const Length n = length(z);
  realtype* zd = data(z);
#pragma omp parallel for schedule(static) if (worth_a_team(std::size_t(n)))
  for (Length k = 0; k < n; ++k) zd[k] = f(k);
}

/// The sum of term(k) over the components, in fixed blocks.
template <class F> realtype blocked_sum(Length n, F term) {
  const Length blocks = (n + block - 1) / block;
  thread_local std::vector<realtype> partial;  // grows once, then reused
  partial.resize(std::size_t(blocks));
  realtype* p = partial.data();
#pragma omp parallel for schedule(static) if (worth_a_team(std::size_t(n)))
  for (Length b = 0; b < blocks; ++b) {
    realtype s = 0.0;
    for (Length k = b * block; k < std::min(n, (b + 1) * block); ++k) s += term(k);
    p[b] = s;
  }
  realtype sum = 0.0;
  for (Length b = 0; b < blocks; ++b) sum += p[b];
  return sum;
}

/// The largest value(k) over the components (order-free, so exact; the minimum is -largest(-x)).
template <class F> realtype largest(Length n, F value) {
  realtype m = -INFINITY;
#pragma omp parallel for schedule(static) reduction(max : m) if (worth_a_team(std::size_t(n)))
  for (Length k = 0; k < n; ++k) m = std::max(m, value(k));
  return m;
}

void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  const realtype *xd = data(x), *yd = data(y);
  // As the serial code rounds: a (x + y) and a (x - y) where it factors them out; every other
  // case it computes as a x + b y (its special cases differ only by exact products with +-1).
  if (a == b)
    each(z, [=](Length k) { return a * (xd[k] + yd[k]); });
  else if (a == -b && a != 1.0 && a != -1.0)
    each(z, [=](Length k) { return a * (xd[k] - yd[k]); });
  else
    each(z, [=](Length k) { return a * xd[k] + b * yd[k]; });
}

void constant(realtype c, N_Vector z) {
  each(z, [=](Length) { return c; });
}
void product(N_Vector x, N_Vector y, N_Vector z) {
  const realtype *xd = data(x), *yd = data(y);
  each(z, [=](Length k) { return xd[k] * yd[k]; });
}
void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const realtype *xd = data(x), *yd = data(y);
  each(z, [=](Length k) { return xd[k] / yd[k]; });
}
void scale(realtype c, N_Vector x, N_Vector z) {
  const realtype* xd = data(x);
  each(z, [=](Length k) { return c * xd[k]; });
}
void absolute(N_Vector x, N_Vector z) {
  const realtype* xd = data(x);
  each(z, [=](Length k) { return std::abs(xd[k]); });
}
void inverse(N_Vector x, N_Vector z) {
  const realtype* xd = data(x);
  each(z, [=](Length k) { return 1.0 / xd[k]; });
}
void add_constant(N_Vector x, realtype b, N_Vector z) {
  const realtype* xd = data(x);
  each(z, [=](Length k) { return xd[k] + b; });
}

realtype weighted_square_sum(N_Vector x, N_Vector w) {
  const realtype *xd = data(x), *wd = data(w);
  return blocked_sum(length(x), [=](Length k) {
    const realtype p = xd[k] * wd[k];
    return p * p;
  });
}
realtype weighted_rms_norm(N_Vector x, N_Vector w) { return std::sqrt(weighted_square_sum(x, w) / realtype(length(x))); }
realtype max_norm(N_Vector x) {
  const realtype* xd = data(x);
  return std::max(0.0, largest(length(x), [=](Length k) { return std::abs(xd[k]); }));
}
realtype minimum(N_Vector x) {
  const realtype* xd = data(x);
  return -largest(length(x), [=](Length k) { return -xd[k]; });
}

/// z = sum_i c_i X_i in one pass over the components, each rounded as SUNDIALS' fallback without
/// this operation rounds it (z = c_0 X_0, then z = c_i X_i + z per further vector), so results
/// are unchanged while the stages of an ERK or MRI step take one pass in place of one per vector.
int linear_combination(int nvec, realtype* c, N_Vector* X, N_Vector z) {
  for (int i = 1; i < nvec; ++i)
    if (X[i] == z) {  // a later vector is z itself: its partial sums, so the passes in turn
      scale(c[0], X[0], z);
      for (int v = 1; v < nvec; ++v) linear_sum(c[v], X[v], 1.0, z, z);
      return 0;
    }
  constexpr int most = 16;
  const realtype* x[most];
  if (nvec > most) {
    linear_combination(most, c, X, z);  // the first vectors, then the rest added to them
    for (int v = most; v < nvec; ++v) linear_sum(c[v], X[v], 1.0, z, z);
    return 0;
  }
  for (int i = 0; i < nvec; ++i) x[i] = data(X[i]);
  each(z, [&](Length k) {
    realtype s = c[0] * x[0][k];
    for (int i = 1; i < nvec; ++i) s = c[i] * x[i][k] + s;
    return s;
  });
  return 0;
}

}  // namespace

void use_threaded_operations(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvmaxnorm = max_norm;
  ops->nvmaxnormlocal = max_norm;
  ops->nvmin = minimum;
  ops->nvminlocal = minimum;
  ops->nvlinearcombination = linear_combination;
}

}  // namespace sphfsi
