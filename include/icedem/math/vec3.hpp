// SPDX-License-Identifier: MIT
// Small fixed-size 3-vector used in kernels (Eigen stays on the host side).
#pragma once

#include <cmath>

#include "icedem/core/macros.hpp"

namespace icedem::math {

/// Cartesian 3-vector of scalar T; trivially copyable, usable in kernels.
template <class T>
struct Vec3 {
  T x{}, y{}, z{};

  ICEDEM_HD constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  ICEDEM_HD constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

  ICEDEM_HD constexpr Vec3& operator+=(const Vec3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  ICEDEM_HD constexpr Vec3& operator-=(const Vec3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  ICEDEM_HD constexpr Vec3& operator*=(T s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend constexpr bool operator==(const Vec3&, const Vec3&) = default;
};

template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> operator+(Vec3<T> a, const Vec3<T>& b) {
  return a += b;
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> operator-(Vec3<T> a, const Vec3<T>& b) {
  return a -= b;
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> operator-(const Vec3<T>& a) {
  return {-a.x, -a.y, -a.z};
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> operator*(Vec3<T> a, T s) {
  return a *= s;
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> operator*(T s, Vec3<T> a) {
  return a *= s;
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> operator/(const Vec3<T>& a, T s) {
  return {a.x / s, a.y / s, a.z / s};
}

template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr T norm2(const Vec3<T>& a) {
  return dot(a, a);
}
template <class T>
ICEDEM_HD ICEDEM_INLINE T norm(const Vec3<T>& a) {
  return std::sqrt(dot(a, a));
}

/// a / |a|, or the zero vector for |a| = 0 (a contact with no tangential motion has no direction).
template <class T>
ICEDEM_HD ICEDEM_INLINE Vec3<T> normalized_or_zero(const Vec3<T>& a) {
  const T n = norm(a);
  return n > T(0) ? a / n : Vec3<T>{};
}

/// Component of a perpendicular to the unit vector n.
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> tangential(const Vec3<T>& a, const Vec3<T>& n) {
  return a - dot(a, n) * n;
}

/// Rotates v by the rotation vector phi (axis phi/|phi|, angle |phi| in rad), Rodrigues' formula.
template <class T>
ICEDEM_HD ICEDEM_INLINE Vec3<T> rotate(const Vec3<T>& v, const Vec3<T>& phi) {
  const T angle = norm(phi);
  if (angle == T(0)) return v;
  const Vec3<T> k = phi / angle;
  const T c = std::cos(angle), s = std::sin(angle);
  return v * c + cross(k, v) * s + k * (dot(k, v) * (T(1) - c));
}

/// Rotates v by a small rotation vector phi without trigonometry: v + phi x v + 1/2 phi x
/// (phi x v), the rotation's series to second order. With a = phi x v and b = phi x a / 2,
/// v.a = a.b = 0 and v.b = -|a|^2 / 2, so |r|^2 = |v|^2 + |b|^2: the length grows by a relative
/// |b|^2 / |v|^2 <= |phi|^4 / 4, below double round-off for |phi| < 1e-4 rad (the per-step turn
/// of a bond frame). Hence no rescaling to |v|, which cost a square root and a division.
template <class T>
ICEDEM_HD ICEDEM_INLINE constexpr Vec3<T> rotate_small(const Vec3<T>& v, const Vec3<T>& phi) {
  const Vec3<T> c1 = cross(phi, v);
  return v + c1 + T(0.5) * cross(phi, c1);
}

}  // namespace icedem::math
