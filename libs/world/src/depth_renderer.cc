#include "swarmcare/world/depth_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <stdexcept>
#include <string>

#include "swarmcare/world/geometry.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// AVX2 kernels (four rows or pixels at a time) and AVX-512 ones (eight) next to the SSE2 ones,
// chosen at run time (DepthRenderer::set_kernels): compiled with per-function target attributes,
// so the library still runs on any x86-64. They do the same IEEE operations per pixel as the SSE2 and scalar
// code (no FMA), so every path renders byte-identical frames.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define SWARMCARE_WORLD_AVX2 1
#include <immintrin.h>
#define SWARMCARE_TARGET_AVX2 __attribute__((target("avx2")))
#define SWARMCARE_TARGET_AVX512 __attribute__((target("avx2,avx512f,avx512dq,avx512vl")))
#endif

namespace swarmcare::world {

namespace {

using detail::CylinderRecord;
using detail::FaceRecord;
using detail::RowBound;

constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = std::numbers::pi / 2.0;
constexpr double kBig = 1e300;
// Columns rendered before their pixels are written out row by row (keeps the stores contiguous).
// 8 columns × 480 rows of doubles (30 KB) stay in the L1 cache between the column pass and the
// row pass; 16 (61 KB) did not. The frame does not depend on it (noise is keyed by pixel).
constexpr int kTileColumns = 8;

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;
};
inline double Dot3(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3 Horizontal(Vec2 v) { return {v.x, v.y, 0.0}; }

// Camera geometry of one frame, in world coordinates. Pixel ray D = axis + xn·right + yn·down has a
// unit component along the optical axis, so the ray parameter t of a hit is its depth z.
struct Camera {
  Vec3 origin;
  Vec2 origin_h;
  double heading_rad = 0.0;
  double cos_pitch = 1.0, sin_pitch = 0.0;
  Vec2 forward_h, left_h;
  Vec3 axis, right, down;
};

Camera MakeCamera(const Pose2D& robot_pose, const CameraMount& mount) {
  Camera cam;
  cam.origin_h = RobotToWorld(robot_pose, {mount.x_m, mount.y_m});
  cam.origin = {cam.origin_h.x, cam.origin_h.y, mount.z_m};
  cam.heading_rad = robot_pose.heading_rad + mount.yaw_rad;
  cam.cos_pitch = std::cos(mount.pitch_down_rad);
  cam.sin_pitch = std::sin(mount.pitch_down_rad);
  cam.forward_h = {std::cos(cam.heading_rad), std::sin(cam.heading_rad)};
  cam.left_h = {-cam.forward_h.y, cam.forward_h.x};
  const double c = cam.cos_pitch, s = cam.sin_pitch;
  cam.axis = {c * cam.forward_h.x, c * cam.forward_h.y, -s};
  cam.right = {-cam.left_h.x, -cam.left_h.y, 0.0};
  cam.down = {-s * cam.forward_h.x, -s * cam.forward_h.y, -c};
  return cam;
}

// Depth in metres → raw millimetre value (0 stays 0 = invalid).
inline std::uint16_t ToMillimetres(double depth_m) {
  return static_cast<std::uint16_t>(std::min(65535.0, depth_m * 1000.0 + 0.5));
}

// Angular interval (relative to the camera heading, lo ≤ hi, width < π) under which a footprint is
// seen from the camera. Returns 0 if it cannot be seen, 1 for an interval, 2 if the camera is inside
// a rectangle's footprint (every direction).
int AngularInterval(const Primitive& p, const Camera& cam, double* lo, double* hi) {
  auto rel_angle = [&](Vec2 q) {
    const Vec2 d = q - cam.origin_h;
    return WrapAngle(std::atan2(d.y, d.x) - cam.heading_rad);
  };
  switch (p.shape) {
    case ShapeType::kCircle: {
      const double d = Norm(p.a - cam.origin_h);
      if (d <= p.radius_m) return 0;
      const double mid = rel_angle(p.a), half = std::asin(p.radius_m / d);
      *lo = mid - half;
      *hi = mid + half;
      return 1;
    }
    case ShapeType::kSegment:
    case ShapeType::kRectangle: {
      Vec2 corners[4];
      int n = 2;
      if (p.shape == ShapeType::kSegment) {
        corners[0] = p.a;
        corners[1] = p.b;
      } else {
        if (SignedDistance(cam.origin_h, p) <= 0.0) return 2;
        RectangleCorners(p, corners);
        n = 4;
      }
      const double first = rel_angle(corners[0]);
      double min_rel = 0.0, max_rel = 0.0;
      for (int k = 1; k < n; ++k) {
        const double r = WrapAngle(rel_angle(corners[k]) - first);
        min_rel = std::min(min_rel, r);
        max_rel = std::max(max_rel, r);
      }
      const double mid = WrapAngle(first + 0.5 * (min_rel + max_rel));
      const double half = 0.5 * (max_rel - min_rel);
      *lo = mid - half;
      *hi = mid + half;
      return 1;
    }
  }
  return 0;
}

// Per-frame row/column geometry shared by the face and cylinder setup.
struct FrameGeometry {
  double cx = 0.0, fx = 1.0;
  int width = 0, height = 0;
  bool azimuth_culling = false;  // every pixel ray points forward horizontally (Df > 0)
  double df_min = 0.0, df_max = 0.0;
  double max_horizontal_reach_m = kBig;
};

// Column range [lo, hi] of an angular interval [d1, d2] (relative to the heading).
bool ColumnRange(const FrameGeometry& g, double d1, double d2, int* lo, int* hi) {
  if (!g.azimuth_culling) {
    *lo = 0;
    *hi = g.width - 1;
    return true;
  }
  if (d2 <= -kHalfPi || d1 >= kHalfPi) return false;
  // A pixel's azimuth δ satisfies tan δ = −xn / Df(yn) with Df ∈ [df_min, df_max].
  double xn_min = -kBig, xn_max = kBig;
  if (d2 < kHalfPi) xn_min = std::min(-std::tan(d2) * g.df_min, -std::tan(d2) * g.df_max);
  if (d1 > -kHalfPi) xn_max = std::max(-std::tan(d1) * g.df_min, -std::tan(d1) * g.df_max);
  const double u_lo = std::max(-1.0, std::floor(g.cx + g.fx * std::max(xn_min, -1e6)) - 1.0);
  const double u_hi = std::min(static_cast<double>(g.width), std::ceil(g.cx + g.fx * std::min(xn_max, 1e6)) + 1.0);
  *lo = std::max(0, static_cast<int>(u_lo));
  *hi = std::min(g.width - 1, static_cast<int>(u_hi));
  return *lo <= *hi;
}

// Turns "p0 + p1·xn + q·yn ≤ 0" into a row bound.
RowBound MakeBound(double p0, double p1, double q) {
  RowBound b;
  if (q == 0.0) {
    b.type = RowBound::Type::kColumn;
    b.b0 = p0;
    b.b1 = p1;
    return b;
  }
  // yn ≤ −(p0 + p1·xn)/q for q > 0, yn ≥ … for q < 0.
  b.type = q > 0.0 ? RowBound::Type::kUpper : RowBound::Type::kLower;
  b.b0 = -p0 / q;
  b.b1 = -p1 / q;
  return b;
}

// Adds the face n·P = d0 (outward normal n) bounded by constraints g_j·P ≤ e_j, if the camera is on
// its outer side. At a hit, inverse depth = n·D / k with k = d0 − n·O < 0, and each constraint
// becomes linear in yn after multiplication by the (positive) inverse depth.
void AddFace(const Camera& cam, Vec3 n, double d0, const Vec3* g, const double* e, int count,
             int column_lo, int column_hi, std::vector<FaceRecord>* faces) {
  const double k = d0 - Dot3(n, cam.origin);
  if (!(k < -1e-12)) return;  // camera on or behind the plane: back face or edge-on
  FaceRecord f;
  f.alpha0 = Dot3(n, cam.axis) / k;
  f.alpha1 = Dot3(n, cam.right) / k;
  f.beta = Dot3(n, cam.down) / k;
  f.column_lo = column_lo;
  f.column_hi = column_hi;
  // In front of the camera: inverse depth ≥ 1e-9 (depth ≤ 1e9 m).
  f.bounds[f.bound_count++] = MakeBound(-f.alpha0 + 1e-9, -f.alpha1, -f.beta);
  for (int j = 0; j < count; ++j) {
    const double G = Dot3(g[j], cam.origin) - e[j];
    f.bounds[f.bound_count++] = MakeBound(G * f.alpha0 + Dot3(g[j], cam.axis),
                                          G * f.alpha1 + Dot3(g[j], cam.right),
                                          G * f.beta + Dot3(g[j], cam.down));
  }
  faces->push_back(f);
}

// Row interval [v_lo, v_hi] (possibly empty) allowed by a set of bounds in column xn.
inline void RowInterval(const RowBound* bounds, int count, double xn, double cy, double fy,
                        int height, int* v_lo, int* v_hi) {
  double lo = -kBig, hi = kBig;
  for (int j = 0; j < count; ++j) {
    const RowBound& b = bounds[j];
    const double value = b.b0 + b.b1 * xn;
    switch (b.type) {
      case RowBound::Type::kUpper: hi = std::min(hi, value); break;
      case RowBound::Type::kLower: lo = std::max(lo, value); break;
      case RowBound::Type::kColumn:
        if (value > 0.0) {
          *v_lo = 0;
          *v_hi = -1;
          return;
        }
        break;
    }
  }
  const double r_lo = std::ceil(std::max(cy + fy * std::max(lo, -1e7), -1.0));
  const double r_hi = std::floor(std::min(cy + fy * std::min(hi, 1e7), static_cast<double>(height)));
  *v_lo = std::max(0, static_cast<int>(r_lo));
  *v_hi = std::min(height - 1, static_cast<int>(r_hi));
}

void AddPrimitive(const Primitive& p, const Camera& cam, const FrameGeometry& geo,
                  std::vector<FaceRecord>* faces, std::vector<CylinderRecord>* cylinders) {
  const double h = cam.origin.z;
  if (std::max(0.0, SignedDistance(cam.origin_h, p)) > geo.max_horizontal_reach_m) return;
  double d1 = 0.0, d2 = 0.0;
  const int seen = AngularInterval(p, cam, &d1, &d2);
  if (seen == 0) return;
  int col_lo = 0, col_hi = geo.width - 1;
  if (seen == 1 && !ColumnRange(geo, d1, d2, &col_lo, &col_hi)) return;
  const Vec3 up{0.0, 0.0, 1.0}, down{0.0, 0.0, -1.0};

  switch (p.shape) {
    case ShapeType::kSegment: {
      const Vec2 m2 = (1.0 / Norm(p.b - p.a)) * (p.b - p.a);
      Vec2 n2{-m2.y, m2.x};
      double d0 = Dot(n2, p.a);
      if (Dot(n2, cam.origin_h) < d0) {
        n2 = -1.0 * n2;
        d0 = -d0;
      }
      const Vec3 m = Horizontal(m2);
      const Vec3 g[4] = {{-m.x, -m.y, 0.0}, m, down, up};
      const double e[4] = {-Dot(m2, p.a), Dot(m2, p.b), -p.z_min_m, p.z_max_m};
      AddFace(cam, Horizontal(n2), d0, g, e, 4, col_lo, col_hi, faces);
      return;
    }
    case ShapeType::kRectangle: {
      const Vec2 perp{-p.axis.y, p.axis.x};
      // Outward side normals and the matching half extents / tangents.
      const Vec2 normals[4] = {p.axis, -1.0 * p.axis, perp, -1.0 * perp};
      const double offsets[4] = {p.half_length_m, p.half_length_m, p.half_width_m, p.half_width_m};
      const double tangent_half[4] = {p.half_width_m, p.half_width_m, p.half_length_m,
                                      p.half_length_m};
      const Vec3 side_g[4] = {Horizontal(normals[0]), Horizontal(normals[1]),
                              Horizontal(normals[2]), Horizontal(normals[3])};
      double side_e[4];
      for (int k = 0; k < 4; ++k) side_e[k] = Dot(normals[k], p.a) + offsets[k];
      for (int k = 0; k < 4; ++k) {
        const Vec2 t2 = k < 2 ? perp : p.axis;
        const Vec3 t = Horizontal(t2);
        const Vec3 g[4] = {t, {-t.x, -t.y, 0.0}, down, up};
        const double e[4] = {Dot(t2, p.a) + tangent_half[k], -Dot(t2, p.a) + tangent_half[k],
                             -p.z_min_m, p.z_max_m};
        AddFace(cam, side_g[k], side_e[k], g, e, 4, col_lo, col_hi, faces);
      }
      if (h > p.z_max_m) AddFace(cam, up, p.z_max_m, side_g, side_e, 4, col_lo, col_hi, faces);
      if (h < p.z_min_m) AddFace(cam, down, -p.z_min_m, side_g, side_e, 4, col_lo, col_hi, faces);
      return;
    }
    case ShapeType::kCircle: {
      CylinderRecord c;
      const Vec2 rel = cam.origin_h - p.a;
      c.rel_f = Dot(rel, cam.forward_h);
      c.rel_l = Dot(rel, cam.left_h);
      c.c0 = Dot(rel, rel) - p.radius_m * p.radius_m;
      c.inv_c0 = 1.0 / c.c0;
      c.radius2 = p.radius_m * p.radius_m;
      c.z_lo_rel = p.z_min_m - h;
      c.z_hi_rel = p.z_max_m - h;
      if (h > p.z_max_m) {
        c.has_cap = true;
        c.inv_cap_dz = 1.0 / (p.z_max_m - h);
      } else if (h < p.z_min_m) {
        c.has_cap = true;
        c.inv_cap_dz = 1.0 / (p.z_min_m - h);
      }
      c.column_lo = col_lo;
      c.column_hi = col_hi;
      if (geo.azimuth_culling) {
        // tan d1 ≤ −xn/Df ≤ tan d2 with Df = c − s·yn > 0, one margin row each side (the
        // per-pixel test is exact, the bound only has to contain the hit rows).
        const double cp = cam.cos_pitch, sp = cam.sin_pitch;
        if (d1 > -kHalfPi) {
          const double t1 = std::tan(d1);
          c.bounds[c.bound_count++] = MakeBound(t1 * cp, 1.0, -t1 * sp);
        }
        if (d2 < kHalfPi) {
          const double t2 = std::tan(d2);
          c.bounds[c.bound_count++] = MakeBound(-t2 * cp, -1.0, t2 * sp);
        }
        // The body is met at horizontal distances s ∈ [d − r, d + r] and heights [z_min, z_max],
        // so only by rays whose elevation slope lies between (z_min − h)/s and (z_max − h)/s for
        // some such s (the loosest ends are kept). The per-column row bounds follow from it.
        if (cp > 1e-6) {
          const double d = Norm(rel);
          const double s_near = std::max(d - p.radius_m, 1e-9), s_far = d + p.radius_m;
          c.slope_bounded = true;
          c.slope_lo = c.z_lo_rel / (c.z_lo_rel < 0.0 ? s_near : s_far);
          c.slope_hi = c.z_hi_rel / (c.z_hi_rel > 0.0 ? s_near : s_far);
        }
      }
      cylinders->push_back(c);
      return;
    }
  }
}

// The 4096 equiprobable standard-normal quantiles Φ⁻¹((i + ½)/4096), scaled to unit variance.
const std::array<float, 4096>& GaussianTable() {
  static const std::array<float, 4096> table = [] {
    std::array<double, 4096> q{};
    for (int i = 0; i < 4096; ++i) {
      const double p = (i + 0.5) / 4096.0;
      double lo = -10.0, hi = 10.0;  // bisection on Φ(x) = erfc(−x/√2)/2
      for (int it = 0; it < 80; ++it) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::numbers::sqrt2) < p ? lo : hi) = mid;
      }
      q[i] = 0.5 * (lo + hi);
    }
    double sum2 = 0.0;
    for (double v : q) sum2 += v * v;
    const double scale = 1.0 / std::sqrt(sum2 / 4096.0);
    std::array<float, 4096> t{};
    for (int i = 0; i < 4096; ++i) t[i] = static_cast<float>(q[i] * scale);
    return t;
  }();
  return table;
}

