#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "swarmcare/report/report.h"

namespace swarmcare::report {

namespace {

const cv::Scalar kWhite{255, 255, 255};
const cv::Scalar kBlack{0, 0, 0};
const cv::Scalar kWallColour{20, 20, 20};
const cv::Scalar kTableEdgeColour{30, 60, 110};
const cv::Scalar kHatchColour{15, 35, 80};
const cv::Scalar kBoxColour{90, 90, 90};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

// World → pixel mapping of one plot area.
struct Frame {
  Vec2 min_m, max_m;
  double pixels_per_m = 80.0;
  int left_px = 0, top_px = 0;
  cv::Point Px(Vec2 p) const {
    return {left_px + static_cast<int>(std::lround((p.x - min_m.x) * pixels_per_m)),
            top_px + static_cast<int>(std::lround((max_m.y - p.y) * pixels_per_m))};
  }
  // The 1e-9 keeps a rounding error from adding a pixel column (10.6 m at 80 px/m is 848 px).
  int WidthPx() const { return static_cast<int>(std::ceil((max_m.x - min_m.x) * pixels_per_m - 1e-9)); }
  int HeightPx() const { return static_cast<int>(std::ceil((max_m.y - min_m.y) * pixels_per_m - 1e-9)); }
};

void Extend(Vec2 p, Vec2* lo, Vec2* hi) {
  lo->x = std::min(lo->x, p.x);
  lo->y = std::min(lo->y, p.y);
  hi->x = std::max(hi->x, p.x);
  hi->y = std::max(hi->y, p.y);
}

// The walls' bounding box, grown to hold every trajectory (a body that left the room still shows).
void Bounds(const metrics::Recording& recording, const world::SceneDescription& scene, Vec2* lo, Vec2* hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  *lo = {kInf, kInf};
  *hi = {-kInf, -kInf};
  for (const world::WallSpec& w : scene.walls) {
    Extend(w.a_m, lo, hi);
    Extend(w.b_m, lo, hi);
  }
  for (const metrics::Sample& s : recording.samples) {
    Extend({s.person.x_m, s.person.y_m}, lo, hi);
    for (const metrics::RobotSample& r : s.robots) Extend({r.pose.x_m, r.pose.y_m}, lo, hi);
    for (const metrics::PasserBySample& p : s.passers_by) Extend(p.position_m, lo, hi);
  }
  const double pad = 0.3;
  *lo = *lo - Vec2{pad, pad};
  *hi = *hi + Vec2{pad, pad};
}

std::vector<cv::Point> RectanglePx(const Frame& f, Vec2 centre, double length_m, double width_m, double yaw_rad) {
  const Vec2 ax{std::cos(yaw_rad), std::sin(yaw_rad)}, ay{-ax.y, ax.x};
  const double hl = 0.5 * length_m, hw = 0.5 * width_m;
  return {f.Px(centre + hl * ax + hw * ay), f.Px(centre - hl * ax + hw * ay), f.Px(centre - hl * ax - hw * ay),
          f.Px(centre + hl * ax - hw * ay)};
}

void FillHatched(cv::Mat* image, const std::vector<cv::Point>& polygon, const cv::Scalar& fill,
                 const cv::Scalar& hatch, int spacing_px) {
  cv::fillConvexPoly(*image, polygon, fill, cv::LINE_8);
  cv::Mat mask = cv::Mat::zeros(image->size(), CV_8U);
  cv::fillConvexPoly(mask, polygon, cv::Scalar(255), cv::LINE_8);
  cv::Mat lines = image->clone();
  const cv::Rect box = cv::boundingRect(polygon);
  for (int d = -box.height; d < box.width; d += spacing_px)
    cv::line(lines, {box.x + d, box.y + box.height}, {box.x + d + box.height, box.y}, hatch, 1, cv::LINE_8);
  lines.copyTo(*image, mask);
}

void DrawDiningTable(cv::Mat* image, const Frame& f, const world::TableSpec& t) {
  const auto top = RectanglePx(f, t.centre_m, t.length_m, t.width_m, t.yaw_rad);
  cv::fillConvexPoly(*image, top, kDiningTableColour, cv::LINE_8);
  cv::polylines(*image, top, true, kTableEdgeColour, 1, cv::LINE_8);
  const Vec2 ax{std::cos(t.yaw_rad), std::sin(t.yaw_rad)}, ay{-ax.y, ax.x};
  const double lx = 0.5 * t.length_m - t.leg_inset_m - 0.5 * t.leg_size_m;
  const double ly = 0.5 * t.width_m - t.leg_inset_m - 0.5 * t.leg_size_m;
  for (double sx : {-1.0, 1.0})
    for (double sy : {-1.0, 1.0})
      cv::fillConvexPoly(*image, RectanglePx(f, t.centre_m + sx * lx * ax + sy * ly * ay,
                                             std::max(t.leg_size_m, 2.0 / f.pixels_per_m),
                                             std::max(t.leg_size_m, 2.0 / f.pixels_per_m), t.yaw_rad),
                         kTableEdgeColour, cv::LINE_8);
}

void DrawScene(cv::Mat* image, const Frame& f, const world::SceneDescription& scene) {
  for (const world::TableSpec& t : scene.tables) {
    if (t.solid) {
      const auto poly = RectanglePx(f, t.centre_m, t.length_m, t.width_m, t.yaw_rad);
      FillHatched(image, poly, kLowTableColour, kHatchColour, 6);
      cv::polylines(*image, poly, true, kHatchColour, 1, cv::LINE_8);
    } else {
      DrawDiningTable(image, f, t);
    }
  }
  for (const world::BoxSpec& b : scene.boxes)
    cv::fillConvexPoly(*image, RectanglePx(f, b.centre_m, b.length_m, b.width_m, b.yaw_rad), kBoxColour, cv::LINE_8);
  const int wall_px = std::max(2, static_cast<int>(std::lround(0.06 * f.pixels_per_m)));
  for (const world::WallSpec& w : scene.walls) cv::line(*image, f.Px(w.a_m), f.Px(w.b_m), kWallColour, wall_px, cv::LINE_8);
}

cv::Scalar RoleColour(metrics::RobotRole role) {
  switch (role) {
    case metrics::RobotRole::kLeader: return kLeaderColour;
    case metrics::RobotRole::kFollower: return kFollowerColour;
    default: return kUnassignedColour;
  }
}

void StartMarker(cv::Mat* image, cv::Point p, const cv::Scalar& colour) {
  cv::circle(*image, p, 6, kWhite, cv::FILLED, cv::LINE_8);
  cv::circle(*image, p, 6, colour, 2, cv::LINE_8);
}
void EndMarker(cv::Mat* image, cv::Point p, const cv::Scalar& colour) {
  cv::rectangle(*image, {p.x - 5, p.y - 5}, {p.x + 5, p.y + 5}, colour, cv::FILLED, cv::LINE_8);
}
void Cross(cv::Mat* image, cv::Point p, const cv::Scalar& colour, int size = 8) {
  cv::line(*image, {p.x - size, p.y - size}, {p.x + size, p.y + size}, colour, 3, cv::LINE_8);
  cv::line(*image, {p.x - size, p.y + size}, {p.x + size, p.y - size}, colour, 3, cv::LINE_8);
}

void DrawRun(cv::Mat* image, const Frame& f, const metrics::Recording& rec, const metrics::RunMetrics* run) {
  const auto& samples = rec.samples;
  const int body_px = std::max(2, static_cast<int>(std::lround(0.025 * f.pixels_per_m)));
  // Passers-by first (underneath), then the person, then the robots.
  for (int p = 0; p < rec.info.passer_by_count; ++p) {
    std::vector<cv::Point> line;
    for (const metrics::Sample& s : samples) line.push_back(f.Px(s.passers_by[static_cast<std::size_t>(p)].position_m));
    cv::polylines(*image, line, false, kPasserByColour, 1, cv::LINE_8);
    StartMarker(image, line.front(), kPasserByColour);
    EndMarker(image, line.back(), kPasserByColour);
  }
  std::vector<cv::Point> person;
  for (const metrics::Sample& s : samples) person.push_back(f.Px({s.person.x_m, s.person.y_m}));
  cv::polylines(*image, person, false, kPersonColour, body_px, cv::LINE_8);
  for (int r = 0; r < rec.info.robot_count; ++r) {
    const std::size_t ri = static_cast<std::size_t>(r);
    for (std::size_t k = 1; k < samples.size(); ++k) {
      const Pose2D& a = samples[k - 1].robots[ri].pose;
      const Pose2D& b = samples[k].robots[ri].pose;
      cv::line(*image, f.Px({a.x_m, a.y_m}), f.Px({b.x_m, b.y_m}), RoleColour(samples[k].robots[ri].role), body_px,
               cv::LINE_8);
    }
  }
  StartMarker(image, person.front(), kPersonColour);
  EndMarker(image, person.back(), kPersonColour);
  const int person_radius_px = static_cast<int>(std::lround(rec.info.person_radius_m * f.pixels_per_m));
  cv::circle(*image, person.back(), person_radius_px, kPersonColour, 1, cv::LINE_8);
  for (int r = 0; r < rec.info.robot_count; ++r) {
    const std::size_t ri = static_cast<std::size_t>(r);
    const metrics::RobotSample& first = samples.front().robots[ri];
    const metrics::RobotSample& last = samples.back().robots[ri];
    StartMarker(image, f.Px({first.pose.x_m, first.pose.y_m}), RoleColour(first.role));
    const cv::Point end = f.Px({last.pose.x_m, last.pose.y_m});
    EndMarker(image, end, RoleColour(last.role));
    cv::circle(*image, end, static_cast<int>(std::lround(rec.info.robot_radius_m * f.pixels_per_m)),
               RoleColour(last.role), 1, cv::LINE_8);
  }
  if (run == nullptr) return;
  for (const metrics::CollisionEvent& e : run->collisions) {
    if (e.robot < 0 || e.robot >= rec.info.robot_count) continue;
    auto it = std::lower_bound(samples.begin(), samples.end(), e.start_time_s,
                               [](const metrics::Sample& s, double t) { return s.time_s < t; });
    if (it == samples.end()) it = samples.end() - 1;
    const Pose2D& pose = it->robots[static_cast<std::size_t>(e.robot)].pose;
    Cross(image, f.Px({pose.x_m, pose.y_m}), e.robot_caused() ? kRobotCollisionColour : kOtherContactColour);
  }
}

void ScaleBar(cv::Mat* image, cv::Point origin, double pixels_per_m, double font_scale) {
  const int length = static_cast<int>(std::lround(pixels_per_m));
  cv::line(*image, origin, {origin.x + length, origin.y}, kBlack, 2, cv::LINE_8);
  cv::line(*image, {origin.x, origin.y - 5}, {origin.x, origin.y + 5}, kBlack, 2, cv::LINE_8);
  cv::line(*image, {origin.x + length, origin.y - 5}, {origin.x + length, origin.y + 5}, kBlack, 2, cv::LINE_8);
  cv::putText(*image, "1 m", {origin.x + length + 8, origin.y + 5}, kFont, font_scale, kBlack, 1, cv::LINE_AA);
}

// A strip with the legend entries laid out left to right, wrapping at `width`.
cv::Mat Legend(int width, double font_scale) {
  enum class Swatch { kLine, kDining, kLow, kStart, kEnd, kCross };
  struct Item {
    const char* label;
    Swatch swatch;
    cv::Scalar colour;
  };
  const std::vector<Item> items = {
      {"person", Swatch::kLine, kPersonColour},          {"leader", Swatch::kLine, kLeaderColour},
      {"follower", Swatch::kLine, kFollowerColour},      {"passer-by", Swatch::kLine, kPasserByColour},
      {"dining table (0.75 m)", Swatch::kDining, kDiningTableColour},
      {"low table (0.3 m)", Swatch::kLow, kLowTableColour},
      {"start", Swatch::kStart, kBlack},                 {"end", Swatch::kEnd, kBlack},
      {"collision (robot)", Swatch::kCross, kRobotCollisionColour},
      {"contact (other)", Swatch::kCross, kOtherContactColour}};
  const int row_h = 26, swatch_w = 28, gap = 18;
  std::vector<std::pair<cv::Point, const Item*>> placed;
  int x = 10, y = row_h / 2 + 4;
  for (const Item& item : items) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(item.label, kFont, font_scale, 1, &baseline);
    const int w = swatch_w + 6 + text.width + gap;
    if (x + w > width && x > 10) {
      x = 10;
      y += row_h;
    }
    placed.push_back({{x, y}, &item});
    x += w;
  }
  cv::Mat strip(y + row_h / 2 + 4, width, CV_8UC3, kWhite);
  for (const auto& [p, item] : placed) {
    const cv::Rect box(p.x, p.y - 7, swatch_w, 14);
    switch (item->swatch) {
      case Swatch::kLine: cv::line(strip, {p.x, p.y}, {p.x + swatch_w, p.y}, item->colour, 3, cv::LINE_8); break;
      case Swatch::kDining:
        cv::rectangle(strip, box, item->colour, cv::FILLED);
        cv::rectangle(strip, box, kTableEdgeColour, 1);
        break;
      case Swatch::kLow:
        FillHatched(&strip, {box.tl(), {box.x + box.width, box.y}, box.br(), {box.x, box.y + box.height}},
                    item->colour, kHatchColour, 6);
        break;
      case Swatch::kStart: StartMarker(&strip, {p.x + swatch_w / 2, p.y}, item->colour); break;
      case Swatch::kEnd: EndMarker(&strip, {p.x + swatch_w / 2, p.y}, item->colour); break;
      case Swatch::kCross: Cross(&strip, {p.x + swatch_w / 2, p.y}, item->colour, 6); break;
    }
    cv::putText(strip, item->label, {p.x + swatch_w + 6, p.y + 5}, kFont, font_scale, kBlack, 1, cv::LINE_AA);
  }
  return strip;
}

// One plot area with a title band above it; no legend.
cv::Mat RenderCore(const metrics::Recording& rec, const world::SceneDescription& scene,
                   const metrics::RunMetrics* run, double pixels_per_m, int margin_px, const std::string& title,
                   double font_scale, bool scale_bar) {
  if (rec.samples.empty()) throw std::invalid_argument("report: empty recording");
  if (!(pixels_per_m > 0.0)) throw std::invalid_argument("report: pixels_per_m must be > 0");
  Frame f;
  Bounds(rec, scene, &f.min_m, &f.max_m);
  f.pixels_per_m = pixels_per_m;
  const int title_h = 30;
  const int bottom_h = scale_bar ? 30 : 8;
  f.left_px = margin_px;
  f.top_px = title_h;
  cv::Mat image(title_h + f.HeightPx() + bottom_h, 2 * margin_px + f.WidthPx(), CV_8UC3, kWhite);
  DrawScene(&image, f, scene);
  DrawRun(&image, f, rec, run);
  cv::putText(image, title, {margin_px, 21}, kFont, 1.3 * font_scale, kBlack, 1, cv::LINE_AA);
  if (scale_bar) ScaleBar(&image, {margin_px, image.rows - 14}, pixels_per_m, font_scale);
  return image;
}

}  // namespace

