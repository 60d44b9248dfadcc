// SPDX-License-Identifier: MIT
// Generated wall meshes: planes, an open box, a vertical pile and an upward-breaking ice cone.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "icedem/geometry/mesh.hpp"
#include "icedem/math/constants.hpp"
#include "icedem/math/vec3.hpp"

namespace icedem::geometry {

namespace detail {

[[noreturn]] inline void bad_parameter(const std::string& param, double value, const std::string& allowed) {
  std::ostringstream msg;
  msg.precision(9);
  msg << param << " = " << value << " is outside the allowed range: " << allowed;
  throw std::invalid_argument(msg.str());
}

inline void require_positive(const std::string& param, double value, const char* unit) {
  if (!(value > 0.0) || !std::isfinite(value)) bad_parameter(param, value, std::string("finite and > 0 ") + unit);
}

inline void require_finite(const std::string& param, double value, const char* unit) {
  if (!std::isfinite(value)) bad_parameter(param, value, std::string("finite, in ") + unit);
}

inline void require_segments(const std::string& param, int n) {
  // 3 is the fewest sides a polygon has; 1e6 keeps the ring index far from Index overflow.
  if (n < 3 || n > 1000000) bad_parameter(param, n, "an integer in [3, 1000000]");
}

/// One point (r, z) of a meridian profile, m.
struct ProfilePoint {
  double r;
  double z;
};

/// Surface of revolution about the z axis from a meridian profile that starts and ends on the
/// axis (r = 0) with r > 0 in between, traversed from the bottom pole up the outside to the top
/// pole. The end points become single pole vertices with triangle fans, every inner point a
/// ring of n vertices at angles 2 pi k / n, and every profile segment a band of trapezoids
/// split into two triangles each. Ring-to-ring trapezoids are planar (isosceles, with parallel
/// horizontal edges), so the solid is exactly a stack of regular n-gon prisms and frusta, and the
/// traversal direction makes every normal point outward.
inline TriangleMesh revolve_profile(const std::vector<ProfilePoint>& profile, int n, std::string name) {
  // Merge repeated points so that an equal pile and cone-bottom diameter gives no empty band.
  std::vector<ProfilePoint> p;
  for (const auto& q : profile) {
    if (p.empty() || p.back().r != q.r || p.back().z != q.z) p.push_back(q);
  }
  TriangleMesh mesh;
  mesh.name = std::move(name);
  const auto rings = static_cast<Index>(p.size() - 2);
  const auto nn = static_cast<Index>(n);
  mesh.vertices.reserve(2 + std::size_t(rings) * nn);
  mesh.vertices.push_back({0.0, 0.0, p.front().z});  // vertex 0: bottom pole
  for (Index i = 1; i <= rings; ++i) {
    for (Index k = 0; k < nn; ++k) {
      const double theta = 2.0 * math::pi<double> * double(k) / double(n);
      mesh.vertices.push_back({p[i].r * std::cos(theta), p[i].r * std::sin(theta), p[i].z});
    }
  }
  const Index top = static_cast<Index>(mesh.vertices.size());
  mesh.vertices.push_back({0.0, 0.0, p.back().z});
  const auto ring = [&](Index i, Index k) { return 1 + (i - 1) * nn + k % nn; };

  for (Index k = 0; k < nn; ++k) mesh.triangles.push_back({0, ring(1, k + 1), ring(1, k)});
  for (Index i = 1; i < rings; ++i) {
    for (Index k = 0; k < nn; ++k) {
      const Index a = ring(i, k), b = ring(i, k + 1), c = ring(i + 1, k + 1), d = ring(i + 1, k);
      mesh.triangles.push_back({a, b, c});
      mesh.triangles.push_back({a, c, d});
    }
  }
  for (Index k = 0; k < nn; ++k) mesh.triangles.push_back({ring(rings, k), ring(rings, k + 1), top});
  return mesh;
}

}  // namespace detail

/// Rectangle of size_u x size_v (m) centred at center (m) in the plane through center with
/// normal `normal` (any length > 0), as 2 triangles whose normal is `normal`: the side where
/// elements are. In-plane axes: u = e_z x n / |e_z x n| (horizontal) and v = n x u, which
/// points upward for a vertical plane; for a horizontal plane u = e_x.
/// Throws std::invalid_argument for a zero or non-finite normal or non-positive sizes.
[[nodiscard]] inline TriangleMesh rectangle_plane(const math::Vec3<double>& center, const math::Vec3<double>& normal,
                                                  double size_u, double size_v) {
  const double len = math::norm(normal);
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw std::invalid_argument("rectangle_plane: normal must be a finite, non-zero vector");
  }
  for (int k = 0; k < 3; ++k) detail::require_finite("rectangle_plane: center", center[k], "m");
  detail::require_positive("rectangle_plane: size_u", size_u, "m");
  detail::require_positive("rectangle_plane: size_v", size_v, "m");
  const auto n = normal / len;
  const math::Vec3<double> ez{0.0, 0.0, 1.0};
  const auto h = math::cross(ez, n);
  // Below 1e-12 the plane is horizontal to double precision and e_z x n has no direction.
  const auto u = math::norm(h) > 1e-12 ? h / math::norm(h) : math::Vec3<double>{1.0, 0.0, 0.0};
  const auto v = math::cross(n, u);
  const auto hu = u * (0.5 * size_u), hv = v * (0.5 * size_v);
  TriangleMesh mesh;
  mesh.name = "rectangle_plane";
  // (u, v, n) is right-handed, so corners in the order -u-v, +u-v, +u+v, -u+v turn about n.
  mesh.vertices = {center - hu - hv, center + hu - hv, center + hu + hv, center - hu + hv};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

/// Walls of the box [lo, hi] (m) with normals pointing into the box, to hold particles inside:
/// bottom and four sides, plus the lid when with_top (then the mesh is closed and inward
/// oriented, so signed_volume is minus the box volume). The 8 corners are shared.
/// Throws std::invalid_argument unless lo < hi in every component.
[[nodiscard]] inline TriangleMesh box_walls(const math::Vec3<double>& lo, const math::Vec3<double>& hi, bool with_top) {
  static constexpr const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    detail::require_finite(std::string("box_walls: lo.") + axis[k], lo[k], "m");
    detail::require_finite(std::string("box_walls: hi.") + axis[k], hi[k], "m");
    if (!(lo[k] < hi[k])) {
      detail::bad_parameter(std::string("box_walls: hi.") + axis[k], hi[k],
                            std::string("> lo.") + axis[k] + " (lo must be the lower corner)");
    }
  }
  TriangleMesh mesh;
  mesh.name = with_top ? "closed_box_walls" : "open_box_walls";
  // Corner c has x from bit 0, y from bit 1, z from bit 2 (0 = lo, 1 = hi).
  for (int c = 0; c < 8; ++c) mesh.vertices.push_back({c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z});
  // Each face as a quad whose corners go around it counter-clockwise seen from inside the box,
  // so that (b - a) x (c - a) points into the box.
  const auto quad = [&](Index a, Index b, Index c, Index d) {
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a, c, d});
  };
  quad(0, 1, 3, 2);                // z = lo.z, normal +z
  quad(0, 4, 5, 1);                // y = lo.y, normal +y
  quad(2, 3, 7, 6);                // y = hi.y, normal -y
  quad(0, 2, 6, 4);                // x = lo.x, normal +x
  quad(1, 5, 7, 3);                // x = hi.x, normal -x
  if (with_top) quad(4, 6, 7, 5);  // z = hi.z, normal -z
  return mesh;
}

