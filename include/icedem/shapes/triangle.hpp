// SPDX-License-Identifier: MIT
// Closest point on a triangle with the feature it lies on (face, edge or vertex).
#pragma once

#include "icedem/math/vec3.hpp"

namespace icedem::shapes {

/// Where on a triangle the closest point lies; edge contacts shared by two triangles and
/// vertex contacts shared by a fan are reported once (engine/walls.hpp).
enum class Feature : unsigned char { face = 0, edge = 1, vertex = 2 };

template <class T>
struct ClosestPoint {
  math::Vec3<T> point;
  Feature feature;
};

/// Closest point of triangle (a, b, c) to p, by Voronoi regions (Ericson 2005, Real-Time
/// Collision Detection, sec. 5.1.5).
template <class T>
ICEDEM_HD ClosestPoint<T> closest_point_on_triangle(const math::Vec3<T>& p, const math::Vec3<T>& a,
                                                    const math::Vec3<T>& b, const math::Vec3<T>& c) {
  using math::dot;
  const math::Vec3<T> ab = b - a, ac = c - a, ap = p - a;
  const T d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= T(0) && d2 <= T(0)) return {a, Feature::vertex};
  const math::Vec3<T> bp = p - b;
  const T d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= T(0) && d4 <= d3) return {b, Feature::vertex};
  const T vc = d1 * d4 - d3 * d2;
  if (vc <= T(0) && d1 >= T(0) && d3 <= T(0)) return {a + ab * (d1 / (d1 - d3)), Feature::edge};
  const math::Vec3<T> cp = p - c;
  const T d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= T(0) && d5 <= d6) return {c, Feature::vertex};
  const T vb = d5 * d2 - d1 * d6;
  if (vb <= T(0) && d2 >= T(0) && d6 <= T(0)) return {a + ac * (d2 / (d2 - d6)), Feature::edge};
  const T va = d3 * d6 - d5 * d4;
  if (va <= T(0) && (d4 - d3) >= T(0) && (d5 - d6) >= T(0))
    return {b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))), Feature::edge};
  const T denom = T(1) / (va + vb + vc);
  return {a + ab * (vb * denom) + ac * (vc * denom), Feature::face};
}

}  // namespace icedem::shapes
