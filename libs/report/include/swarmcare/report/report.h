// Reports of runs: a text table, JSON (nlohmann-json; round-trips through RunMetricsFromJson),
// CSV of the time series, trajectory plots as PNG and the Figure-10-style panel of the eight
// setups (OpenCV drawing).
//
// Plot conventions (the paper's Figures 8 and 10): person green, leader red, followers blue (a
// robot's trail takes the colour of its role at each sample), passers-by grey; walls black;
// dining tables light brown with their legs drawn, low tables dark orange-brown and hatched;
// boxes dark grey; starts are hollow circles, ends filled squares; collisions are magenta crosses
// (robot-caused) or orange crosses (a passer-by walked into a stopped robot, other contacts).
// World frame x right, y up; to scale (pixels_per_m), with a 1 m scale bar, a legend and a title.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <filesystem>
#include <iosfwd>
#include <span>
#include <string>
#include <vector>

#include "swarmcare/metrics/batch.h"
#include "swarmcare/metrics/metrics.h"
#include "swarmcare/metrics/recording.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::report {

// The paper's colours, BGR (OpenCV order).
inline const cv::Scalar kPersonColour{0, 170, 0};
inline const cv::Scalar kLeaderColour{0, 0, 230};
inline const cv::Scalar kFollowerColour{230, 0, 0};
inline const cv::Scalar kPasserByColour{140, 140, 140};
inline const cv::Scalar kUnassignedColour{160, 110, 60};
inline const cv::Scalar kDiningTableColour{150, 190, 225};
inline const cv::Scalar kLowTableColour{40, 90, 170};
inline const cv::Scalar kRobotCollisionColour{255, 0, 255};
inline const cv::Scalar kOtherContactColour{0, 140, 255};

// ---- Text and data ------------------------------------------------------------------------------

// One run: a row per robot (following error, clearances, ripple, collisions, modes) and the
// team's line (formation health, criteria, PASS/FAIL with the first failed criterion).
std::string FormatRunTable(const metrics::RunMetrics& run);

// Several runs, one row each (the main job's summary): setup, robot-caused collisions, passer-by
// contacts, min clearance to people (and to the rehabilitee), worst mean and max following error,
// worst ripple, worst protective-stop reaction ("-" without a passer-by event), pass.
std::string FormatSummaryTable(std::span<const metrics::RunMetrics> runs);

// A batch of seeds (metrics::Summarize): rates, percentiles and the worst seeds to replay.
std::string FormatBatchSummary(const std::string& family, const metrics::BatchSummary& summary);
nlohmann::json ToJson(const metrics::BatchSummary& summary);

// Everything in RunMetrics except `series`. Infinite clearances (nothing to measure) are null.
nlohmann::json ToJson(const metrics::RunMetrics& run);
// Inverse of ToJson. Throws nlohmann::json::exception on a missing or mistyped member.
metrics::RunMetrics RunMetricsFromJson(const nlohmann::json& json);

// JSON text for a file or the terminal: indented (indent < 0: one line); bytes that are not UTF-8
// (a path or a name given in another encoding) become U+FFFD instead of failing the write after a
// run (nlohmann's dump throws on them).
std::string JsonText(const nlohmann::json& json, int indent = 2);

// Writes ToJson(run) indented. Throws std::runtime_error if the file cannot be written.
void WriteJson(const std::string& path, const metrics::RunMetrics& run);

// One row per sample: time, person pose, per robot pose/speed/mode/role/following error/
// clearances/lateral deviation/stop cause (by name; "none" outside a Figure-6 stop), per passer-by
// position, formation health. Needs the metrics' series (MetricsOptions::keep_time_series);
// throws std::invalid_argument if it does not match.
void WriteTimeSeriesCsv(std::ostream& out, const metrics::Recording& recording,
                        const metrics::RunMetrics& run);
void WriteTimeSeriesCsv(const std::string& path, const metrics::Recording& recording,
                        const metrics::RunMetrics& run);

