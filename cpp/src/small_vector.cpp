#include "small_vector.hpp"

#include <nvector/nvector_serial.h>

#include <algorithm>
#include <cmath>

#include "shockheat/sundials_compat.hpp"

namespace shockheat {

namespace {

using sun::real;

inline sunindextype size(N_Vector v) { return NV_LENGTH_S(v); }
inline real* data(N_Vector v) { return NV_DATA_S(v); }

// z = a x + b y, rounded as SUNDIALS's serial vector rounds it: a x + b y in general, but
// a (x + y) where a == b and a (x - y) where a == -b (unless a or b is +-1, where both agree).
void linear_sum(real a, N_Vector x, real b, N_Vector y, N_Vector z) {
  const real *xd = data(x), *yd = data(y);
  real* zd = data(z);
  const sunindextype n = size(x);
  const bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
  if (!unit && a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (!unit && a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void constant(real c, N_Vector z) { std::fill(data(z), data(z) + size(z), c); }

void product(N_Vector x, N_Vector y, N_Vector z) {
  const real *xd = data(x), *yd = data(y);
  real* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] * yd[i];
}

void divide(N_Vector x, N_Vector y, N_Vector z) {
  const real *xd = data(x), *yd = data(y);
  real* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(real c, N_Vector x, N_Vector z) {
  const real* xd = data(x);
  real* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = c * xd[i];
}

void absolute(N_Vector x, N_Vector z) {
  const real* xd = data(x);
  real* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const real* xd = data(x);
  real* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, real b, N_Vector z) {
  const real* xd = data(x);
  real* zd = data(z);
  for (sunindextype i = 0, n = size(x); i < n; ++i) zd[i] = xd[i] + b;
}

real weighted_square_sum(N_Vector x, N_Vector w) {
  const real *xd = data(x), *wd = data(w);
  real sum = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) {
    const real p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

real wrms_norm(N_Vector x, N_Vector w) {
  return std::sqrt(weighted_square_sum(x, w) / static_cast<real>(size(x)));
}

real max_norm(N_Vector x) {
  const real* xd = data(x);
  real m = 0.0;
  for (sunindextype i = 0, n = size(x); i < n; ++i) m = std::max(m, std::abs(xd[i]));
  return m;
}

real minimum(N_Vector x) {
  const real* xd = data(x);
  real m = xd[0];
  for (sunindextype i = 1, n = size(x); i < n; ++i) m = std::min(m, xd[i]);
  return m;
}

// z = sum_j c_j x_j (z may be x_0).
int linear_combination(int nv, real* c, N_Vector* x, N_Vector z) {
  real* zd = data(z);
  const sunindextype n = size(z);
  const real* x0 = data(x[0]);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c[0] * x0[i];
  for (int j = 1; j < nv; ++j) {
    const real* xj = data(x[j]);
    for (sunindextype i = 0; i < n; ++i) zd[i] += c[j] * xj[i];
  }
  return 0;
}

// z_j = a_j x + y_j.
int scale_add_multi(int nv, real* a, N_Vector x, N_Vector* y, N_Vector* z) {
  const real* xd = data(x);
  const sunindextype n = size(x);
  for (int j = 0; j < nv; ++j) {
    const real* yd = data(y[j]);
    real* zd = data(z[j]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[j] * xd[i] + yd[i];
  }
  return 0;
}

// z_j = c_j x_j.
int scale_vector_array(int nv, real* c, N_Vector* x, N_Vector* z) {
  for (int j = 0; j < nv; ++j) scale(c[j], x[j], z[j]);
  return 0;
}

}  // namespace

N_Vector new_small_vector(int n, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(n, ctx);
  if (v == nullptr) return nullptr;
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = divide;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
  ops->nvmaxnorm = max_norm;
  ops->nvmin = minimum;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvscalevectorarray = scale_vector_array;
  return v;
}

}  // namespace shockheat