/// Vertical circular pile (monopile) on the z axis, for ice crushing tests.
/// Defaults are assumed (no source): a 1 m pile from 5 m below to 5 m above the waterline z = 0.
struct PileParams {
  double diameter = 1.0;   ///< Diameter of the circle through the polygon corners, m (assumed).
  double z_bottom = -5.0;  ///< Bottom cap height, m (assumed).
  double z_top = 5.0;      ///< Top cap height, m (assumed).
  int n_segments = 48;     ///< Polygon sides around the axis (dimensionless).
};

/// Closed, outward-oriented regular n-gon prism approximating the pile, with flat caps; its
/// volume is (n / 2) r^2 sin(2 pi / n) (z_top - z_bottom), m^3. Move it with translate().
/// Throws std::invalid_argument naming the parameter and its range.
[[nodiscard]] inline TriangleMesh vertical_pile(const PileParams& p) {
  detail::require_positive("PileParams.diameter", p.diameter, "m");
  detail::require_finite("PileParams.z_bottom", p.z_bottom, "m");
  detail::require_finite("PileParams.z_top", p.z_top, "m");
  if (!(p.z_top > p.z_bottom)) {
    detail::bad_parameter("PileParams.z_top", p.z_top, "> PileParams.z_bottom = " + std::to_string(p.z_bottom) + " m");
  }
  detail::require_segments("PileParams.n_segments", p.n_segments);
  const double r = 0.5 * p.diameter;
  return detail::revolve_profile({{0.0, p.z_bottom}, {r, p.z_bottom}, {r, p.z_top}, {0.0, p.z_top}}, p.n_segments,
                                 "vertical_pile");
}

