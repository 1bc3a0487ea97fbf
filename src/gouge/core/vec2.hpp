// Small 2D value types: Vec2 (a point or vector) and Mat2 (a 2x2 tensor, row-major).
// Used by the kernels in registers; the model itself stores structure-of-arrays.
#pragma once

#include <cmath>

namespace gouge {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2& operator+=(Vec2 o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(Vec2 o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr Vec2& operator*=(double s) {
    x *= s;
    y *= s;
    return *this;
  }
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
constexpr Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
constexpr Vec2 operator-(Vec2 a) {
  return {-a.x, -a.y};
}
constexpr Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
constexpr Vec2 operator*(Vec2 a, double s) {
  return {s * a.x, s * a.y};
}
constexpr double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}
// z-component of the 3D cross product a x b.
constexpr double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
// a rotated by +90 degrees.
constexpr Vec2 perp(Vec2 a) {
  return {-a.y, a.x};
}
inline double norm(Vec2 a) {
  return std::sqrt(dot(a, a));
}

// 2x2 matrix [[xx, xy], [yx, yy]].
struct Mat2 {
  double xx = 0.0, xy = 0.0, yx = 0.0, yy = 0.0;

  static constexpr Mat2 identity() { return {1.0, 0.0, 0.0, 1.0}; }
  // Matrix whose columns are a and b.
  static constexpr Mat2 from_columns(Vec2 a, Vec2 b) { return {a.x, b.x, a.y, b.y}; }
  static Mat2 rotation(double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return {c, -s, s, c};
  }
};

constexpr Mat2 operator+(const Mat2& a, const Mat2& b) {
  return {a.xx + b.xx, a.xy + b.xy, a.yx + b.yx, a.yy + b.yy};
}
constexpr Mat2 operator-(const Mat2& a, const Mat2& b) {
  return {a.xx - b.xx, a.xy - b.xy, a.yx - b.yx, a.yy - b.yy};
}
constexpr Mat2 operator*(double s, const Mat2& a) {
  return {s * a.xx, s * a.xy, s * a.yx, s * a.yy};
}
constexpr Mat2 operator*(const Mat2& a, const Mat2& b) {
  return {a.xx * b.xx + a.xy * b.yx, a.xx * b.xy + a.xy * b.yy, a.yx * b.xx + a.yy * b.yx,
          a.yx * b.xy + a.yy * b.yy};
}
constexpr Vec2 operator*(const Mat2& a, Vec2 v) {
  return {a.xx * v.x + a.xy * v.y, a.yx * v.x + a.yy * v.y};
}
constexpr Mat2 transpose(const Mat2& a) {
  return {a.xx, a.yx, a.xy, a.yy};
}
constexpr double det(const Mat2& a) {
  return a.xx * a.yy - a.xy * a.yx;
}
constexpr double trace(const Mat2& a) {
  return a.xx + a.yy;
}
// Inverse; the caller guarantees det(a) != 0.
constexpr Mat2 inverse(const Mat2& a) {
  const double inv = 1.0 / det(a);
  return {a.yy * inv, -a.xy * inv, -a.yx * inv, a.xx * inv};
}
constexpr Mat2 sym(const Mat2& a) {
  const double off = 0.5 * (a.xy + a.yx);
  return {a.xx, off, off, a.yy};
}
// Double contraction a : b.
constexpr double ddot(const Mat2& a, const Mat2& b) {
  return a.xx * b.xx + a.xy * b.xy + a.yx * b.yx + a.yy * b.yy;
}
// Largest eigenvalue of a symmetric tensor (uses the symmetric part).
inline double max_eigenvalue(const Mat2& a) {
  const double m = 0.5 * (a.xx + a.yy);
  const double d = 0.5 * (a.xx - a.yy);
  const double off = 0.5 * (a.xy + a.yx);
  return m + std::sqrt(d * d + off * off);
}
inline double min_eigenvalue(const Mat2& a) {
  const double m = 0.5 * (a.xx + a.yy);
  const double d = 0.5 * (a.xx - a.yy);
  const double off = 0.5 * (a.xy + a.yx);
  return m - std::sqrt(d * d + off * off);
}

}  // namespace gouge