// A recording as JSON, lossless (doubles are written with round-trip precision), so a process that
// did not run the simulation (`swarmcare paper`) can plot and re-measure it. Layout:
//   {"info": {name, robot_radius_m, robot_height_m, person_radius_m, passer_by_radius_m: [...],
//             passer_by_inattentive: [...], robot_count, passer_by_count},
//    "samples": [[time_s, person_x_m, person_y_m, person_heading_rad, person_vx_mps, person_vy_mps,
//                 [[passer x_m, y_m, vx_mps, vy_mps], ...],
//                 [[robot x_m, y_m, heading_rad, speed_mps, mode, role, target, has_slot,
//                   slot_x_m, slot_y_m, target_lost, stop_cause], ...]], ...]}
// (mode, role, stop_cause: the enums' numbers; target: kTargetPerson, kNoTarget or a robot index;
// a robot array without stop_cause, as written before it existed, reads as StopCause::kNone).
nlohmann::json ToJson(const metrics::Recording& recording);
// Inverse of ToJson. Throws nlohmann::json::exception on a missing or mistyped member,
// std::invalid_argument on a mode, role or stop-cause number outside its enum.
metrics::Recording RecordingFromJson(const nlohmann::json& json);
// Compact (one line). Throws std::runtime_error if the file cannot be written.
void WriteRecordingJson(const std::string& path, const metrics::Recording& recording);
// Throw std::runtime_error naming the file if it cannot be read or parsed.
metrics::Recording ReadRecordingJson(const std::string& path);
metrics::RunMetrics ReadRunMetricsJson(const std::string& path);

// ---- Plots --------------------------------------------------------------------------------------

struct PlotOptions {
  double pixels_per_m = 80.0;
  int margin_px = 40;
  std::string title;     // default: the recording's name
  bool legend = true;
  double font_scale = 0.5;
};

// The trajectory plot of one run. `run` (optional) supplies the collisions to mark.
// Throws std::invalid_argument on an empty recording or a non-positive scale.
cv::Mat RenderTrajectory(const metrics::Recording& recording, const world::SceneDescription& scene,
                         const metrics::RunMetrics* run, const PlotOptions& options = {});

// Throws std::runtime_error if the PNG cannot be written.
void WritePng(const std::string& path, const cv::Mat& image);
void WriteTrajectoryPng(const std::string& path, const metrics::Recording& recording,
                        const world::SceneDescription& scene, const metrics::RunMetrics* run,
                        const PlotOptions& options = {});

// One panel of the Figure-10 figure.
struct PanelEntry {
  std::string title;  // e.g. "(a) no obstacles"
  const metrics::Recording* recording = nullptr;
  const world::SceneDescription* scene = nullptr;
  const metrics::RunMetrics* run = nullptr;  // optional
};

// The panels in a grid (`columns` wide, row-major, like the paper's Figure 10 for a … h), one
// shared legend and scale bar, and a title. Throws std::invalid_argument without entries or with
// a null recording/scene.
cv::Mat RenderPanel(std::span<const PanelEntry> entries, const std::string& title,
                    int columns = 2, double pixels_per_m = 45.0);
void WritePanelPng(const std::string& path, std::span<const PanelEntry> entries,
                   const std::string& title, int columns = 2, double pixels_per_m = 45.0);

// ---- One run's report files ------------------------------------------------------------------

// What WriteRunReport wrote (file names relative to its folder; empty: not written).
struct RunReportFiles {
  std::string metrics_json;     // WriteJson
  std::string trajectory_png;   // WriteTrajectoryPng, collisions marked
  std::string recording_json;   // WriteRecordingJson (for plots drawn later, e.g. the panel)
  std::string time_series_csv;  // WriteTimeSeriesCsv (only on request)
};

// Writes a run's report into `dir` (created if missing): <prefix>metrics.json,
// <prefix>trajectory.png (titled with the run's name and verdict), <prefix>recording.json and,
// if time_series_csv, <prefix>time_series.csv (needs run.series). Throws std::runtime_error if a
// file cannot be written, std::invalid_argument as the writers do.
RunReportFiles WriteRunReport(const std::filesystem::path& dir, const std::string& prefix,
                              const metrics::Recording& recording, const world::SceneDescription& scene,
                              const metrics::RunMetrics& run, bool time_series_csv);

}  // namespace swarmcare::report