inline std::uint64_t SplitMix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// ---- Per-column inner loops (SSE2 two rows at a time where available; the scalar tails and the
// fallback do the same arithmetic in the same order, so both give identical results) ------------

// buf[v] = max(buf[v], a + b·yn[v]) for v in [v_lo, v_hi]: a planar face's inverse depth.
inline void FillFaceRows(double a, double b, const double* yn, int v_lo, int v_hi, double* buf) {
  int v = v_lo;
#if defined(__SSE2__)
  const __m128d va = _mm_set1_pd(a), vb = _mm_set1_pd(b);
  for (; v + 1 <= v_hi; v += 2) {
    const __m128d face = _mm_add_pd(va, _mm_mul_pd(vb, _mm_loadu_pd(yn + v)));
    _mm_storeu_pd(buf + v, _mm_max_pd(_mm_loadu_pd(buf + v), face));
  }
#endif
  for (; v <= v_hi; ++v) buf[v] = std::max(buf[v], a + b * yn[v]);
}

// A cylinder's inverse depth per row, exactly: the side's entry root of |rel + t·D_h|² = r² (in
// inverse-depth form, no division) where the hit height is within [z_min, z_max], and the cap
// facing the camera where its hit point is inside the disc.
inline void FillCylinderRows(const CylinderRecord& c, double xn, const double* row_df,
                             const double* row_dz, int v_lo, int v_hi, double* buf) {
  const double rel_f = c.rel_f, rel_l = c.rel_l, c0 = c.c0, inv_c0 = c.inv_c0;
  const double z_lo = c.z_lo_rel, z_hi = c.z_hi_rel, radius2 = c.radius2;
  const double cap_scale = c.has_cap ? c.inv_cap_dz : 0.0;  // 0 disables the cap
  const double xn2 = xn * xn, rl_xn = rel_l * xn;
  int v = v_lo;
#if defined(__SSE2__)
  const __m128d zero = _mm_setzero_pd();
  const __m128d vrel_f = _mm_set1_pd(rel_f), vrel_l = _mm_set1_pd(rel_l), vc0 = _mm_set1_pd(c0);
  const __m128d vinv_c0 = _mm_set1_pd(inv_c0), vz_lo = _mm_set1_pd(z_lo), vz_hi = _mm_set1_pd(z_hi);
  const __m128d vradius2 = _mm_set1_pd(radius2), vcap = _mm_set1_pd(cap_scale);
  const __m128d vxn = _mm_set1_pd(xn), vxn2 = _mm_set1_pd(xn2), vrl_xn = _mm_set1_pd(rl_xn);
  for (; v + 1 <= v_hi; v += 2) {
    const __m128d df = _mm_loadu_pd(row_df + v), dz = _mm_loadu_pd(row_dz + v);
    const __m128d a = _mm_add_pd(_mm_mul_pd(df, df), vxn2);
    const __m128d half_b = _mm_sub_pd(_mm_mul_pd(vrel_f, df), vrl_xn);
    const __m128d disc = _mm_sub_pd(_mm_mul_pd(half_b, half_b), _mm_mul_pd(a, vc0));
    const __m128d side =
        _mm_mul_pd(_mm_sub_pd(_mm_sqrt_pd(_mm_max_pd(disc, zero)), half_b), vinv_c0);
    const __m128d side_ok = _mm_and_pd(
        _mm_and_pd(_mm_cmpge_pd(disc, zero), _mm_cmpgt_pd(side, zero)),
        _mm_and_pd(_mm_cmpge_pd(dz, _mm_mul_pd(vz_lo, side)), _mm_cmple_pd(dz, _mm_mul_pd(vz_hi, side))));
    const __m128d cap = _mm_mul_pd(dz, vcap);
    const __m128d px = _mm_add_pd(_mm_mul_pd(vrel_f, cap), df);
    const __m128d py = _mm_sub_pd(_mm_mul_pd(vrel_l, cap), vxn);
    const __m128d cap_ok = _mm_and_pd(
        _mm_cmpgt_pd(cap, zero),
        _mm_cmple_pd(_mm_add_pd(_mm_mul_pd(px, px), _mm_mul_pd(py, py)),
                     _mm_mul_pd(_mm_mul_pd(vradius2, cap), cap)));
    const __m128d hit = _mm_max_pd(_mm_and_pd(side_ok, side), _mm_and_pd(cap_ok, cap));
    _mm_storeu_pd(buf + v, _mm_max_pd(_mm_loadu_pd(buf + v), hit));
  }
#endif
  for (; v <= v_hi; ++v) {
    const double df = row_df[v], dz = row_dz[v];
    const double a = df * df + xn2;
    const double half_b = rel_f * df - rl_xn;
    const double disc = half_b * half_b - a * c0;
    const double side = (std::sqrt(std::max(disc, 0.0)) - half_b) * inv_c0;
    const bool side_ok = disc >= 0.0 && side > 0.0 && dz >= z_lo * side && dz <= z_hi * side;
    const double cap = dz * cap_scale;
    const double px = rel_f * cap + df, py = rel_l * cap - xn;
    const bool cap_ok = cap > 0.0 && px * px + py * py <= radius2 * cap * cap;
    buf[v] = std::max(buf[v], std::max(side_ok ? side : 0.0, cap_ok ? cap : 0.0));
  }
}

