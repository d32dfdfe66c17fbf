// A second-order forward-mode dual number in two variables: value, gradient
// and (symmetric) Hessian, enough for the timing terms' exact derivatives
// (+, −, ×, ÷, sin, cos, comparisons on the value). Nested ceres::Jet cannot
// be built from a double, which the shared templated code needs.
#ifndef STEPLAB_FOOTSTEPS_DUAL2_H_
#define STEPLAB_FOOTSTEPS_DUAL2_H_

#include <cmath>

namespace steplab::footsteps {

struct Dual2 {
  double v = 0;             // value
  double g[2] = {0, 0};     // ∂/∂x_0, ∂/∂x_1
  double h[3] = {0, 0, 0};  // ∂²: (0,0), (0,1), (1,1)

  Dual2() = default;
  Dual2(double value) : v(value) {}  // NOLINT: constants convert implicitly
  // Variable i (0 or 1) with value `value`.
  static Dual2 Variable(double value, int i) {
    Dual2 d(value);
    d.g[i] = 1.0;
    return d;
  }
};

inline double ScalarValue(const Dual2& x) { return x.v; }

// f(x) for a unary f with f(x.v) = f0, f' = f1, f'' = f2.
inline Dual2 Chain(const Dual2& x, double f0, double f1, double f2) {
  Dual2 r(f0);
  r.g[0] = f1 * x.g[0];
  r.g[1] = f1 * x.g[1];
  r.h[0] = f1 * x.h[0] + f2 * x.g[0] * x.g[0];
  r.h[1] = f1 * x.h[1] + f2 * x.g[0] * x.g[1];
  r.h[2] = f1 * x.h[2] + f2 * x.g[1] * x.g[1];
  return r;
}

inline Dual2 operator+(const Dual2& a, const Dual2& b) {
  Dual2 r(a.v + b.v);
  for (int i = 0; i < 2; ++i) r.g[i] = a.g[i] + b.g[i];
  for (int i = 0; i < 3; ++i) r.h[i] = a.h[i] + b.h[i];
  return r;
}
inline Dual2 operator-(const Dual2& a) { return Chain(a, -a.v, -1.0, 0.0); }
inline Dual2 operator-(const Dual2& a, const Dual2& b) { return a + (-b); }
inline Dual2 operator*(const Dual2& a, const Dual2& b) {
  Dual2 r(a.v * b.v);
  for (int i = 0; i < 2; ++i) r.g[i] = a.g[i] * b.v + a.v * b.g[i];
  r.h[0] = a.h[0] * b.v + 2.0 * a.g[0] * b.g[0] + a.v * b.h[0];
  r.h[1] = a.h[1] * b.v + a.g[0] * b.g[1] + a.g[1] * b.g[0] + a.v * b.h[1];
  r.h[2] = a.h[2] * b.v + 2.0 * a.g[1] * b.g[1] + a.v * b.h[2];
  return r;
}
inline Dual2 operator/(const Dual2& a, const Dual2& b) {
  const double inv = 1.0 / b.v;
  return a * Chain(b, inv, -inv * inv, 2.0 * inv * inv * inv);
}
inline Dual2& operator+=(Dual2& a, const Dual2& b) { return a = a + b; }
inline Dual2 sin(const Dual2& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return Chain(x, s, c, -s);
}
inline Dual2 cos(const Dual2& x) {
  const double s = std::sin(x.v), c = std::cos(x.v);
  return Chain(x, c, -s, -c);
}
inline bool operator<(const Dual2& a, const Dual2& b) { return a.v < b.v; }
inline bool operator>(const Dual2& a, const Dual2& b) { return a.v > b.v; }

}  // namespace steplab::footsteps

#endif  // STEPLAB_FOOTSTEPS_DUAL2_H_
