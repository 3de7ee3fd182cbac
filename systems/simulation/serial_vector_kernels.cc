#include "systems/simulation/serial_vector_kernels.h"

#include <cmath>

// The kernels of SUNDIALS 6.4.1 src/nvector/serial/nvector_serial.c (BSD-3-Clause, Lawrence
// Livermore National Security and Southern Methodist University), rewritten with the same
// operations in the same order: z = a x + b y is not c (x + y) even when a = b = c, so every
// special case of the original is kept as it is there.

namespace slung {
namespace {

using Index = sunindextype;

Index Length(N_Vector v) { return NV_LENGTH_S(v); }
double* Data(N_Vector v) { return NV_DATA_S(v); }

// y <- a x + y (the original's Vaxpy_Serial).
void Axpy(double a, N_Vector x, N_Vector y) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double* yd = Data(y);
  if (a == 1.0) {
    for (Index i = 0; i < n; ++i) yd[i] += xd[i];
    return;
  }
  if (a == -1.0) {
    for (Index i = 0; i < n; ++i) yd[i] -= xd[i];
    return;
  }
  for (Index i = 0; i < n; ++i) yd[i] += a * xd[i];
}

void LinearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) return Axpy(a, x, y);
  if (a == 1.0 && z == x) return Axpy(b, y, x);
  const Index n = Length(x);
  const double* xd = Data(x);
  const double* yd = Data(y);
  double* zd = Data(z);
  if (a == 1.0 && b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  bool test = a == 1.0 && b == -1.0;
  if (test || (a == -1.0 && b == 1.0)) {  // z = v2 − v1
    const double* v1 = test ? yd : xd;
    const double* v2 = test ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = v2[i] - v1[i];
    return;
  }
  test = a == 1.0;
  if (test || b == 1.0) {  // z = c v1 + v2
    const double c = test ? b : a;
    const double* v1 = test ? yd : xd;
    const double* v2 = test ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  test = a == -1.0;
  if (test || b == -1.0) {  // z = c v1 − v2
    const double c = test ? b : a;
    const double* v1 = test ? yd : xd;
    const double* v2 = test ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  if (a == b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (Index i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void Const(double c, N_Vector z) {
  const Index n = Length(z);
  double* zd = Data(z);
  for (Index i = 0; i < n; ++i) zd[i] = c;
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const Index n = Length(x);
  const double* xd = Data(x);
  const double* yd = Data(y);
  double* zd = Data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void Scale(double c, N_Vector x, N_Vector z) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double* zd = Data(z);
  if (z == x) {
    for (Index i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void Abs(N_Vector x, N_Vector z) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (Index i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]);
}

void Inv(N_Vector x, N_Vector z) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (Index i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void AddConst(N_Vector x, double b, N_Vector z) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

double MaxNorm(N_Vector x) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double max = 0.0;
  for (Index i = 0; i < n; ++i) {
    if (std::fabs(xd[i]) > max) max = std::fabs(xd[i]);
  }
  return max;
}

double WSqrSumLocal(N_Vector x, N_Vector w) {
  const Index n = Length(x);
  const double* xd = Data(x);
  const double* wd = Data(w);
  double sum = 0.0;
  for (Index i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;  // one running sum, in index order, as the original
  }
  return sum;
}

double WrmsNorm(N_Vector x, N_Vector w) {
  const double mean = WSqrSumLocal(x, w) / static_cast<double>(Length(x));
  return mean <= 0.0 ? 0.0 : std::sqrt(mean);  // SUNRsqrt
}

double Min(N_Vector x) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double min = xd[0];
  for (Index i = 1; i < n; ++i) {
    if (xd[i] < min) min = xd[i];
  }
  return min;
}

void Compare(double c, N_Vector x, N_Vector z) {
  const Index n = Length(x);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (Index i = 0; i < n; ++i) zd[i] = std::fabs(xd[i]) >= c ? 1.0 : 0.0;
}

int LinearCombination(int nvec, double* c, N_Vector* X, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    Scale(c[0], X[0], z);
    return 0;
  }
  if (nvec == 2) {
    LinearSum(c[0], X[0], c[1], X[1], z);
    return 0;
  }
  const Index n = Length(z);
  double* zd = Data(z);
  if (X[0] == z && c[0] == 1.0) {
    // Left as it is; the terms are added one vector at a time, as in the original.
  } else if (X[0] == z) {
    for (Index j = 0; j < n; ++j) zd[j] *= c[0];
  } else {
    const double* xd = Data(X[0]);
    for (Index j = 0; j < n; ++j) zd[j] = c[0] * xd[j];
  }
  for (int i = 1; i < nvec; ++i) {
    const double* xd = Data(X[i]);
    for (Index j = 0; j < n; ++j) zd[j] += c[i] * xd[j];
  }
  return 0;
}

int ScaleAddMulti(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  if (nvec < 1) return -1;
  if (nvec == 1) {
    LinearSum(a[0], x, 1.0, Y[0], Z[0]);
    return 0;
  }
  const Index n = Length(x);
  const double* xd = Data(x);
  if (Y == Z) {
    for (int i = 0; i < nvec; ++i) {
      double* yd = Data(Y[i]);
      for (Index j = 0; j < n; ++j) yd[j] += a[i] * xd[j];
    }
    return 0;
  }
  for (int i = 0; i < nvec; ++i) {
    const double* yd = Data(Y[i]);
    double* zd = Data(Z[i]);
    for (Index j = 0; j < n; ++j) zd[j] = a[i] * xd[j] + yd[j];
  }
  return 0;
}

}  // namespace

void UseOptimizedSerialKernels(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvmaxnorm = MaxNorm;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvwsqrsumlocal = WSqrSumLocal;
  ops->nvmin = Min;
  ops->nvcompare = Compare;
  if (ops->nvlinearcombination != nullptr) ops->nvlinearcombination = LinearCombination;
  if (ops->nvscaleaddmulti != nullptr) ops->nvscaleaddmulti = ScaleAddMulti;
}

}  // namespace slung
