// Plane geometry for the driving simulator: vectors, oriented boxes (cars),
// box-box overlap by separating axes and ray-box intersection by slabs.
// Header-only and branch-light: the simulator calls these a few hundred times
// per step and must reach 200k steps per second on one thread.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace rv::envs::driving {

struct Vec2 {
  double x = 0, y = 0;
  Vec2 operator+(Vec2 o) const { return {x + o.x, y + o.y}; }
  Vec2 operator-(Vec2 o) const { return {x - o.x, y - o.y}; }
  Vec2 operator*(double s) const { return {x * s, y * s}; }
  double dot(Vec2 o) const { return x * o.x + y * o.y; }
  double cross(Vec2 o) const { return x * o.y - y * o.x; }
  double norm() const { return std::sqrt(x * x + y * y); }
  double norm2() const { return x * x + y * y; }
};

inline Vec2 direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

// A rectangle: centre, heading (the unit vector of its length axis) and half sizes.
struct Box {
  Vec2 centre;
  Vec2 axis{1, 0};
  double half_length = 2.3, half_width = 0.95;

  Vec2 side() const { return {-axis.y, axis.x}; }
  double radius() const { return std::sqrt(half_length * half_length + half_width * half_width); }
};

// Half extent of `b` projected on the unit vector `u`.
inline double projected_radius(const Box& b, Vec2 u) {
  return b.half_length * std::fabs(b.axis.dot(u)) + b.half_width * std::fabs(b.side().dot(u));
}

// True when the boxes overlap (separating-axis test on the four edge normals).
inline bool overlap(const Box& a, const Box& b) {
  Vec2 d = b.centre - a.centre;
  double r = a.radius() + b.radius();
  if (d.norm2() > r * r) return false;
  for (Vec2 u : {a.axis, a.side(), b.axis, b.side()}) {
    if (std::fabs(d.dot(u)) > projected_radius(a, u) + projected_radius(b, u)) return false;
  }
  return true;
}

// Distance along the unit ray (origin, dir) to `b`, or +inf when it misses
// (0 when the origin is inside the box).
inline double ray_hit(Vec2 origin, Vec2 dir, const Box& b) {
  Vec2 rel = origin - b.centre;
  Vec2 side = b.side();
  double o[2] = {rel.dot(b.axis), rel.dot(side)};
  double dd[2] = {dir.dot(b.axis), dir.dot(side)};
  double h[2] = {b.half_length, b.half_width};
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 2; ++i) {
    if (std::fabs(dd[i]) < 1e-12) {
      if (std::fabs(o[i]) > h[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double inv = 1.0 / dd[i];
    double ta = (-h[i] - o[i]) * inv, tb = (h[i] - o[i]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

}  // namespace rv::envs::driving
