#include "swarmcare/world/geometry.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::world {

double RaySegment(Vec2 origin, Vec2 direction, Vec2 a, Vec2 b) {
  // origin + t·d = a + s·(b − a): solve with 2-D cross products.
  const Vec2 e = b - a;
  const double denom = Cross(direction, e);
  if (denom == 0.0) return kNoHit;
  const Vec2 w = a - origin;
  const double t = Cross(w, e) / denom;
  const double s = Cross(w, direction) / denom;
  if (t < 0.0 || s < 0.0 || s > 1.0) return kNoHit;
  return t;
}

double RayCircle(Vec2 origin, Vec2 direction, Vec2 centre, double radius_m) {
  const Vec2 rel = origin - centre;
  const double c = Dot(rel, rel) - radius_m * radius_m;
  if (c <= 0.0) return kNoHit;  // starts inside: back faces are not seen
  const double half_b = Dot(rel, direction);
  if (half_b >= 0.0) return kNoHit;  // moving away
  const double a = Dot(direction, direction);
  const double disc = half_b * half_b - a * c;
  if (disc < 0.0) return kNoHit;
  return c / (-half_b + std::sqrt(disc));  // entry root, cancellation-free form
}

namespace {
// Slab test in the rectangle's own frame. Returns false if the line misses.
bool RectangleInterval(Vec2 origin, Vec2 direction, const Primitive& r, double* t_in,
                       double* t_out) {
  const Vec2 perp{-r.axis.y, r.axis.x};
  const Vec2 rel = origin - r.a;
  const double o[2] = {Dot(rel, r.axis), Dot(rel, perp)};
  const double d[2] = {Dot(direction, r.axis), Dot(direction, perp)};
  const double half[2] = {r.half_length_m, r.half_width_m};
  double lo = -kNoHit, hi = kNoHit;
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (std::abs(o[k]) > half[k]) return false;
      continue;
    }
    double t1 = (-half[k] - o[k]) / d[k];
    double t2 = (half[k] - o[k]) / d[k];
    if (t1 > t2) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
  }
  if (lo > hi) return false;
  *t_in = lo;
  *t_out = hi;
  return true;
}
}  // namespace

double RayRectangle(Vec2 origin, Vec2 direction, const Primitive& rectangle) {
  double t_in = 0.0, t_out = 0.0;
  if (!RectangleInterval(origin, direction, rectangle, &t_in, &t_out)) return kNoHit;
  if (t_in < 0.0) return kNoHit;  // starts inside (or the rectangle is behind)
  return t_in;
}

bool RayFootprintInterval(Vec2 origin, Vec2 direction, const Primitive& primitive, double* t_in,
                          double* t_out) {
  switch (primitive.shape) {
    case ShapeType::kSegment: {
      const Vec2 e = primitive.b - primitive.a;
      const double denom = Cross(direction, e);
      if (denom == 0.0) return false;
      const Vec2 w = primitive.a - origin;
      const double s = Cross(w, direction) / denom;
      if (s < 0.0 || s > 1.0) return false;
      *t_in = *t_out = Cross(w, e) / denom;
      return true;
    }
    case ShapeType::kRectangle:
      return RectangleInterval(origin, direction, primitive, t_in, t_out);
    case ShapeType::kCircle: {
      const Vec2 rel = origin - primitive.a;
      const double a = Dot(direction, direction);
      const double half_b = Dot(rel, direction);
      const double c = Dot(rel, rel) - primitive.radius_m * primitive.radius_m;
      const double disc = half_b * half_b - a * c;
      if (disc < 0.0 || a == 0.0) return false;
      const double root = std::sqrt(disc);
      *t_in = (-half_b - root) / a;
      *t_out = (-half_b + root) / a;
      return true;
    }
  }
  return false;
}

double RayPrimitive(Vec2 origin, Vec2 direction, const Primitive& primitive) {
  switch (primitive.shape) {
    case ShapeType::kSegment:
      return RaySegment(origin, direction, primitive.a, primitive.b);
    case ShapeType::kRectangle:
      return RayRectangle(origin, direction, primitive);
    case ShapeType::kCircle:
      return RayCircle(origin, direction, primitive.a, primitive.radius_m);
  }
  return kNoHit;
}

