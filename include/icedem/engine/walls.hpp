// SPDX-License-Identifier: MIT
// Rigid triangle-mesh walls with prescribed motion, as seen by kernels.
#pragma once

#include "icedem/math/vec3.hpp"
#include "icedem/shapes/triangle.hpp"

namespace icedem {

/// Prescribed rigid motion: translation velocity and angular velocity about a pivot that
/// travels with the wall, both reached from rest over ramp_time (linear in time; 0: at once).
/// With s(t) = t^2 / (2 ramp_time) during the ramp and t - ramp_time / 2 after it (the distance
/// factor: s'(t) is the speed factor), the position at time t of a point p0 given at t = 0 is
/// p(t) = pivot + velocity s(t) + R(angular_velocity s(t)) (p0 - pivot), exact at every t.
template <class T>
struct WallMotion {
  math::Vec3<T> velocity{};          ///< top speed, m/s
  math::Vec3<T> angular_velocity{};  ///< top angular velocity, rad/s
  math::Vec3<T> pivot{};             ///< rotation centre at t = 0, m; moments are reported about it
  T ramp_time = 0;                   ///< time to reach velocity and angular_velocity from rest, s

  /// s(t), s: velocity s(t) is the travel by time t.
  ICEDEM_HD T travel_time(T t) const {
    if (ramp_time > T(0) && t < ramp_time) return t * t / (T(2) * ramp_time);
    return ramp_time > T(0) ? t - ramp_time / T(2) : t;
  }
  /// s'(t): the fraction of the top speed at time t.
  ICEDEM_HD T speed_factor(T t) const { return ramp_time > T(0) && t < ramp_time ? t / ramp_time : T(1); }
  ICEDEM_HD math::Vec3<T> pivot_at(T t) const { return pivot + velocity * travel_time(t); }
  ICEDEM_HD math::Vec3<T> place(const math::Vec3<T>& p0, T t) const {
    return pivot_at(t) + math::rotate(p0 - pivot, angular_velocity * travel_time(t));
  }
  ICEDEM_HD math::Vec3<T> angular_velocity_at(T t) const { return angular_velocity * speed_factor(t); }
  /// Velocity of the wall's material point at p, time t.
  ICEDEM_HD math::Vec3<T> velocity_at(const math::Vec3<T>& p, T t) const {
    return (velocity + math::cross(angular_velocity, p - pivot_at(t))) * speed_factor(t);
  }
};

/// One triangle of a wall, in the world frame.
template <class T>
struct Triangle {
  math::Vec3<T> a, b, c;
};

namespace detail {

/// Places every triangle at time t from its reference position.
template <class T>
struct PlaceTriangles {
  const Triangle<T>* reference;
  const unsigned* wall_of;
  const WallMotion<T>* motion;
  Triangle<T>* current;
  T t;
  ICEDEM_HD void operator()(unsigned k) const {
    const WallMotion<T> m = motion[wall_of[k]];
    const Triangle<T> r = reference[k];
    current[k] = {m.place(r.a, t), m.place(r.b, t), m.place(r.c, t)};
  }
};

/// Places the listed triangles at time t, as PlaceTriangles places every one.
template <class T>
struct PlaceListedTriangles {
  PlaceTriangles<T> place;
  const unsigned* list;
  ICEDEM_HD void operator()(unsigned k) const { place(list[k]); }
};

/// Squared distance from p to the triangle.
template <class T>
ICEDEM_HD ICEDEM_INLINE T distance2(const math::Vec3<T>& p, const Triangle<T>& tri) {
  return math::norm2(shapes::closest_point_on_triangle(p, tri.a, tri.b, tri.c).point - p);
}

}  // namespace detail
}  // namespace icedem