/// Upward-breaking ice cone on a pile, a solid of revolution about the z axis. Meridian profile
/// from the bottom (radius r, height z):
///
///     (0, z_bottom) -> (pile_diameter/2, z_bottom)                     bottom cap
///     -> (pile_diameter/2, cone_bottom_z)                              pile
///     -> (cone_bottom_diameter()/2, cone_bottom_z)                     flat underside of the cone
///     -> (neck_diameter/2, cone_top_z())                               cone face, rising at
///                                                                       cone_angle from horizontal
///     -> (neck_diameter/2, z_top) -> (0, z_top)                        neck, top cap
///
/// The cone face passes through radius waterline_diameter/2 at z = waterline_z, so level ice
/// moving horizontally meets the sloping face and rides up it (bending failure). No inverted
/// upper cone is modelled: ice that rides past cone_top_z() meets the vertical neck.
///
/// Defaults resemble the cones of the JZ20-2 MUQ jacket (Bohai Bay) that the source paper
/// compares with. Every dimension below is assumed (a plausible value, not taken from drawings
/// of that platform); replace them with the real dimensions where known.
struct IceConeParams {
  double waterline_diameter = 3.2;                    ///< Cone diameter at waterline_z, m (assumed).
  double cone_angle = 60.0 * math::pi<double> / 180;  ///< Face slope from horizontal, rad, in (0, pi/2) (assumed).
  double waterline_z = 0.0;                           ///< Still-water level, m.
  double cone_bottom_z = -1.5;                        ///< Lower end of the cone face, m, < waterline_z (assumed).
  double neck_diameter = 2.0;                         ///< Neck above the cone, m, < waterline_diameter (assumed).
  double pile_diameter = 1.5;                         ///< Pile below the cone, m, <= cone_bottom_diameter() (assumed).
  double z_bottom = -5.0;                             ///< Bottom cap, m, < cone_bottom_z (assumed).
  double z_top = 3.0;                                 ///< Top cap, m, > cone_top_z() (assumed).
  int n_segments = 48;                                ///< Polygon sides around the axis (dimensionless).

  /// Diameter where the cone face meets its flat underside, m:
  /// D + 2 (waterline_z - cone_bottom_z) / tan(alpha) (4.93 m for the defaults).
  [[nodiscard]] double cone_bottom_diameter() const {
    return waterline_diameter + 2.0 * (waterline_z - cone_bottom_z) / std::tan(cone_angle);
  }
  /// Height where the cone face meets the neck, m:
  /// waterline_z + (D - neck_diameter) tan(alpha) / 2 (1.04 m for the defaults).
  [[nodiscard]] double cone_top_z() const {
    return waterline_z + 0.5 * (waterline_diameter - neck_diameter) * std::tan(cone_angle);
  }
};