double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b, Vec2* closest) {
  const Vec2 e = b - a;
  const double len2 = Dot(e, e);
  double s = len2 > 0.0 ? Dot(p - a, e) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec2 q = a + s * e;
  if (closest != nullptr) *closest = q;
  return Norm(p - q);
}

double SignedDistance(Vec2 point, const Primitive& primitive, Vec2* closest) {
  switch (primitive.shape) {
    case ShapeType::kSegment:
      return PointSegmentDistance(point, primitive.a, primitive.b, closest);
    case ShapeType::kRectangle: {
      const Vec2 perp{-primitive.axis.y, primitive.axis.x};
      const Vec2 rel = point - primitive.a;
      const double u = Dot(rel, primitive.axis), v = Dot(rel, perp);
      const double du = std::abs(u) - primitive.half_length_m;
      const double dv = std::abs(v) - primitive.half_width_m;
      double cu = 0.0, cv = 0.0, distance = 0.0;
      if (du > 0.0 || dv > 0.0) {  // outside: clamp to the rectangle
        cu = std::clamp(u, -primitive.half_length_m, primitive.half_length_m);
        cv = std::clamp(v, -primitive.half_width_m, primitive.half_width_m);
        distance = std::hypot(std::max(du, 0.0), std::max(dv, 0.0));
      } else if (du > dv) {  // inside, nearest the short ends
        cu = std::copysign(primitive.half_length_m, u);
        cv = v;
        distance = du;
      } else {  // inside, nearest a long side
        cu = u;
        cv = std::copysign(primitive.half_width_m, v);
        distance = dv;
      }
      if (closest != nullptr) *closest = primitive.a + cu * primitive.axis + cv * perp;
      return distance;
    }
    case ShapeType::kCircle: {
      const Vec2 rel = point - primitive.a;
      const double d = Norm(rel);
      if (closest != nullptr) {
        *closest = d > 0.0 ? primitive.a + (primitive.radius_m / d) * rel
                           : primitive.a + Vec2{primitive.radius_m, 0.0};
      }
      return d - primitive.radius_m;
    }
  }
  return kNoHit;
}

namespace {
bool SegmentsCross(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  const double d1 = Cross(a1 - a0, b0 - a0), d2 = Cross(a1 - a0, b1 - a0);
  const double d3 = Cross(b1 - b0, a0 - b0), d4 = Cross(b1 - b0, a1 - b0);
  return ((d1 > 0.0) != (d2 > 0.0)) && ((d3 > 0.0) != (d4 > 0.0)) && d1 != 0.0 && d2 != 0.0 &&
         d3 != 0.0 && d4 != 0.0;
}
}  // namespace

double SegmentSegmentDistance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1) {
  if (SegmentsCross(a0, a1, b0, b1)) return 0.0;
  return std::min({PointSegmentDistance(a0, b0, b1), PointSegmentDistance(a1, b0, b1),
                   PointSegmentDistance(b0, a0, a1), PointSegmentDistance(b1, a0, a1)});
}

void RectangleCorners(const Primitive& r, Vec2 corners[4]) {
  const Vec2 u = r.half_length_m * r.axis;
  const Vec2 v = r.half_width_m * Vec2{-r.axis.y, r.axis.x};
  corners[0] = r.a - u - v;
  corners[1] = r.a + u - v;
  corners[2] = r.a + u + v;
  corners[3] = r.a - u + v;
}

double SegmentPrimitiveDistance(Vec2 p0, Vec2 p1, const Primitive& primitive) {
  switch (primitive.shape) {
    case ShapeType::kSegment:
      return SegmentSegmentDistance(p0, p1, primitive.a, primitive.b);
    case ShapeType::kRectangle: {
      if (SignedDistance(p0, primitive) <= 0.0 || SignedDistance(p1, primitive) <= 0.0) return 0.0;
      Vec2 c[4];
      RectangleCorners(primitive, c);
      double best = kNoHit;
      for (int k = 0; k < 4; ++k) best = std::min(best, SegmentSegmentDistance(p0, p1, c[k], c[(k + 1) % 4]));
      return best;
    }
    case ShapeType::kCircle:
      return std::max(0.0, PointSegmentDistance(primitive.a, p0, p1) - primitive.radius_m);
  }
  return kNoHit;
}

}  // namespace swarmcare::world