cv::Mat RenderTrajectory(const metrics::Recording& recording, const world::SceneDescription& scene,
                         const metrics::RunMetrics* run, const PlotOptions& options) {
  const std::string title = options.title.empty() ? recording.info.name : options.title;
  cv::Mat plot = RenderCore(recording, scene, run, options.pixels_per_m, options.margin_px, title,
                            options.font_scale, true);
  if (!options.legend) return plot;
  cv::Mat out;
  cv::vconcat(plot, Legend(plot.cols, options.font_scale), out);
  return out;
}

void WritePng(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG");
}

void WriteTrajectoryPng(const std::string& path, const metrics::Recording& recording,
                        const world::SceneDescription& scene, const metrics::RunMetrics* run,
                        const PlotOptions& options) {
  WritePng(path, RenderTrajectory(recording, scene, run, options));
}

cv::Mat RenderPanel(std::span<const PanelEntry> entries, const std::string& title, int columns,
                    double pixels_per_m) {
  if (entries.empty()) throw std::invalid_argument("report: a panel needs at least one entry");
  if (columns < 1) throw std::invalid_argument("report: columns must be ≥ 1");
  std::vector<cv::Mat> tiles;
  int tile_w = 0, tile_h = 0;
  for (const PanelEntry& e : entries) {
    if (e.recording == nullptr || e.scene == nullptr)
      throw std::invalid_argument("report: panel entry '" + e.title + "' lacks a recording or a scene");
    tiles.push_back(RenderCore(*e.recording, *e.scene, e.run, pixels_per_m, 12,
                               e.title.empty() ? e.recording->info.name : e.title, 0.5, false));
    tile_w = std::max(tile_w, tiles.back().cols);
    tile_h = std::max(tile_h, tiles.back().rows);
  }
  const int rows = (static_cast<int>(tiles.size()) + columns - 1) / columns;
  const int header_h = 40, footer_h = 34;
  cv::Mat grid(header_h + rows * tile_h + footer_h, columns * tile_w, CV_8UC3, kWhite);
  for (std::size_t i = 0; i < tiles.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    tiles[i].copyTo(grid(cv::Rect(c * tile_w, header_h + r * tile_h, tiles[i].cols, tiles[i].rows)));
  }
  cv::putText(grid, title, {12, 28}, kFont, 0.8, kBlack, 1, cv::LINE_AA);
  ScaleBar(&grid, {12, grid.rows - 16}, pixels_per_m, 0.5);
  cv::Mat out;
  cv::vconcat(grid, Legend(grid.cols, 0.5), out);
  return out;
}

void WritePanelPng(const std::string& path, std::span<const PanelEntry> entries, const std::string& title,
                   int columns, double pixels_per_m) {
  WritePng(path, RenderPanel(entries, title, columns, pixels_per_m));
}

}  // namespace swarmcare::report