/// Closed, outward-oriented mesh of the ice cone (profile in IceConeParams), n_segments around.
/// Throws std::invalid_argument naming the parameter and its allowed range for an angle outside
/// (0, pi/2), non-positive diameters, a neck not narrower than the waterline diameter, a pile
/// wider than the cone bottom, or heights out of the order
/// z_bottom < cone_bottom_z < waterline_z < cone_top_z() < z_top.
[[nodiscard]] inline TriangleMesh ice_cone(const IceConeParams& p) {
  const double half_pi = 0.5 * math::pi<double>;
  if (!(p.cone_angle > 0.0 && p.cone_angle < half_pi)) {
    detail::bad_parameter("IceConeParams.cone_angle", p.cone_angle,
                          "(0, pi/2) rad exclusive, i.e. (0, 1.57079633) rad; 60 deg = 1.04719755 rad");
  }
  detail::require_positive("IceConeParams.waterline_diameter", p.waterline_diameter, "m");
  detail::require_positive("IceConeParams.neck_diameter", p.neck_diameter, "m");
  detail::require_positive("IceConeParams.pile_diameter", p.pile_diameter, "m");
  detail::require_finite("IceConeParams.waterline_z", p.waterline_z, "m");
  detail::require_finite("IceConeParams.cone_bottom_z", p.cone_bottom_z, "m");
  detail::require_finite("IceConeParams.z_bottom", p.z_bottom, "m");
  detail::require_finite("IceConeParams.z_top", p.z_top, "m");
  detail::require_segments("IceConeParams.n_segments", p.n_segments);
  const auto num = [](double v) {
    std::ostringstream s;
    s.precision(9);
    s << v;
    return s.str();
  };
  if (!(p.neck_diameter < p.waterline_diameter)) {
    detail::bad_parameter(
        "IceConeParams.neck_diameter", p.neck_diameter,
        "< waterline_diameter = " + num(p.waterline_diameter) + " m, so that the cone narrows above the waterline");
  }
  if (!(p.cone_bottom_z < p.waterline_z)) {
    detail::bad_parameter("IceConeParams.cone_bottom_z", p.cone_bottom_z,
                          "< waterline_z = " + num(p.waterline_z) + " m, so that the cone reaches below the waterline");
  }
  if (!(p.z_bottom < p.cone_bottom_z)) {
    detail::bad_parameter("IceConeParams.z_bottom", p.z_bottom, "< cone_bottom_z = " + num(p.cone_bottom_z) + " m");
  }
  const double d_bottom = p.cone_bottom_diameter();
  const double z_cone_top = p.cone_top_z();
  if (!(p.pile_diameter <= d_bottom)) {
    detail::bad_parameter("IceConeParams.pile_diameter", p.pile_diameter,
                          "<= cone_bottom_diameter() = " + num(d_bottom) +
                              " m (waterline_diameter + 2 (waterline_z - cone_bottom_z) / tan(cone_angle))");
  }
  if (!(p.z_top > z_cone_top)) {
    detail::bad_parameter("IceConeParams.z_top", p.z_top,
                          "> cone_top_z() = " + num(z_cone_top) +
                              " m (waterline_z + (waterline_diameter - neck_diameter) tan(cone_angle) / 2), "
                              "so that the neck has a height");
  }
  const double rp = 0.5 * p.pile_diameter, rb = 0.5 * d_bottom, rn = 0.5 * p.neck_diameter;
  return detail::revolve_profile({{0.0, p.z_bottom},
                                  {rp, p.z_bottom},
                                  {rp, p.cone_bottom_z},
                                  {rb, p.cone_bottom_z},
                                  {rn, z_cone_top},
                                  {rn, p.z_top},
                                  {0.0, p.z_top}},
                                 p.n_segments, "ice_cone");
}

}  // namespace icedem::geometry