// depth[v] = 1/inv[v] inside the range gate (inverse depth in [1/max, 1/min]), else 0.
inline void DepthFromInverse(const double* inv, int count, double inv_min_range,
                             double inv_max_range, double* depth) {
  int v = 0;
#if defined(__SSE2__)
  const __m128d one = _mm_set1_pd(1.0), lo = _mm_set1_pd(inv_max_range), hi = _mm_set1_pd(inv_min_range);
  for (; v + 1 < count; v += 2) {
    const __m128d x = _mm_loadu_pd(inv + v);
    const __m128d valid = _mm_and_pd(_mm_cmple_pd(x, hi), _mm_cmpge_pd(x, lo));
    // Invalid lanes divide 1 by 1 instead of by 0 or garbage, then are masked to 0.
    const __m128d safe = _mm_or_pd(_mm_and_pd(valid, x), _mm_andnot_pd(valid, one));
    _mm_storeu_pd(depth + v, _mm_and_pd(valid, _mm_div_pd(one, safe)));
  }
#endif
  for (; v < count; ++v) {
    const bool valid = inv[v] <= inv_min_range && inv[v] >= inv_max_range;
    depth[v] = valid ? 1.0 / inv[v] : 0.0;
  }
}

#if defined(SWARMCARE_WORLD_AVX2)
// ---- AVX2 versions of the kernels above: four rows at a time, the same operations per lane -----

SWARMCARE_TARGET_AVX2 void FillFaceRowsAvx2(double a, double b, const double* yn, int v_lo, int v_hi,
                                            double* buf) {
  int v = v_lo;
  const __m256d va = _mm256_set1_pd(a), vb = _mm256_set1_pd(b);
  for (; v + 3 <= v_hi; v += 4) {
    const __m256d face = _mm256_add_pd(va, _mm256_mul_pd(vb, _mm256_loadu_pd(yn + v)));
    _mm256_storeu_pd(buf + v, _mm256_max_pd(_mm256_loadu_pd(buf + v), face));
  }
  if (v <= v_hi) FillFaceRows(a, b, yn, v, v_hi, buf);
}

SWARMCARE_TARGET_AVX2 void FillCylinderRowsAvx2(const CylinderRecord& c, double xn,
                                                const double* row_df, const double* row_dz,
                                                int v_lo, int v_hi, double* buf) {
  const double cap_scale = c.has_cap ? c.inv_cap_dz : 0.0;  // 0 disables the cap
  const __m256d zero = _mm256_setzero_pd();
  const __m256d vrel_f = _mm256_set1_pd(c.rel_f), vrel_l = _mm256_set1_pd(c.rel_l);
  const __m256d vc0 = _mm256_set1_pd(c.c0), vinv_c0 = _mm256_set1_pd(c.inv_c0);
  const __m256d vz_lo = _mm256_set1_pd(c.z_lo_rel), vz_hi = _mm256_set1_pd(c.z_hi_rel);
  const __m256d vradius2 = _mm256_set1_pd(c.radius2), vcap = _mm256_set1_pd(cap_scale);
  const __m256d vxn = _mm256_set1_pd(xn), vxn2 = _mm256_set1_pd(xn * xn);
  const __m256d vrl_xn = _mm256_set1_pd(c.rel_l * xn);
  int v = v_lo;
  if (!c.has_cap) {
    // No cap (camera between the body's bottom and top): the side alone, as in the AVX-512 kernel.
    for (; v + 3 <= v_hi; v += 4) {
      const __m256d df = _mm256_loadu_pd(row_df + v), dz = _mm256_loadu_pd(row_dz + v);
      const __m256d a = _mm256_add_pd(_mm256_mul_pd(df, df), vxn2);
      const __m256d half_b = _mm256_sub_pd(_mm256_mul_pd(vrel_f, df), vrl_xn);
      const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(half_b, half_b), _mm256_mul_pd(a, vc0));
      const __m256d side = _mm256_mul_pd(
          _mm256_sub_pd(_mm256_sqrt_pd(_mm256_max_pd(disc, zero)), half_b), vinv_c0);
      const __m256d side_ok = _mm256_and_pd(
          _mm256_and_pd(_mm256_cmp_pd(disc, zero, _CMP_GE_OS), _mm256_cmp_pd(side, zero, _CMP_GT_OS)),
          _mm256_and_pd(_mm256_cmp_pd(dz, _mm256_mul_pd(vz_lo, side), _CMP_GE_OS),
                        _mm256_cmp_pd(dz, _mm256_mul_pd(vz_hi, side), _CMP_LE_OS)));
      _mm256_storeu_pd(buf + v, _mm256_max_pd(_mm256_loadu_pd(buf + v), _mm256_and_pd(side_ok, side)));
    }
  }
  for (; v + 3 <= v_hi; v += 4) {
    const __m256d df = _mm256_loadu_pd(row_df + v), dz = _mm256_loadu_pd(row_dz + v);
    const __m256d a = _mm256_add_pd(_mm256_mul_pd(df, df), vxn2);
    const __m256d half_b = _mm256_sub_pd(_mm256_mul_pd(vrel_f, df), vrl_xn);
    const __m256d disc = _mm256_sub_pd(_mm256_mul_pd(half_b, half_b), _mm256_mul_pd(a, vc0));
    const __m256d side =
        _mm256_mul_pd(_mm256_sub_pd(_mm256_sqrt_pd(_mm256_max_pd(disc, zero)), half_b), vinv_c0);
    const __m256d side_ok = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(disc, zero, _CMP_GE_OS), _mm256_cmp_pd(side, zero, _CMP_GT_OS)),
        _mm256_and_pd(_mm256_cmp_pd(dz, _mm256_mul_pd(vz_lo, side), _CMP_GE_OS),
                      _mm256_cmp_pd(dz, _mm256_mul_pd(vz_hi, side), _CMP_LE_OS)));
    const __m256d cap = _mm256_mul_pd(dz, vcap);
    const __m256d px = _mm256_add_pd(_mm256_mul_pd(vrel_f, cap), df);
    const __m256d py = _mm256_sub_pd(_mm256_mul_pd(vrel_l, cap), vxn);
    const __m256d cap_ok = _mm256_and_pd(
        _mm256_cmp_pd(cap, zero, _CMP_GT_OS),
        _mm256_cmp_pd(_mm256_add_pd(_mm256_mul_pd(px, px), _mm256_mul_pd(py, py)),
                      _mm256_mul_pd(_mm256_mul_pd(vradius2, cap), cap), _CMP_LE_OS));
    const __m256d hit = _mm256_max_pd(_mm256_and_pd(side_ok, side), _mm256_and_pd(cap_ok, cap));
    _mm256_storeu_pd(buf + v, _mm256_max_pd(_mm256_loadu_pd(buf + v), hit));
  }
  if (v <= v_hi) FillCylinderRows(c, xn, row_df, row_dz, v, v_hi, buf);
}

