// Exact 2-D geometry on the footprints of scene primitives: ray intersections and distances.
// Rays are p(t) = origin + t·direction with t ≥ 0 in units of `direction` (not necessarily unit).
#pragma once

#include <limits>

#include "swarmcare/common/types.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::world {

inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

// Ray vs segment [a, b] (two-sided). Returns the smallest t ≥ 0 or kNoHit (also for a ray parallel
// to the segment).
double RaySegment(Vec2 origin, Vec2 direction, Vec2 a, Vec2 b);

// Ray vs circle: the entry t ≥ 0, or kNoHit; a ray starting inside the circle gets kNoHit.
double RayCircle(Vec2 origin, Vec2 direction, Vec2 centre, double radius_m);

// Ray vs oriented rectangle (a primitive of shape kRectangle): the entry t ≥ 0, or kNoHit; a ray
// starting inside gets kNoHit.
double RayRectangle(Vec2 origin, Vec2 direction, const Primitive& rectangle);

// The parameter interval [t_in, t_out] over which the infinite ray line is inside a footprint
// (rectangle or circle; t may be negative). For a segment t_in = t_out = the crossing parameter.
// Returns false if the line misses it.
bool RayFootprintInterval(Vec2 origin, Vec2 direction, const Primitive& primitive, double* t_in,
                          double* t_out);

// Ray vs any primitive's footprint (dispatch on shape), with the conventions above.
double RayPrimitive(Vec2 origin, Vec2 direction, const Primitive& primitive);

// Signed distance from a point to a footprint: positive outside, negative inside (rectangles,
// circles), never negative for segments. *closest receives the closest boundary point.
double SignedDistance(Vec2 point, const Primitive& primitive, Vec2* closest = nullptr);

// Distance from a point to segment [a, b]; *closest receives the closest point.
double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b, Vec2* closest = nullptr);

// Distance between segments [a0, a1] and [b0, b1] (0 if they cross).
double SegmentSegmentDistance(Vec2 a0, Vec2 a1, Vec2 b0, Vec2 b1);

// Distance from segment [p0, p1] to a footprint (0 if it touches or enters it).
double SegmentPrimitiveDistance(Vec2 p0, Vec2 p1, const Primitive& primitive);

// The four corners of a rectangle primitive, counter-clockwise.
void RectangleCorners(const Primitive& rectangle, Vec2 corners[4]);

}  // namespace swarmcare::world
