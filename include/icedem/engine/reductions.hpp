// SPDX-License-Identifier: MIT
// The functors of the reductions a simulation reports through (engine/reduce.hpp): the
// elements' bounding box, energies, health, wall loads, counts of live elements and broken bonds.
#pragma once

#include <cstdint>
#include <limits>

#include "icedem/core/types.hpp"
#include "icedem/engine/flags.hpp"
#include "icedem/engine/results.hpp"
#include "icedem/math/quat.hpp"
#include "icedem/math/vec3.hpp"
#include "icedem/shapes/concepts.hpp"

namespace icedem {

namespace detail {
template <class T>
struct Box {
  math::Vec3<T> lo, hi;
};
template <class T>
struct MinMax {
  ICEDEM_HD Box<T> operator()(const Box<T>& a, const Box<T>& b) const {
    return {{a.lo.x < b.lo.x ? a.lo.x : b.lo.x, a.lo.y < b.lo.y ? a.lo.y : b.lo.y, a.lo.z < b.lo.z ? a.lo.z : b.lo.z},
            {a.hi.x > b.hi.x ? a.hi.x : b.hi.x, a.hi.y > b.hi.y ? a.hi.y : b.hi.y, a.hi.z > b.hi.z ? a.hi.z : b.hi.z}};
  }
};
/// The box of one element's centre; empty (lo > hi) for a retired element, which the grid
/// need not cover.
template <class T>
struct PointBox {
  const math::Vec3<T>* x;
  const unsigned char* flags;
  ICEDEM_HD Box<T> operator()(Index k) const {
    if (flags[k] & retired) {
      const T big = std::numeric_limits<T>::max();
      return {{big, big, big}, {-big, -big, -big}};
    }
    return {x[k], x[k]};
  }
};
/// Kinetic and gravitational energy of one live element (a dormant reservoir's rigid drift and
/// a retired element count for nothing).
template <class T>
struct KineticEnergy {
  const math::Vec3<T>* v;
  const math::Vec3<T>* w;
  const math::Vec3<T>* x;
  const T* mass;
  const T* inv_inertia;
  const unsigned char* flags;
  math::Vec3<T> g;
  const math::Quat<T>* q = nullptr;              // oriented shapes: the spin is taken to the body frame
  const math::Vec3<T>* inv_principal = nullptr;  // and weighed by the principal moments
  ICEDEM_HD Energies<T> operator()(Index k) const {
    Energies<T> e;
    if (flags[k] & (dormant | retired)) return e;
    e.kinetic_translation = T(0.5) * mass[k] * math::norm2(v[k]);
    if (q) {
      const math::Vec3<T> wb = math::rotate_inverse(q[k], w[k]), ip = inv_principal[k];
      e.kinetic_rotation = T(0.5) * (wb.x * wb.x / ip.x + wb.y * wb.y / ip.y + wb.z * wb.z / ip.z);
    } else {
      e.kinetic_rotation = inv_inertia[k] > T(0) ? T(0.5) * math::norm2(w[k]) / inv_inertia[k] : T(0);
    }
    e.gravity = -mass[k] * math::dot(g, x[k]);
    return e;
  }
};
/// One element's share of Health: finite or not, its speed, its place.
template <class T>
struct ElementHealth {
  const math::Vec3<T>* x;
  const math::Vec3<T>* v;
  const math::Vec3<T>* w;
  const unsigned char* flags;
  ICEDEM_HD Health<T> operator()(Index k) const {
    Health<T> h = Health<T>::none();
    if (flags[k] & (dormant | retired)) return h;
    const math::Vec3<T> p = x[k], u = v[k], s = w[k];
    const T sum = p.x + p.y + p.z + u.x + u.y + u.z + s.x + s.y + s.z;  // NaN or inf if any is
    if (!(sum - sum == T(0))) {
      h.nonfinite = 1;
      h.first_nonfinite = k;
      return h;
    }
    h.max_speed = math::norm(u);
    h.fastest = k;
    h.lo = p;
    h.hi = p;
    return h;
  }
};
/// The overlap of one pair of spheres (i < j) over the smaller radius.
template <class T>
struct PairOverlap {
  const Index* i;
  const Index* j;
  const math::Vec3<T>* x;
  const T* radius;
  const unsigned char* flags;
  ICEDEM_HD Health<T> operator()(Index p) const {
    Health<T> h = Health<T>::none();
    const Index a = i[p], b = j[p];
    if ((flags[a] | flags[b]) & retired) return h;
    const T ra = radius[a], rb = radius[b];
    const T o = (ra + rb - math::norm(x[b] - x[a])) / (ra < rb ? ra : rb);
    if (o > T(0)) {
      h.max_overlap = o;
      h.overlap_i = a;
      h.overlap_j = b;
    }
    return h;
  }
};
/// One pair's share of Health from what the contact pass found of it (a shape of several
/// points per pair, shapes::PairStatus): its depth, its cores intersecting, its points dropped.
template <class T>
struct PairStatusHealth {
  const Index* i;
  const Index* j;
  const shapes::PairStatus<T>* status;
  const unsigned char* flags;
  ICEDEM_HD Health<T> operator()(Index p) const {
    Health<T> h = Health<T>::none();
    const Index a = i[p], b = j[p];
    if ((flags[a] | flags[b]) & retired) return h;
    const shapes::PairStatus<T> s = status[p];
    if (s.depth > T(0)) {
      h.max_overlap = s.depth;
      h.overlap_i = a;
      h.overlap_j = b;
    }
    if (s.intersecting) {
      h.intersecting = 1;
      h.intersecting_i = a;
      h.intersecting_j = b;
    }
    if (s.dropped > 0) {
      h.pairs_over_k = 1;
      h.dropped_points = s.dropped;
    }
    return h;
  }
};
/// One element-wall row's share of Health (a shape that meets walls by its features, written by
/// the wall pass): the points it dropped beyond K, counted as a pair's. Its depth and a core
/// through a triangle are not watched (a wall has no element index to name).
template <class T>
struct WallStatusHealth {
  const shapes::PairStatus<T>* status;
  ICEDEM_HD Health<T> operator()(Index q) const {
    Health<T> h = Health<T>::none();
    const shapes::PairStatus<T> s = status[q];
    if (s.dropped > 0) {
      h.pairs_over_k = 1;
      h.dropped_points = s.dropped;
    }
    return h;
  }
};
/// Combines two shares of Health deterministically: counts add, the lowest bad index, the
/// fastest and the deepest (ties to the lower index), the first intersecting pair by (i, j),
/// the union of the boxes.
template <class T>
struct CombineHealth {
  ICEDEM_HD Health<T> operator()(const Health<T>& a, const Health<T>& b) const {
    Health<T> h;
    h.nonfinite = a.nonfinite + b.nonfinite;
    h.first_nonfinite = a.first_nonfinite < b.first_nonfinite ? a.first_nonfinite : b.first_nonfinite;
    const bool fa = a.max_speed > b.max_speed || (a.max_speed == b.max_speed && a.fastest < b.fastest);
    h.max_speed = fa ? a.max_speed : b.max_speed;
    h.fastest = fa ? a.fastest : b.fastest;
    const Box<T> box = MinMax<T>{}({a.lo, a.hi}, {b.lo, b.hi});
    h.lo = box.lo;
    h.hi = box.hi;
    const bool oa = a.max_overlap > b.max_overlap || (a.max_overlap == b.max_overlap && a.overlap_i < b.overlap_i);
    h.max_overlap = oa ? a.max_overlap : b.max_overlap;
    h.overlap_i = oa ? a.overlap_i : b.overlap_i;
    h.overlap_j = oa ? a.overlap_j : b.overlap_j;
    h.intersecting = a.intersecting + b.intersecting;
    const bool ia = a.intersecting_i < b.intersecting_i ||
                    (a.intersecting_i == b.intersecting_i && a.intersecting_j < b.intersecting_j);
    h.intersecting_i = ia ? a.intersecting_i : b.intersecting_i;
    h.intersecting_j = ia ? a.intersecting_j : b.intersecting_j;
    h.pairs_over_k = a.pairs_over_k + b.pairs_over_k;
    h.dropped_points = a.dropped_points + b.dropped_points;
    return h;
  }
};

template <class T>
struct AddEnergies {
  ICEDEM_HD Energies<T> operator()(const Energies<T>& a, const Energies<T>& b) const {
    return {a.kinetic_translation + b.kinetic_translation, a.kinetic_rotation + b.kinetic_rotation, a.bond + b.bond,
            a.contact + b.contact, a.gravity + b.gravity};
  }
};
template <class T>
struct ReadScalar {
  const T* v;
  ICEDEM_HD T operator()(PairIndex k) const { return v[k]; }
};
template <class BondLaw, class T>
struct BondEnergy {
  const math::Vec3<T>* x;
  const Index* bi;
  const Index* bj;
  const typename BondLaw::State* s;
  typename BondLaw::Params p;
  ICEDEM_HD T operator()(PairIndex b) const { return BondLaw::energy(p, s[b], math::norm(x[bj[b]] - x[bi[b]])); }
};
template <class T>
struct WallLoadOf {
  const math::Vec3<T>* force;
  const math::Vec3<T>* moment;
  const unsigned* triangle;
  const unsigned* wall_of;
  unsigned wall;
  ICEDEM_HD WallLoad<T> operator()(PairIndex q) const {
    if (wall_of[triangle[q]] != wall) return {};
    return {force[q], moment[q]};
  }
};
template <class T>
struct AddWallLoads {
  ICEDEM_HD WallLoad<T> operator()(const WallLoad<T>& a, const WallLoad<T>& b) const {
    return {a.force + b.force, a.moment + b.moment};
  }
};
/// Mass (kg) and momentum (kg m/s) of a set of elements.
template <class T>
struct Momentum {
  math::Vec3<T> momentum{};
  T mass = T(0);
};
/// Mass and momentum of one element of the viscous band (zero for the others).
template <class T>
struct BandMomentum {
  const math::Vec3<T>* v;
  const T* mass;
  const unsigned char* flags;
  ICEDEM_HD Momentum<T> operator()(Index k) const {
    if (!(flags[k] & viscous_boundary)) return {};
    return {v[k] * mass[k], mass[k]};
  }
};
template <class T>
struct AddMomenta {
  ICEDEM_HD Momentum<T> operator()(const Momentum<T>& a, const Momentum<T>& b) const {
    return {a.momentum + b.momentum, a.mass + b.mass};
  }
};
struct Live {
  ICEDEM_HD bool operator()(unsigned char f) const { return !(f & (dormant | retired)); }
};
struct NotIntact {
  ICEDEM_HD bool operator()(std::uint32_t s) const { return s != 0xffffffffu; }
};
struct BrokenSince {
  const std::uint32_t* step;
  std::uint32_t since;
  ICEDEM_HD bool operator()(PairIndex b) const { return step[b] != 0xffffffffu && step[b] >= since; }
};
}  // namespace detail

}  // namespace icedem