SWARMCARE_TARGET_AVX2 void DepthFromInverseAvx2(const double* inv, int count, double inv_min_range,
                                                double inv_max_range, double* depth) {
  const __m256d one = _mm256_set1_pd(1.0), lo = _mm256_set1_pd(inv_max_range);
  const __m256d hi = _mm256_set1_pd(inv_min_range);
  int v = 0;
  for (; v + 3 < count; v += 4) {
    const __m256d x = _mm256_loadu_pd(inv + v);
    const __m256d valid =
        _mm256_and_pd(_mm256_cmp_pd(x, hi, _CMP_LE_OS), _mm256_cmp_pd(x, lo, _CMP_GE_OS));
    const __m256d safe = _mm256_or_pd(_mm256_and_pd(valid, x), _mm256_andnot_pd(valid, one));
    _mm256_storeu_pd(depth + v, _mm256_and_pd(valid, _mm256_div_pd(one, safe)));
  }
  if (v < count) DepthFromInverse(inv + v, count - v, inv_min_range, inv_max_range, depth + v);
}

// Low 64 bits of a·b per 64-bit lane (AVX2 has no 64-bit multiply): a_lo·b_lo + (a_hi·b_lo +
// a_lo·b_hi)·2³², exactly the wrap-around product of the scalar code.
SWARMCARE_TARGET_AVX2 inline __m256i MulLo64(__m256i a, std::uint64_t b) {
  const __m256i b_lo = _mm256_set1_epi64x(static_cast<long long>(b & 0xFFFFFFFFULL));
  const __m256i b_hi = _mm256_set1_epi64x(static_cast<long long>(b >> 32));
  const __m256i cross = _mm256_add_epi64(_mm256_mul_epu32(_mm256_srli_epi64(a, 32), b_lo),
                                         _mm256_mul_epu32(a, b_hi));
  return _mm256_add_epi64(_mm256_mul_epu32(a, b_lo), _mm256_slli_epi64(cross, 32));
}

SWARMCARE_TARGET_AVX2 inline __m256i SplitMix64x4(__m256i z) {
  z = MulLo64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 30)), 0xBF58476D1CE4E5B9ULL);
  z = MulLo64(_mm256_xor_si256(z, _mm256_srli_epi64(z, 27)), 0x94D049BB133111EBULL);
  return _mm256_xor_si256(z, _mm256_srli_epi64(z, 31));
}

// Four depths in metres → millimetre values as int32 (ToMillimetres).
SWARMCARE_TARGET_AVX2 inline __m128i MillimetresX4(__m256d z) {
  return _mm256_cvttpd_epi32(_mm256_min_pd(
      _mm256_add_pd(_mm256_mul_pd(z, _mm256_set1_pd(1000.0)), _mm256_set1_pd(0.5)),
      _mm256_set1_pd(65535.0)));
}

// The same with noise: 0 where the depth is invalid or `keep` (the dropout draw) is clear, else
// the depth plus σ(z)·g, at least 1 mm, in millimetres.
SWARMCARE_TARGET_AVX2 inline __m128i NoisyMillimetresX4(__m256d z, __m256d keep, __m256d g,
                                                        double sigma_coeff) {
  const __m256d kept = _mm256_and_pd(_mm256_cmp_pd(z, _mm256_setzero_pd(), _CMP_GT_OS), keep);
  const __m256d sigma = _mm256_set1_pd(sigma_coeff);
  const __m256d noisy_z = _mm256_max_pd(
      _mm256_add_pd(z, _mm256_mul_pd(_mm256_mul_pd(_mm256_mul_pd(sigma, z), z), g)),
      _mm256_set1_pd(0.001));
  return _mm256_cvttpd_epi32(_mm256_and_pd(
      kept, _mm256_min_pd(_mm256_add_pd(_mm256_mul_pd(noisy_z, _mm256_set1_pd(1000.0)),
                                        _mm256_set1_pd(0.5)),
                          _mm256_set1_pd(65535.0))));
}

// Row pass of one full tile (kTileColumns = 8 columns starting at u0, column-major with stride H)
// for rows [0, rows4), rows4 a multiple of 4: 4×4 transposes into rows, then per row of 8 pixels
// the same noise, dropout and millimetre rounding as the SSE2 row pass (the four SplitMix64 hashes
// of the row's pixel pairs at once), stored as 8 contiguous values.
SWARMCARE_TARGET_AVX2 void WriteTileRowsAvx2(const double* tile, int H, int rows4, int W, int u0,
                                             bool noisy, std::uint64_t key,
                                             std::uint32_t drop_threshold, double sigma_coeff,
                                             const float* gauss, const int* image_row_of,
                                             std::uint16_t* data) {
  static_assert(kTileColumns == 8, "the AVX2 row pass handles 8-column tiles");
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  const __m256d zero = _mm256_setzero_pd();
  // Lane j hashes the pair (2j, 2j + 1): counter offsets 0, 2, 4, 6 times the golden step.
  const __m256i pair_offsets = _mm256_set_epi64x(static_cast<long long>(6 * kGolden),
                                                 static_cast<long long>(4 * kGolden),
                                                 static_cast<long long>(2 * kGolden), 0);
  const __m256i low20 = _mm256_set1_epi32(0xFFFFF);
  const __m256i keep_above = _mm256_set1_epi32(static_cast<int>(drop_threshold) - 1);
  for (int v = 0; v < rows4; v += 4) {
    __m256d rows[4][2];  // [row][columns 0-3 / 4-7]
    for (int half_index = 0; half_index < 2; ++half_index) {
      const double* col = tile + static_cast<std::size_t>(4 * half_index) * H + v;
      const __m256d c0 = _mm256_loadu_pd(col), c1 = _mm256_loadu_pd(col + H);
      const __m256d c2 = _mm256_loadu_pd(col + 2 * H), c3 = _mm256_loadu_pd(col + 3 * H);
      const __m256d t0 = _mm256_unpacklo_pd(c0, c1), t1 = _mm256_unpackhi_pd(c0, c1);
      const __m256d t2 = _mm256_unpacklo_pd(c2, c3), t3 = _mm256_unpackhi_pd(c2, c3);
      rows[0][half_index] = _mm256_permute2f128_pd(t0, t2, 0x20);
      rows[1][half_index] = _mm256_permute2f128_pd(t1, t3, 0x20);
      rows[2][half_index] = _mm256_permute2f128_pd(t0, t2, 0x31);
      rows[3][half_index] = _mm256_permute2f128_pd(t1, t3, 0x31);
    }
    for (int r = 0; r < 4; ++r) {
      const int image_row = image_row_of[v + r];
      std::uint16_t* out = data + static_cast<std::size_t>(image_row) * W + u0;
      __m256d keep_lo = zero, keep_hi = zero, g_lo = zero, g_hi = zero;
      if (noisy) {
        // Counter of pixel pair (u0 + 2j, u0 + 2j + 1) of image row y: y·W + u0 + 2j + 1.
        const std::uint64_t counter0 = static_cast<std::uint64_t>(image_row) * W + u0 + 1;
        const __m256i bits = SplitMix64x4(_mm256_add_epi64(
            _mm256_set1_epi64x(static_cast<long long>(key + counter0 * kGolden)), pair_offsets));
        // As eight 32-bit lanes the hashes are the draws of pixels 0..7 in order (low half first).
        const __m256 g = _mm256_i32gather_ps(gauss, _mm256_srli_epi32(bits, 20), 4);
        g_lo = _mm256_cvtps_pd(_mm256_castps256_ps128(g));
        g_hi = _mm256_cvtps_pd(_mm256_extractf128_ps(g, 1));
        const __m256i keep = _mm256_cmpgt_epi32(_mm256_and_si256(bits, low20), keep_above);
        keep_lo = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(keep)));
        keep_hi = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(keep, 1)));
      }
      const __m128i mm_lo = noisy ? NoisyMillimetresX4(rows[r][0], keep_lo, g_lo, sigma_coeff)
                                  : MillimetresX4(rows[r][0]);
      const __m128i mm_hi = noisy ? NoisyMillimetresX4(rows[r][1], keep_hi, g_hi, sigma_coeff)
                                  : MillimetresX4(rows[r][1]);
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_packus_epi32(mm_lo, mm_hi));
    }
  }
}

// GCC 12's AVX-512 intrinsics start from _mm512_undefined_pd(), which -Wmaybe-uninitialized
// reports (a known false positive); silenced for these kernels only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// ---- AVX-512 versions (eight rows or pixels at a time) of the cylinder and the row pass, the two
// kernels whose arithmetic (not the divider) bounds them; the same operations per lane ---------

SWARMCARE_TARGET_AVX512 void FillCylinderRowsAvx512(const CylinderRecord& c, double xn,
                                                    const double* row_df, const double* row_dz,
                                                    int v_lo, int v_hi, double* buf) {
  const double cap_scale = c.has_cap ? c.inv_cap_dz : 0.0;  // 0 disables the cap
  const __m512d zero = _mm512_setzero_pd();
  const __m512d vrel_f = _mm512_set1_pd(c.rel_f), vrel_l = _mm512_set1_pd(c.rel_l);
  const __m512d vc0 = _mm512_set1_pd(c.c0), vinv_c0 = _mm512_set1_pd(c.inv_c0);
  const __m512d vz_lo = _mm512_set1_pd(c.z_lo_rel), vz_hi = _mm512_set1_pd(c.z_hi_rel);
  const __m512d vradius2 = _mm512_set1_pd(c.radius2), vcap = _mm512_set1_pd(cap_scale);
  const __m512d vxn = _mm512_set1_pd(xn), vxn2 = _mm512_set1_pd(xn * xn);
  const __m512d vrl_xn = _mm512_set1_pd(c.rel_l * xn);
  int v = v_lo;
  if (!c.has_cap) {
    // The camera is between the body's bottom and top (a person seen from a robot): no cap, so
    // the hit is the side's alone (max(side, +0) there equals the side-or-0 value below).
    for (; v + 7 <= v_hi; v += 8) {
      const __m512d df = _mm512_loadu_pd(row_df + v), dz = _mm512_loadu_pd(row_dz + v);
      const __m512d a = _mm512_add_pd(_mm512_mul_pd(df, df), vxn2);
      const __m512d half_b = _mm512_sub_pd(_mm512_mul_pd(vrel_f, df), vrl_xn);
      const __m512d disc = _mm512_sub_pd(_mm512_mul_pd(half_b, half_b), _mm512_mul_pd(a, vc0));
      const __m512d side = _mm512_mul_pd(
          _mm512_sub_pd(_mm512_sqrt_pd(_mm512_max_pd(disc, zero)), half_b), vinv_c0);
      const __mmask8 side_ok =
          _mm512_cmp_pd_mask(disc, zero, _CMP_GE_OS) & _mm512_cmp_pd_mask(side, zero, _CMP_GT_OS) &
          _mm512_cmp_pd_mask(dz, _mm512_mul_pd(vz_lo, side), _CMP_GE_OS) &
          _mm512_cmp_pd_mask(dz, _mm512_mul_pd(vz_hi, side), _CMP_LE_OS);
      _mm512_storeu_pd(buf + v, _mm512_max_pd(_mm512_loadu_pd(buf + v),
                                              _mm512_maskz_mov_pd(side_ok, side)));
    }
  }
  for (; v + 7 <= v_hi; v += 8) {
    const __m512d df = _mm512_loadu_pd(row_df + v), dz = _mm512_loadu_pd(row_dz + v);
    const __m512d a = _mm512_add_pd(_mm512_mul_pd(df, df), vxn2);
    const __m512d half_b = _mm512_sub_pd(_mm512_mul_pd(vrel_f, df), vrl_xn);
    const __m512d disc = _mm512_sub_pd(_mm512_mul_pd(half_b, half_b), _mm512_mul_pd(a, vc0));
    const __m512d side =
        _mm512_mul_pd(_mm512_sub_pd(_mm512_sqrt_pd(_mm512_max_pd(disc, zero)), half_b), vinv_c0);
    const __mmask8 side_ok =
        _mm512_cmp_pd_mask(disc, zero, _CMP_GE_OS) & _mm512_cmp_pd_mask(side, zero, _CMP_GT_OS) &
        _mm512_cmp_pd_mask(dz, _mm512_mul_pd(vz_lo, side), _CMP_GE_OS) &
        _mm512_cmp_pd_mask(dz, _mm512_mul_pd(vz_hi, side), _CMP_LE_OS);
    const __m512d cap = _mm512_mul_pd(dz, vcap);
    const __m512d px = _mm512_add_pd(_mm512_mul_pd(vrel_f, cap), df);
    const __m512d py = _mm512_sub_pd(_mm512_mul_pd(vrel_l, cap), vxn);
    const __mmask8 cap_ok =
        _mm512_cmp_pd_mask(cap, zero, _CMP_GT_OS) &
        _mm512_cmp_pd_mask(_mm512_add_pd(_mm512_mul_pd(px, px), _mm512_mul_pd(py, py)),
                           _mm512_mul_pd(_mm512_mul_pd(vradius2, cap), cap), _CMP_LE_OS);
    // maskz gives +0 where a test fails, as the and-masks of the narrower kernels do.
    const __m512d hit =
        _mm512_max_pd(_mm512_maskz_mov_pd(side_ok, side), _mm512_maskz_mov_pd(cap_ok, cap));
    _mm512_storeu_pd(buf + v, _mm512_max_pd(_mm512_loadu_pd(buf + v), hit));
  }
  if (v <= v_hi) FillCylinderRowsAvx2(c, xn, row_df, row_dz, v, v_hi, buf);
}

// Rows v .. v + 7 of an 8-column tile (column-major with stride H) as 8 vectors of the 8 columns:
// an 8×8 transpose of doubles.
SWARMCARE_TARGET_AVX512 inline void TransposeTileRows8(const double* tile, int H, int v, __m512d rows[8]) {
  // permutex2var indices: 128-bit lanes 0 and 2 (rows i, i + 4) or 1 and 3 of two vectors.
  const __m512i even_lanes = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i odd_lanes = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  __m512d col[8];
  for (int j = 0; j < 8; ++j) col[j] = _mm512_loadu_pd(tile + static_cast<std::size_t>(j) * H + v);
  __m512d t[8], q[8];
  for (int j = 0; j < 4; ++j) {
    t[2 * j] = _mm512_unpacklo_pd(col[2 * j], col[2 * j + 1]);      // rows 0, 2, 4, 6
    t[2 * j + 1] = _mm512_unpackhi_pd(col[2 * j], col[2 * j + 1]);  // rows 1, 3, 5, 7
  }
  for (int g = 0; g < 2; ++g) {  // columns 0-3, 4-7
    const __m512d* tg = t + 4 * g;
    q[4 * g + 0] = _mm512_permutex2var_pd(tg[0], even_lanes, tg[2]);  // rows 0, 4
    q[4 * g + 1] = _mm512_permutex2var_pd(tg[0], odd_lanes, tg[2]);   // rows 2, 6
    q[4 * g + 2] = _mm512_permutex2var_pd(tg[1], even_lanes, tg[3]);  // rows 1, 5
    q[4 * g + 3] = _mm512_permutex2var_pd(tg[1], odd_lanes, tg[3]);   // rows 3, 7
  }
  const int row_of[4] = {0, 2, 1, 3};
  for (int k = 0; k < 4; ++k) {
    rows[row_of[k]] = _mm512_shuffle_f64x2(q[k], q[4 + k], 0x44);
    rows[row_of[k] + 4] = _mm512_shuffle_f64x2(q[k], q[4 + k], 0xEE);
  }
}

// Eight depths [m] → millimetres with the noise and dropouts of their eight 32-bit draws (noisy),
// or rounded only; the same operations per lane as the SSE2 and scalar row passes.
SWARMCARE_TARGET_AVX512 inline __m256i MillimetresX8(__m512d z, bool noisy, __m256i draw,
                                                     std::uint32_t drop_threshold, double sigma_coeff,
                                                     const float* gauss) {
  const __m512d to_mm = _mm512_set1_pd(1000.0), half = _mm512_set1_pd(0.5), max_mm = _mm512_set1_pd(65535.0);
  if (!noisy) return _mm512_cvttpd_epi32(_mm512_min_pd(_mm512_add_pd(_mm512_mul_pd(z, to_mm), half), max_mm));
  const __m512d g = _mm512_cvtps_pd(_mm256_i32gather_ps(gauss, _mm256_srli_epi32(draw, 20), 4));
  const __mmask8 kept =
      _mm256_cmpge_epu32_mask(_mm256_and_si256(draw, _mm256_set1_epi32(0xFFFFF)),
                              _mm256_set1_epi32(static_cast<int>(drop_threshold))) &
      _mm512_cmp_pd_mask(z, _mm512_setzero_pd(), _CMP_GT_OS);
  const __m512d sigma = _mm512_set1_pd(sigma_coeff);
  const __m512d noisy_z = _mm512_max_pd(
      _mm512_add_pd(z, _mm512_mul_pd(_mm512_mul_pd(_mm512_mul_pd(sigma, z), z), g)), _mm512_set1_pd(0.001));
  return _mm512_cvttpd_epi32(_mm512_maskz_min_pd(kept, _mm512_add_pd(_mm512_mul_pd(noisy_z, to_mm), half), max_mm));
}

// The row pass of WriteTileRowsAvx2 for rows [0, rows8), rows8 a multiple of 8: an 8×8 transpose
// per block, then one row of the tile (8 pixels) per vector; the hashes use the native 64-bit
// multiply.
SWARMCARE_TARGET_AVX512 void WriteTileRowsAvx512(const double* tile, int H, int rows8, int W,
                                                 int u0, bool noisy, std::uint64_t key,
                                                 std::uint32_t drop_threshold, double sigma_coeff,
                                                 const float* gauss, const int* image_row_of,
                                                 std::uint16_t* data) {
  static_assert(kTileColumns == 8, "the AVX-512 row pass handles 8-column tiles");
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  const __m256i pair_offsets = _mm256_set_epi64x(static_cast<long long>(6 * kGolden),
                                                 static_cast<long long>(4 * kGolden),
                                                 static_cast<long long>(2 * kGolden), 0);
  const __m256i mix1 = _mm256_set1_epi64x(static_cast<long long>(0xBF58476D1CE4E5B9ULL));
  const __m256i mix2 = _mm256_set1_epi64x(static_cast<long long>(0x94D049BB133111EBULL));
  for (int v = 0; v < rows8; v += 8) {
    __m512d rows[8];
    TransposeTileRows8(tile, H, v, rows);
    for (int r = 0; r < 8; ++r) {
      const int image_row = image_row_of[v + r];
      std::uint16_t* out = data + static_cast<std::size_t>(image_row) * W + u0;
      __m256i bits = _mm256_setzero_si256();
      if (noisy) {
        // Lane j hashes the pair (u0 + 2j, u0 + 2j + 1); as eight 32-bit lanes the hashes are the
        // draws of pixels 0..7 in order.
        const std::uint64_t counter0 = static_cast<std::uint64_t>(image_row) * W + u0 + 1;
        bits = _mm256_add_epi64(
            _mm256_set1_epi64x(static_cast<long long>(key + counter0 * kGolden)), pair_offsets);
        bits = _mm256_mullo_epi64(_mm256_xor_si256(bits, _mm256_srli_epi64(bits, 30)), mix1);
        bits = _mm256_mullo_epi64(_mm256_xor_si256(bits, _mm256_srli_epi64(bits, 27)), mix2);
        bits = _mm256_xor_si256(bits, _mm256_srli_epi64(bits, 31));
      }
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out),
                       _mm256_cvtusepi32_epi16(MillimetresX8(rows[r], noisy, bits, drop_threshold, sigma_coeff, gauss)));
    }
  }
}

// The row pass of a tile whose 8 columns are not consecutive (a pixel subset), for rendered rows
// [0, rows8): the transpose of WriteTileRowsAvx512, then per row each pixel hashes its own pair
// (u & ~1) and takes the pair's low 32 bits if u is even, the high ones if odd (the draw a full
// frame gives it), the same arithmetic per lane, and one store per pixel.
SWARMCARE_TARGET_AVX512 void WriteScatteredTileRowsAvx512(const double* tile, int H, int rows8, int W,
                                                          const int* columns, bool noisy,
                                                          std::uint64_t key, std::uint32_t drop_threshold,
                                                          double sigma_coeff, const float* gauss,
                                                          const int* image_row_of, std::uint16_t* data) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  alignas(64) std::uint64_t pair_step[8], half_shift[8];
  for (int k = 0; k < 8; ++k) {
    pair_step[k] = static_cast<std::uint64_t>(columns[k] & ~1) * kGolden;
    half_shift[k] = (columns[k] & 1) ? 32u : 0u;
  }
  const __m512i pair_offsets = _mm512_load_si512(pair_step);
  const __m512i shifts = _mm512_load_si512(half_shift);
  const __m512i mix1 = _mm512_set1_epi64(static_cast<long long>(0xBF58476D1CE4E5B9ULL));
  const __m512i mix2 = _mm512_set1_epi64(static_cast<long long>(0x94D049BB133111EBULL));
  for (int v = 0; v < rows8; v += 8) {
    __m512d rows[8];
    TransposeTileRows8(tile, H, v, rows);
    for (int r = 0; r < 8; ++r) {
      const int image_row = image_row_of[v + r];
      std::uint16_t* out = data + static_cast<std::size_t>(image_row) * W;
      __m256i draw = _mm256_setzero_si256();
      if (noisy) {
        const std::uint64_t row_base = key + (static_cast<std::uint64_t>(image_row) * W + 1) * kGolden;
        __m512i bits = _mm512_add_epi64(_mm512_set1_epi64(static_cast<long long>(row_base)), pair_offsets);
        bits = _mm512_mullo_epi64(_mm512_xor_si512(bits, _mm512_srli_epi64(bits, 30)), mix1);
        bits = _mm512_mullo_epi64(_mm512_xor_si512(bits, _mm512_srli_epi64(bits, 27)), mix2);
        bits = _mm512_xor_si512(bits, _mm512_srli_epi64(bits, 31));
        draw = _mm512_cvtepi64_epi32(_mm512_srlv_epi64(bits, shifts));
      }
      alignas(32) std::int32_t value[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(value),
                         MillimetresX8(rows[r], noisy, draw, drop_threshold, sigma_coeff, gauss));
      for (int k = 0; k < 8; ++k) out[columns[k]] = static_cast<std::uint16_t>(value[k]);
    }
  }
}
#pragma GCC diagnostic pop
#endif  // SWARMCARE_WORLD_AVX2

void PrepareFrame(const KinectModel& model, const CameraIntrinsics& intr, DepthFrame* out,
                  double stamp_s) {
  out->width = model.width;
  out->height = model.height;
  out->intrinsics = intr;
  out->metres_per_unit = 0.001;
  out->stamp_s = stamp_s;
  out->data.resize(static_cast<std::size_t>(model.width) * static_cast<std::size_t>(model.height));
}

// The row pass of a tile of n rendered columns that are not consecutive image columns (a pixel
// subset): per pixel the arithmetic of the contiguous row passes, its noise drawn from its own
// pair's hash (u & ~1; low half for even u, high for odd), as a full frame draws it.
void WriteScatteredTile(const double* tile, int R, int n, int W, const int* columns, bool noisy,
                        std::uint64_t key, std::uint32_t drop_threshold, double sigma_coeff,
                        const float* gauss, const int* image_row_of, bool widest, std::uint16_t* data) {
  int k_first = 0;
#if defined(SWARMCARE_WORLD_AVX2)
  if (widest && n == kTileColumns) {
    k_first = R - R % 8;
    WriteScatteredTileRowsAvx512(tile, R, k_first, W, columns, noisy, key, drop_threshold, sigma_coeff, gauss,
                                 image_row_of, data);
  }
#else
  (void)widest;
#endif
  for (int k_row = k_first; k_row < R; ++k_row) {
    const int v = image_row_of[k_row];
    std::uint16_t* row = data + static_cast<std::size_t>(v) * W;
    for (int k = 0; k < n; ++k) {
      const int u = columns[k];
      const double z = tile[static_cast<std::size_t>(k) * R + k_row];
      if (!noisy) {
        row[u] = ToMillimetres(z);
        continue;
      }
      const std::uint64_t pair_counter = static_cast<std::uint64_t>(v) * W + static_cast<std::uint64_t>(u & ~1) + 1;
      const std::uint64_t bits = SplitMix64(key + pair_counter * 0x9E3779B97F4A7C15ULL);
      const auto random = static_cast<std::uint32_t>((u & 1) ? bits >> 32 : bits);
      row[u] = (!(z > 0.0) || (random & 0xFFFFFu) < drop_threshold)
                   ? std::uint16_t{0}
                   : ToMillimetres(std::max(z + sigma_coeff * z * z * gauss[random >> 20], 0.001));
    }
  }
}

}  // namespace

KinectModel KinectQvgaModel() {
  KinectModel m;
  m.width = 320;
  m.height = 240;
  return m;
}

void ValidateKinectModel(const KinectModel& m) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("swarmcare::world::KinectModel: " + what);
  };
  if (m.width <= 0 || m.height <= 0 || m.width > 8192 || m.height > 8192)
    fail("width/height must be in 1..8192");
  if (!(m.hfov_rad > 0.0 && m.hfov_rad < kPi)) fail("hfov_rad must be in (0, π)");
  if (!(m.vfov_rad > 0.0 && m.vfov_rad < kPi)) fail("vfov_rad must be in (0, π)");
  if (!(m.min_range_m > 0.0 && m.min_range_m < m.max_range_m && m.max_range_m < 65.535))
    fail("ranges must satisfy 0 < min_range_m < max_range_m < 65.535");
  if (!(m.noise_at_1m_m >= 0.0 && std::isfinite(m.noise_at_1m_m))) fail("noise_at_1m_m must be ≥ 0");
  if (!(m.speckle_dropout_probability >= 0.0 && m.speckle_dropout_probability <= 1.0))
    fail("speckle_dropout_probability must be in [0, 1]");
}

CameraIntrinsics KinectIntrinsics(const KinectModel& model) {
  CameraIntrinsics k;
  k.fx_px = 0.5 * model.width / std::tan(0.5 * model.hfov_rad);
  k.fy_px = 0.5 * model.height / std::tan(0.5 * model.vfov_rad);
  k.cx_px = 0.5 * (model.width - 1);
  k.cy_px = 0.5 * (model.height - 1);
  return k;
}

DepthRenderer::DepthRenderer(const KinectModel& model, std::uint64_t seed)
    : model_(model), rng_(seed) {
  ValidateKinectModel(model_);
  intrinsics_ = KinectIntrinsics(model_);
  GaussianTable();  // build the shared constant table up front, not inside the first frame
  set_kernels(Kernels::kAvx512);
}

void DepthRenderer::set_kernels(Kernels requested) { kernels_ = AvailableKernels(requested); }

void DepthRenderer::set_pixel_subset(std::optional<PixelSubset> subset) {
  if (subset) {
    auto check = [](const std::vector<int>& v, int size, const char* what, bool may_be_empty = false) {
      if (v.empty() && !may_be_empty)
        throw std::invalid_argument(std::string("DepthRenderer::set_pixel_subset: no ") + what);
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (v[i] < 0 || v[i] >= size || (i > 0 && v[i] <= v[i - 1]))
          throw std::invalid_argument(std::string("DepthRenderer::set_pixel_subset: ") + what +
                                      " must be increasing and inside the image (0 to " +
                                      std::to_string(size - 1) + "); entry " + std::to_string(i) + " is " +
                                      std::to_string(v[i]));
      }
    };
    check(subset->rows, model_.height, "rows");
    check(subset->columns, model_.width, "columns");
    check(subset->thin_rows, model_.height, "thin_rows", true);
    check(subset->thin_columns, model_.width, "thin_columns", true);
    if (subset->thin_rows.empty() != subset->thin_columns.empty())
      throw std::invalid_argument("DepthRenderer::set_pixel_subset: thin_rows and thin_columns must be both empty or both given");
  }
  subset_ = std::move(subset);
}

void DepthRenderer::Render(const Scene& scene, const Pose2D& robot_pose, const CameraMount& mount,
                           double stamp_s, DepthFrame* out) {
  RenderInternal(scene, robot_pose, mount, stamp_s, true, out);
}

void DepthRenderer::RenderNoiseless(const Scene& scene, const Pose2D& robot_pose,
                                    const CameraMount& mount, double stamp_s, DepthFrame* out) {
  RenderInternal(scene, robot_pose, mount, stamp_s, false, out);
}

void DepthRenderer::RenderInternal(const Scene& scene, const Pose2D& robot_pose,
                                   const CameraMount& mount, double stamp_s, bool noisy,
                                   DepthFrame* out) {
  const int W = model_.width, H = model_.height;
  if (!(std::isfinite(robot_pose.x_m) && std::isfinite(robot_pose.y_m) &&
        std::isfinite(robot_pose.heading_rad) && std::isfinite(mount.x_m) &&
        std::isfinite(mount.y_m) && std::isfinite(mount.z_m) && std::isfinite(mount.yaw_rad) &&
        std::isfinite(mount.pitch_down_rad))) {
    throw std::invalid_argument("swarmcare::world::DepthRenderer: non-finite robot pose or mount");
  }
  const bool all_zero = out->data.empty();  // PrepareFrame's resize then zero-fills it
  PrepareFrame(model_, intrinsics_, out, stamp_s);
  const Camera cam = MakeCamera(robot_pose, mount);
  const double h = cam.origin.z;
  const double cp = cam.cos_pitch, sp = cam.sin_pitch;
  const double fx = intrinsics_.fx_px, fy = intrinsics_.fy_px;
  const double cx = intrinsics_.cx_px, cy = intrinsics_.cy_px;

  FrameGeometry geo;
  geo.cx = cx;
  geo.fx = fx;
  geo.width = W;
  geo.height = H;
  // The frame's geometry (culling bounds) is the whole image's whatever is rendered.
  auto row_df_of = [&](int v) { return cp - ((v - cy) / fy) * sp; };
  const double df_top = row_df_of(0), df_bottom = row_df_of(H - 1);
  geo.df_min = std::min(df_top, df_bottom);
  geo.df_max = std::max(df_top, df_bottom);
  geo.azimuth_culling = geo.df_min > 1e-6;
  const double xn_extreme = std::max(std::abs((0 - cx) / fx), std::abs((W - 1 - cx) / fx));
  // Horizontal distance of a point at depth ≤ max range: t·|D_h| ≤ max_range·max|D_h|.
  const double dh_max = std::hypot(std::max(std::abs(df_top), std::abs(df_bottom)), xn_extreme);
  geo.max_horizontal_reach_m = model_.max_range_m * dh_max + 1e-9;

  faces_.clear();
  cylinders_.clear();
  for (const Primitive& p : scene.primitives()) AddPrimitive(p, cam, geo, &faces_, &cylinders_);

  const double inv_min_range = 1.0 / model_.min_range_m;
  const double inv_max_range = 1.0 / model_.max_range_m;
  const std::array<float, 4096>& gauss = GaussianTable();
  const std::uint64_t key = noisy ? rng_() : 0;
  const double p_drop = model_.speckle_dropout_probability;
  // Dropout if 20 random bits fall below p·2²⁰ (resolution 10⁻⁶; p = 1 drops every pixel).
  const std::uint32_t drop_threshold = static_cast<std::uint32_t>(p_drop * 1048576.0 + 0.5);
  const double sigma_coeff = model_.noise_at_1m_m;  // σ = coeff·z² (z in metres)
  std::uint16_t* data = out->data.data();
  // Pixels outside the subset are not written below: they read 0.
  if (subset_ && !all_zero) std::fill(out->data.begin(), out->data.end(), std::uint16_t{0});
  const bool wide = kernels_ != Kernels::kBaseline;
  const bool widest = kernels_ == Kernels::kAvx512;
  (void)wide;
  (void)widest;

  const float* gauss_table = gauss.data();
  auto render_block = [&] {
    // The block's rows and, per image row, the first of them at or after it: a span of image rows
    // [v_lo, v_hi] is the block's rows [first(v_lo), first(v_hi + 1) − 1]. Everything per row below
    // is indexed by the block's row.
    const int R = static_cast<int>(rendered_rows_.size());
    first_rendered_at_or_after_.resize(static_cast<std::size_t>(H) + 1);
    for (int v = 0, k = 0; v <= H; ++v) {
      while (k < R && rendered_rows_[k] < v) ++k;
      first_rendered_at_or_after_[v] = k;
    }
    const int* first_at = first_rendered_at_or_after_.data();

    // Per-row quantities: the ray's component along the horizontal heading (Df), its vertical
    // component (Dz), and the floor's inverse depth.
    row_yn_.resize(R);
    row_df_.resize(R);
    row_dz_.resize(R);
    row_floor_inv_depth_.resize(R);
    column_inv_depth_.resize(R);
    for (int k = 0; k < R; ++k) {
      const int v = rendered_rows_[k];
      const double yn = (v - cy) / fy;
      row_yn_[k] = yn;
      row_df_[k] = cp - yn * sp;
      row_dz_[k] = -sp - yn * cp;
      row_floor_inv_depth_[k] = (h > 0.0 && row_dz_[k] < 0.0) ? -row_dz_[k] / h : 0.0;
    }
    double* buf = column_inv_depth_.data();
    const double* row_yn = row_yn_.data();
    const double* row_df = row_df_.data();
    const double* row_dz = row_dz_.data();
    const double* row_floor = row_floor_inv_depth_.data();
    const int* image_row_of = rendered_rows_.data();
    // Tiles of kTileColumns of the block's columns (consecutive image columns without a subset).
    tile_depth_.resize(static_cast<std::size_t>(kTileColumns) * R);
    double* tile = tile_depth_.data();

    // The floor's depth per row (range-gated): a column's rows that no primitive can reach keep it,
    // so only the rows a primitive may cover need the division. Bit-identical to dividing them.
    row_floor_depth_.resize(R);
    DepthFromInverse(row_floor, R, inv_min_range, inv_max_range, row_floor_depth_.data());
    const double* row_floor_depth = row_floor_depth_.data();

    const int rendered_column_count = static_cast<int>(rendered_columns_.size());
    const int* rendered_columns = rendered_columns_.data();
    for (int j = 0; j < rendered_column_count; ++j) {
      const int u = rendered_columns[j];
      const int slot = j % kTileColumns;
      double* column_depth = tile + static_cast<std::size_t>(slot) * R;
      {
        const double xn = (u - cx) / fx;
        // First the row span of every face and cylinder in this column, then the floor only over the
        // rows [touched_lo, touched_hi] that some span covers (the rest keeps the floor depth below),
        // then the spans in the same order as before. Spans are found in image rows and used in
        // rendered rows.
        int touched_lo = R, touched_hi = -1;
        column_spans_.clear();
        auto add_span = [&](int index, int v_lo, int v_hi) {
          const int k_lo = first_at[v_lo], k_hi = first_at[v_hi + 1] - 1;
          if (k_lo <= k_hi) column_spans_.push_back({index, k_lo, k_hi});
        };
        for (int i = 0; i < static_cast<int>(faces_.size()); ++i) {
          const FaceRecord& f = faces_[i];
          if (u < f.column_lo || u > f.column_hi) continue;
          int v_lo = 0, v_hi = -1;
          RowInterval(f.bounds, f.bound_count, xn, cy, fy, H, &v_lo, &v_hi);
          if (v_lo > v_hi) continue;
          add_span(i, v_lo, v_hi);
        }
        const std::size_t face_span_count = column_spans_.size();
        // |D_h| at the column's extreme rows: the same for every cylinder (glibc's hypot is slow).
        std::optional<std::pair<double, double>> column_dh;
        for (int i = 0; i < static_cast<int>(cylinders_.size()); ++i) {
          const CylinderRecord& c = cylinders_[i];
          if (u < c.column_lo || u > c.column_hi) continue;
          int v_lo = 0, v_hi = H - 1;
          if (c.bound_count > 0) {
            RowInterval(c.bounds, c.bound_count, xn, cy, fy, H, &v_lo, &v_hi);
            if (c.slope_bounded) {
              // Dz(yn) = −sin θ − yn·cos θ must lie in [slope_lo, slope_hi]·|D_h|, and |D_h| lies in
              // [dh_lo, dh_hi] along the column; keep the loosest products.
              if (!column_dh) column_dh = {std::hypot(geo.df_min, xn), std::hypot(geo.df_max, xn)};
              const double dh_lo = column_dh->first, dh_hi = column_dh->second;
              const double dz_min = c.slope_lo * (c.slope_lo < 0.0 ? dh_hi : dh_lo);
              const double dz_max = c.slope_hi * (c.slope_hi > 0.0 ? dh_hi : dh_lo);
              // Dz ≥ dz_min ⇔ yn ≤ (−sin θ − dz_min)/cos θ, Dz ≤ dz_max ⇔ yn ≥ (−sin θ − dz_max)/cos θ.
              const double yn_hi = (-sp - dz_min) / cp, yn_lo = (-sp - dz_max) / cp;
              v_hi = std::min(v_hi, static_cast<int>(std::floor(std::min(cy + fy * yn_hi, 1e7))));
              v_lo = std::max(v_lo, static_cast<int>(std::ceil(std::max(cy + fy * yn_lo, -1e7))));
            }
            v_lo = std::max(0, v_lo - 1);
            v_hi = std::min(H - 1, v_hi + 1);
          }
          if (v_lo > v_hi) continue;
          add_span(i, v_lo, v_hi);
        }
        for (const detail::RowSpan& span : column_spans_) {
          touched_lo = std::min(touched_lo, span.v_lo);
          touched_hi = std::max(touched_hi, span.v_hi);
        }
        if (touched_lo <= touched_hi) {
          std::copy(row_floor + touched_lo, row_floor + touched_hi + 1, buf + touched_lo);
        }
        for (std::size_t k = 0; k < face_span_count; ++k) {
          const detail::RowSpan& span = column_spans_[k];
          const FaceRecord& f = faces_[span.index];
  #if defined(SWARMCARE_WORLD_AVX2)
          if (wide) {
            FillFaceRowsAvx2(f.alpha0 + f.alpha1 * xn, f.beta, row_yn, span.v_lo, span.v_hi, buf);
            continue;
          }
  #endif
          FillFaceRows(f.alpha0 + f.alpha1 * xn, f.beta, row_yn, span.v_lo, span.v_hi, buf);
        }
        for (std::size_t k = face_span_count; k < column_spans_.size(); ++k) {
          const detail::RowSpan& span = column_spans_[k];
          const CylinderRecord& c = cylinders_[span.index];
  #if defined(SWARMCARE_WORLD_AVX2)
          if (widest) {
            FillCylinderRowsAvx512(c, xn, row_df, row_dz, span.v_lo, span.v_hi, buf);
            continue;
          }
          if (wide) {
            FillCylinderRowsAvx2(c, xn, row_df, row_dz, span.v_lo, span.v_hi, buf);
            continue;
          }
  #endif
          FillCylinderRows(c, xn, row_df, row_dz, span.v_lo, span.v_hi, buf);
        }

        // Inverse depth → depth (0 outside the range gate) into this column's slot of the tile.
        if (touched_lo > touched_hi) {
          std::copy(row_floor_depth, row_floor_depth + R, column_depth);
        } else {
          std::copy(row_floor_depth, row_floor_depth + touched_lo, column_depth);
          const int count = touched_hi - touched_lo + 1;
  #if defined(SWARMCARE_WORLD_AVX2)
          if (wide) {
            DepthFromInverseAvx2(buf + touched_lo, count, inv_min_range, inv_max_range,
                                 column_depth + touched_lo);
          } else
  #endif
          {
            DepthFromInverse(buf + touched_lo, count, inv_min_range, inv_max_range,
                             column_depth + touched_lo);
          }
          std::copy(row_floor_depth + touched_hi + 1, row_floor_depth + R, column_depth + touched_hi + 1);
        }
      }
      if (slot == kTileColumns - 1 || j == rendered_column_count - 1) {
        const int n = slot + 1;
        const int* tile_columns = rendered_columns + (j - slot);
        const int u0 = tile_columns[0];
        // The tile's columns are image columns u0 .. u0 + n − 1 from an even u0 (always without a
        // subset): row by row with contiguous stores, each hash serving a pixel pair. Otherwise
        // pixel by pixel, each hashing its own pair.
        if (u - u0 != slot || u0 % 2 != 0) {
          WriteScatteredTile(tile, R, n, W, tile_columns, noisy, key, drop_threshold, sigma_coeff, gauss_table,
                             image_row_of, widest, data);
          continue;
        }
        // Write the tile's columns row by row (contiguous stores), with noise and dropouts.
        int k_first = 0;  // rendered rows below it are done by the AVX2 row pass
  #if defined(SWARMCARE_WORLD_AVX2)
        if (widest && n == kTileColumns) {
          k_first = R - R % 8;
          WriteTileRowsAvx512(tile, R, k_first, W, u0, noisy, key, drop_threshold, sigma_coeff,
                              gauss_table, image_row_of, data);
        } else if (wide && n == kTileColumns) {
          k_first = R - R % 4;
          WriteTileRowsAvx2(tile, R, k_first, W, u0, noisy, key, drop_threshold, sigma_coeff,
                            gauss_table, image_row_of, data);
        }
  #endif
        for (int k_row = k_first; k_row < R; ++k_row) {
          const int v = image_row_of[k_row];
          std::uint16_t* row = data + static_cast<std::size_t>(v) * W + u0;
          const double* z_of = tile + k_row;
          if (!noisy) {
            for (int k = 0; k < n; ++k) row[k] = ToMillimetres(z_of[k * R]);
            continue;
          }
          // One 64-bit hash per pixel pair (u even, u + 1) of row v, counter v·W + u + 1; each pixel
          // takes 32 bits: 12 pick the Gaussian quantile, 20 decide the dropout. The noise depends on
          // the pixel only, not on the traversal order.
          const std::uint64_t counter0 = static_cast<std::uint64_t>(v) * W + u0 + 1;
          auto noisy_value = [&](double z, std::uint32_t random) -> std::uint16_t {
            if (!(z > 0.0) || (random & 0xFFFFFu) < drop_threshold) return 0;
            return ToMillimetres(std::max(z + sigma_coeff * z * z * gauss[random >> 20], 0.001));
          };
          int k = 0;
  #if defined(__SSE2__)
          // The same arithmetic as noisy_value, for both pixels of a pair at once.
          const __m128d zero = _mm_setzero_pd(), sigma = _mm_set1_pd(sigma_coeff);
          const __m128d floor_m = _mm_set1_pd(0.001), to_mm = _mm_set1_pd(1000.0);
          const __m128d half = _mm_set1_pd(0.5), max_mm = _mm_set1_pd(65535.0);
          for (; k + 1 < n; k += 2) {
            const std::uint64_t bits = SplitMix64(key + (counter0 + k) * 0x9E3779B97F4A7C15ULL);
            const auto r0 = static_cast<std::uint32_t>(bits), r1 = static_cast<std::uint32_t>(bits >> 32);
            const __m128d z = _mm_set_pd(z_of[(k + 1) * R], z_of[k * R]);
            const __m128d g = _mm_set_pd(gauss[r1 >> 20], gauss[r0 >> 20]);
            const __m128i kept = _mm_set_epi64x(-static_cast<long long>((r1 & 0xFFFFFu) >= drop_threshold),
                                                -static_cast<long long>((r0 & 0xFFFFFu) >= drop_threshold));
            const __m128d keep = _mm_and_pd(_mm_cmpgt_pd(z, zero), _mm_castsi128_pd(kept));
            const __m128d noisy_z =
                _mm_max_pd(_mm_add_pd(z, _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(sigma, z), z), g)), floor_m);
            const __m128d mm = _mm_and_pd(keep, _mm_min_pd(_mm_add_pd(_mm_mul_pd(noisy_z, to_mm), half), max_mm));
            const __m128i ints = _mm_cvttpd_epi32(mm);
            row[k] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(ints));
            row[k + 1] = static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_srli_si128(ints, 4)));
          }
  #endif
          for (; k + 1 < n; k += 2) {
            const std::uint64_t bits = SplitMix64(key + (counter0 + k) * 0x9E3779B97F4A7C15ULL);
            row[k] = noisy_value(z_of[k * R], static_cast<std::uint32_t>(bits));
            row[k + 1] = noisy_value(z_of[(k + 1) * R], static_cast<std::uint32_t>(bits >> 32));
          }
          if (k < n) {
            const std::uint64_t bits = SplitMix64(key + (counter0 + k) * 0x9E3779B97F4A7C15ULL);
            row[k] = noisy_value(z_of[k * R], static_cast<std::uint32_t>(bits));
          }
        }
      }
    }
  };

  // One pass per block of rows × columns: the whole image, or the subset's block and its thin
  // block. Each renders exactly its pixels; the arithmetic per pixel does not depend on the block.
  std::vector<int>& pass_rows = rendered_rows_;
  std::vector<int>& pass_columns = rendered_columns_;
  const int pass_count = subset_ ? (subset_->thin_rows.empty() ? 1 : 2) : 1;
  for (int pass = 0; pass < pass_count; ++pass) {
    pass_rows.clear();
    pass_columns.clear();
    if (!subset_) {
      for (int v = 0; v < H; ++v) pass_rows.push_back(v);
      for (int u = 0; u < W; ++u) pass_columns.push_back(u);
    } else if (pass == 0) {
      pass_rows = subset_->rows;
      pass_columns = subset_->columns;
    } else {
      pass_rows = subset_->thin_rows;
      pass_columns = subset_->thin_columns;
    }
    render_block();
  }
}

void RenderPerPixelReference(const Scene& scene, const KinectModel& model, const Pose2D& robot_pose,
                             const CameraMount& mount, double stamp_s, DepthFrame* out) {
  ValidateKinectModel(model);
  const CameraIntrinsics intr = KinectIntrinsics(model);
  PrepareFrame(model, intr, out, stamp_s);
  const Camera cam = MakeCamera(robot_pose, mount);
  const double h = cam.origin.z;
  for (int v = 0; v < model.height; ++v) {
    for (int u = 0; u < model.width; ++u) {
      const double xn = (u - intr.cx_px) / intr.fx_px, yn = (v - intr.cy_px) / intr.fy_px;
      const Vec3 d{cam.axis.x + xn * cam.right.x + yn * cam.down.x,
                   cam.axis.y + xn * cam.right.y + yn * cam.down.y,
                   cam.axis.z + xn * cam.right.z + yn * cam.down.z};
      double best = kNoHit;
      if (h > 0.0 && d.z < 0.0) best = -h / d.z;  // floor
      const Vec2 dh{d.x, d.y};
      for (const Primitive& p : scene.primitives()) {
        if (p.shape == ShapeType::kCircle && Norm(cam.origin_h - p.a) <= p.radius_m) continue;
        double t_in = 0.0, t_out = 0.0;
        if (!RayFootprintInterval(cam.origin_h, dh, p, &t_in, &t_out)) continue;
        double z_lo = -kNoHit, z_hi = kNoHit;  // t-interval where z(t) ∈ [z_min, z_max]
        if (d.z != 0.0) {
          z_lo = (p.z_min_m - h) / d.z;
          z_hi = (p.z_max_m - h) / d.z;
          if (z_lo > z_hi) std::swap(z_lo, z_hi);
        } else if (h < p.z_min_m || h > p.z_max_m) {
          continue;
        }
        const double entry = std::max(t_in, z_lo), exit = std::min(t_out, z_hi);
        if (entry <= exit && entry > 0.0) best = std::min(best, entry);
      }
      const bool valid = best >= model.min_range_m && best <= model.max_range_m;
      out->data[v * model.width + u] = valid ? ToMillimetres(best) : 0;
    }
  }
}

}  // namespace swarmcare::world
