// Reports: the trajectory PNG is written, to scale, and shows the paper's colours; the Figure-10
// panel of the eight setups; the JSON report round-trips; the CSV has one row per sample; the
// tables name the verdict. Runs are synthetic: the person walks the shipped setup (world models),
// the robots trace the person's trail 1 m and 2 m behind it.
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "swarmcare/metrics/metrics.h"
#include "swarmcare/report/report.h"
#include "swarmcare/scenario/scenario.h"
#include "swarmcare/scenario/simulation_setup.h"

namespace swarmcare::report {
namespace {

struct SyntheticRun {
  scenario::SimulationSetup setup;
  metrics::Recording recording;
  metrics::RunMetrics metrics;
};

// The point at arc length s along a polyline (clamped to its ends).
Vec2 AtArcLength(const std::vector<Vec2>& line, const std::vector<double>& arc, double s) {
  if (s <= arc.front()) return line.front();
  for (std::size_t i = 1; i < line.size(); ++i)
    if (s <= arc[i]) {
      const double u = (s - arc[i - 1]) / std::max(arc[i] - arc[i - 1], 1e-12);
      return line[i - 1] + u * (line[i] - line[i - 1]);
    }
  return line.back();
}

SyntheticRun Synthetic(const std::string& id, double duration_s) {
  SyntheticRun run;
  run.setup = scenario::ToSimulationSetup(scenario::BuiltIn(id));
  const scenario::SimulationSetup& setup = run.setup;
  world::Scene scene(setup.scene);
  scenario::PersonMotion person(setup, scene);
  world::SocialForceModel passers(setup.social_force, setup.social_force_seed);
  for (const world::PedestrianSpec& spec : setup.passers_by) passers.AddPedestrian(&scene, spec);
  run.recording.info = scenario::RecordingInfoOf(setup);
  run.recording.info.name = setup.name;
  // The person's trail, extended 10 m backwards so the robots start on it behind the person.
  const Vec2 heading{std::cos(setup.person.start_heading_rad), std::sin(setup.person.start_heading_rad)};
  std::vector<Vec2> trail{setup.person.start_m - 10.0 * heading, setup.person.start_m};
  std::vector<double> arc{0.0, 10.0};
  const double dt = 0.01;
  const int per_record = 5;
  for (int k = 0; k * dt < duration_s; ++k) {
    if (k % per_record == 0) {
      metrics::Sample s;
      s.time_s = k * dt;
      s.person = person.pose();
      s.person_velocity_mps = person.velocity_mps();
      for (int p = 0; p < passers.size(); ++p)
        s.passers_by.push_back({passers.agent(p).position_m, passers.agent(p).velocity_mps});
      for (int r = 0; r < setup.team_size; ++r) {
        const double along = arc.back() - (r + 1) * setup.spacing_m;
        const Vec2 p = AtArcLength(trail, arc, along);
        const Vec2 ahead = AtArcLength(trail, arc, along + 0.05);
        metrics::RobotSample rs;
        rs.pose = {p.x, p.y, std::atan2(ahead.y - p.y, ahead.x - p.x)};
        rs.speed_mps = Norm(person.velocity_mps());
        rs.mode = metrics::RobotMode::kFollowing;
        rs.role = r == 0 ? metrics::RobotRole::kLeader : metrics::RobotRole::kFollower;
        rs.target = r == 0 ? metrics::kTargetPerson : r - 1;
        rs.has_slot = true;
        rs.slot_m = p;
        s.robots.push_back(rs);
      }
      run.recording.samples.push_back(s);
    }
    person.Step(scene, dt);
    passers.Step(&scene, dt);
    const Vec2 now{person.pose().x_m, person.pose().y_m};
    if (Norm(now - trail.back()) > 1e-6) {
      arc.push_back(arc.back() + Norm(now - trail.back()));
      trail.push_back(now);
    }
  }
  run.metrics = metrics::ComputeMetrics(run.recording, world::Scene(setup.scene), setup.metrics_options);
  metrics::Evaluate(setup.criteria, &run.metrics);
  return run;
}

int CountColour(const cv::Mat& image, const cv::Scalar& bgr) {
  int count = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      if (p[0] == bgr[0] && p[1] == bgr[1] && p[2] == bgr[2]) ++count;
    }
  return count;
}

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("swarmcare_report_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

TEST(Report, TrajectoryPngIsToScaleAndShowsThePapersColours) {
  SyntheticRun run = Synthetic("f", 20.0);
  // Mark one robot-caused collision so the plot has to show it.
  metrics::CollisionEvent hit;
  hit.robot = 0;
  hit.start_time_s = 10.0;
  hit.duration_s = 0.2;
  hit.cause = metrics::CollisionCause::kRobotMovedTowards;
  run.metrics.collisions.push_back(hit);
  PlotOptions options;
  options.pixels_per_m = 80.0;
  const cv::Mat image = RenderTrajectory(run.recording, run.setup.scene, &run.metrics, options);
  // The home is 10 m wide (+0.3 m padding each side): 10.6 · 80 px plus two 40 px margins.
  EXPECT_EQ(image.cols, static_cast<int>(std::ceil(10.6 * 80.0)) + 80);
  EXPECT_GT(image.rows, static_cast<int>(6.6 * 80.0));
  EXPECT_GT(CountColour(image, kPersonColour), 300);
  EXPECT_GT(CountColour(image, kLeaderColour), 300);
  EXPECT_GT(CountColour(image, kFollowerColour), 300);
  EXPECT_GT(CountColour(image, kPasserByColour), 100);
  EXPECT_GT(CountColour(image, kDiningTableColour), 1000);   // two 1.2 × 0.6 tops at 80 px/m
  EXPECT_GT(CountColour(image, kLowTableColour), 300);       // one low table, hatched
  EXPECT_GT(CountColour(image, kRobotCollisionColour), 20);  // the collision cross
  const std::string path = TempPath("f.png");
  WriteTrajectoryPng(path, run.recording, run.setup.scene, &run.metrics, options);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_GT(std::filesystem::file_size(path), 10000u);
  const cv::Mat back = cv::imread(path, cv::IMREAD_COLOR);
  EXPECT_EQ(back.cols, image.cols);
  EXPECT_EQ(CountColour(back, kLeaderColour), CountColour(image, kLeaderColour));  // PNG is lossless
  std::filesystem::remove(path);
  EXPECT_THROW(WritePng("/nonexistent-dir/x.png", image), std::runtime_error);
  EXPECT_THROW(RenderTrajectory(metrics::Recording{}, run.setup.scene, nullptr), std::invalid_argument);
}

TEST(Report, Figure10PanelOfTheEightSetups) {
  std::vector<SyntheticRun> runs;
  for (const std::string& id : scenario::BuiltInIds()) runs.push_back(Synthetic(id, 12.0));
  std::vector<PanelEntry> entries;
  for (std::size_t i = 0; i < runs.size(); ++i)
    entries.push_back({"(" + scenario::BuiltInIds()[i] + ")", &runs[i].recording, &runs[i].setup.scene, &runs[i].metrics});
  const cv::Mat panel = RenderPanel(entries, "Figure 10: setups a-h", 2, 45.0);
  // Two columns of 10.6 m · 45 px + 2·12 px margins.
  EXPECT_EQ(panel.cols, 2 * (static_cast<int>(std::ceil(10.6 * 45.0)) + 24));
  EXPECT_GT(panel.rows, 4 * static_cast<int>(6.6 * 45.0));
  EXPECT_GT(CountColour(panel, kPersonColour), 1000);
  EXPECT_GT(CountColour(panel, kLeaderColour), 500);
  EXPECT_GT(CountColour(panel, kFollowerColour), 500);
  EXPECT_GT(CountColour(panel, kLowTableColour), 200);
  const std::string path = TempPath("panel.png");
  WritePanelPng(path, entries, "Figure 10: setups a-h");
  EXPECT_GT(std::filesystem::file_size(path), 30000u);
  std::filesystem::remove(path);
  EXPECT_THROW(RenderPanel(std::span<const PanelEntry>{}, "empty"), std::invalid_argument);
}

// A name or path in another encoding than UTF-8 is written with U+FFFD in its place: nlohmann's
// dump throws on it, which used to fail a run's summary after the run (found by fuzzing).
TEST(Report, JsonTextReplacesBytesThatAreNotUtf8) {
  const nlohmann::json j{{"name", std::string("caf\xe9 \xff")}, {"ok", true}};
  EXPECT_THROW(static_cast<void>(j.dump()), nlohmann::json::exception);
  const std::string text = JsonText(j);
  EXPECT_NE(text.find("caf\xef\xbf\xbd \xef\xbf\xbd"), std::string::npos) << text;
  EXPECT_EQ(nlohmann::json::parse(text)["ok"], true);
  EXPECT_EQ(JsonText(nlohmann::json{{"a", 1}}, -1), "{\"a\":1}");
}

TEST(Report, JsonRoundTrips) {
  SyntheticRun run = Synthetic("h", 15.0);
  metrics::CollisionEvent contact;
  contact.robot = 1;
  contact.start_time_s = 3.5;
  contact.duration_s = 0.4;
  contact.what = metrics::ContactKind::kPasserBy;
  contact.what_index = 2;
  contact.max_penetration_m = 0.03;
  contact.cause = metrics::CollisionCause::kPasserByWalkedIntoStoppedRobot;
  run.metrics.collisions.push_back(contact);
  run.metrics.protective_stops.push_back({0, 1, 4.0, true, 0.35, 1.2, true});
  run.metrics.person_standstill_s = 7.5;
  run.metrics.person_longest_standstill_s = 4.25;
  run.metrics.person_min_clearance_static_m = -0.12;
  run.metrics.person_inside_static_s = 0.6;
  const nlohmann::json json = ToJson(run.metrics);
  const metrics::RunMetrics back = RunMetricsFromJson(nlohmann::json::parse(json.dump()));
  EXPECT_EQ(ToJson(back), json);
  EXPECT_EQ(back.name, run.metrics.name);
  EXPECT_EQ(back.passed, run.metrics.passed);
  ASSERT_EQ(back.robots.size(), 2u);
  EXPECT_DOUBLE_EQ(back.robots[1].mean_following_error_m, run.metrics.robots[1].mean_following_error_m);
  EXPECT_EQ(back.collisions[0].cause, metrics::CollisionCause::kPasserByWalkedIntoStoppedRobot);
  EXPECT_DOUBLE_EQ(back.protective_stops.back().reaction_time_s, 0.35);
  EXPECT_DOUBLE_EQ(back.person_longest_standstill_s, 4.25);
  EXPECT_DOUBLE_EQ(back.person_min_clearance_static_m, -0.12);
  EXPECT_DOUBLE_EQ(back.person_inside_static_s, 0.6);
  EXPECT_EQ(back.criteria.size(), run.metrics.criteria.size());
  // No passers-by: the clearance to them is +inf, written as null and read back as +inf.
  SyntheticRun alone = Synthetic("a", 5.0);
  const nlohmann::json j = ToJson(alone.metrics);
  EXPECT_TRUE(j["robots"][0]["min_clearance_passers_by_m"].is_null());
  EXPECT_TRUE(std::isinf(RunMetricsFromJson(j).robots[0].min_clearance_passers_by_m));
  // A report written before her clearance to the scene was measured reads as "not measured".
  nlohmann::json older = json;
  older.erase("person_min_clearance_static_m");
  older.erase("person_inside_static_s");
  EXPECT_TRUE(std::isinf(RunMetricsFromJson(older).person_min_clearance_static_m));
  EXPECT_DOUBLE_EQ(RunMetricsFromJson(older).person_inside_static_s, 0.0);
  const std::string path = TempPath("run.json");
  WriteJson(path, run.metrics);
  std::ifstream in(path);
  EXPECT_EQ(ToJson(RunMetricsFromJson(nlohmann::json::parse(in))), json);
  std::filesystem::remove(path);
  nlohmann::json broken = json;
  broken.erase("robots");
  EXPECT_THROW(RunMetricsFromJson(broken), nlohmann::json::exception);
}

// A recording written as JSON reads back bit for bit (so `swarmcare paper` re-measures and plots
// exactly what the simulator recorded), and the run-report folder holds every file, non-trivial.
TEST(Report, RecordingJsonRoundTripsAndRunReportWritesEveryFile) {
  SyntheticRun run = Synthetic("h", 8.0);
  run.recording.samples[3].robots[1].mode = metrics::RobotMode::kStopped;
  run.recording.samples[3].robots[1].stop_cause = metrics::StopCause::kSideBeam;
  run.recording.samples[3].robots[1].has_slot = true;
  run.recording.samples[3].robots[1].slot_m.x += 0.5;  // 0.5 m off its slot while stopped
  run.recording.samples[3].robots[1].target_lost = true;
  run.recording.samples[4].robots[0].has_slot = false;
  const metrics::Recording back = RecordingFromJson(nlohmann::json::parse(ToJson(run.recording).dump()));
  EXPECT_EQ(ToJson(back), ToJson(run.recording));
  ASSERT_EQ(back.samples.size(), run.recording.samples.size());
  EXPECT_EQ(back.info.passer_by_count, 3);
  EXPECT_EQ(back.samples[3].robots[1].mode, metrics::RobotMode::kStopped);
  EXPECT_EQ(back.samples[3].robots[1].stop_cause, metrics::StopCause::kSideBeam);
  EXPECT_TRUE(back.samples[3].robots[1].target_lost);
  EXPECT_FALSE(back.samples[4].robots[0].has_slot);
  EXPECT_EQ(back.samples[7].robots[1].target, 0);
  EXPECT_DOUBLE_EQ(back.samples.back().passers_by[2].position_m.x,
                   run.recording.samples.back().passers_by[2].position_m.x);
  // The same metrics from the copy.
  const metrics::RunMetrics again =
      metrics::ComputeMetrics(back, world::Scene(run.setup.scene), run.setup.metrics_options);
  EXPECT_EQ(ToJson(again), ToJson(metrics::ComputeMetrics(run.recording, world::Scene(run.setup.scene),
                                                          run.setup.metrics_options)));
  // The metrics of the copy keep the stop's cause, and read back from their own JSON.
  const auto& causes = again.robots[1].time_stopped_by_cause_s;
  EXPECT_GT(causes[static_cast<std::size_t>(metrics::StopCause::kSideBeam)], 0.0);
  EXPECT_EQ(RunMetricsFromJson(ToJson(again)).robots[1].time_stopped_by_cause_s, causes);
  // And where its following error accrued.
  const auto& error_parts = again.robots[1].following_error_stopped_by_cause_m;
  EXPECT_GT(error_parts[static_cast<std::size_t>(metrics::StopCause::kSideBeam)], 0.0);
  EXPECT_EQ(RunMetricsFromJson(ToJson(again)).robots[1].following_error_stopped_by_cause_m, error_parts);
  EXPECT_EQ(RunMetricsFromJson(ToJson(again)).robots[1].following_error_by_mode_m,
            again.robots[1].following_error_by_mode_m);
  nlohmann::json bad = ToJson(run.recording);
  bad["samples"][0][7][0][4] = 9;  // no such mode
  EXPECT_THROW(RecordingFromJson(bad), std::invalid_argument);
  nlohmann::json bad_cause = ToJson(run.recording);
  bad_cause["samples"][0][7][0][11] = metrics::kStopCauseCount;  // one past the last cause
  EXPECT_THROW(RecordingFromJson(bad_cause), std::invalid_argument);
  // Written before the stop cause existed: 11 elements per robot, read as no cause; metrics JSON
  // without time_stopped_by_cause_s, read as zeros.
  nlohmann::json old = ToJson(run.recording);
  for (auto& sample : old["samples"])
    for (auto& robot : sample[7]) robot.erase(11);
  EXPECT_EQ(RecordingFromJson(old).samples[3].robots[1].stop_cause, metrics::StopCause::kNone);
  nlohmann::json old_metrics = ToJson(again);
  for (auto& robot : old_metrics["robots"])
    for (const char* key : {"time_stopped_by_cause_s", "following_error_by_mode_m", "following_error_stopped_by_cause_m"})
      robot.erase(key);
  EXPECT_EQ(RunMetricsFromJson(old_metrics).robots[1].time_stopped_by_cause_s[2], 0.0);
  EXPECT_EQ(RunMetricsFromJson(old_metrics).robots[1].following_error_stopped_by_cause_m[2], 0.0);

  const std::filesystem::path dir = TempPath("report-dir");
  const RunReportFiles files = WriteRunReport(dir, "team1-", run.recording, run.setup.scene, run.metrics, true);
  EXPECT_EQ(files.metrics_json, "team1-metrics.json");
  for (const std::string& name : {files.metrics_json, files.recording_json, files.time_series_csv})
    EXPECT_GT(std::filesystem::file_size(dir / name), 1000u) << name;
  EXPECT_GT(std::filesystem::file_size(dir / files.trajectory_png), 10000u);
  EXPECT_EQ(ToJson(ReadRecordingJson((dir / files.recording_json).string())), ToJson(run.recording));
  EXPECT_EQ(ToJson(ReadRunMetricsJson((dir / files.metrics_json).string())), ToJson(run.metrics));
  const cv::Mat png = cv::imread((dir / files.trajectory_png).string(), cv::IMREAD_COLOR);
  EXPECT_GT(CountColour(png, kPersonColour), 100);
  EXPECT_GT(CountColour(png, kLeaderColour), 100);
  EXPECT_GT(CountColour(png, kFollowerColour), 100);
  EXPECT_TRUE(WriteRunReport(dir, "", run.recording, run.setup.scene, run.metrics, false).time_series_csv.empty());
  std::filesystem::remove_all(dir);
  EXPECT_THROW(ReadRecordingJson("/nonexistent/recording.json"), std::runtime_error);
}

TEST(Report, CsvHasOneRowPerSampleAndAColumnPerQuantity) {
  SyntheticRun run = Synthetic("g", 6.0);
  // Robot 1 stopped for a side beam at sample 5; at sample 6 a cause outside a stop is not one.
  run.recording.samples[5].robots[1].mode = metrics::RobotMode::kStopped;
  run.recording.samples[5].robots[1].stop_cause = metrics::StopCause::kSideBeam;
  run.recording.samples[6].robots[1].stop_cause = metrics::StopCause::kKinectSector;
  std::ostringstream out;
  WriteTimeSeriesCsv(out, run.recording, run.metrics);
  std::istringstream in(out.str());
  std::string header, line;
  std::getline(in, header);
  const auto columns = [](const std::string& s) { return std::count(s.begin(), s.end(), ',') + 1; };
  const auto cell = [](const std::string& row, long index) {
    std::istringstream cells(row);
    std::string value;
    for (long i = 0; i <= index; ++i) std::getline(cells, value, ',');
    return value;
  };
  // time + person (3) + 11 per robot + 2 per passer-by + formation.
  EXPECT_EQ(columns(header), 1 + 3 + 11 * 2 + 2 * 2 + 1);
  const long cause_column = 1 + 3 + 11 + 10;  // robot 1's last
  EXPECT_EQ(cell(header, cause_column), "robot1_stop_cause");
  int rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(columns(line), columns(header));
    EXPECT_EQ(cell(line, cause_column), rows == 5 ? "side_beam" : "none") << "row " << rows;
    ++rows;
  }
  EXPECT_EQ(rows, static_cast<int>(run.recording.samples.size()));
  EXPECT_NE(header.find("robot1_following_error_m"), std::string::npos);
  EXPECT_NE(header.find("robot1_lateral_deviation_m,robot1_stop_cause"), std::string::npos) << header;
  metrics::RunMetrics without = run.metrics;
  without.series = {};
  EXPECT_THROW(WriteTimeSeriesCsv(out, run.recording, without), std::invalid_argument);
}

TEST(Report, TablesNameTheVerdict) {
  SyntheticRun run = Synthetic("d", 10.0);
  EXPECT_TRUE(run.metrics.passed) << FormatRunTable(run.metrics);
  const std::string table = FormatRunTable(run.metrics);
  EXPECT_NE(table.find("verdict: PASS"), std::string::npos) << table;
  EXPECT_NE(table.find("max_robot_caused_collisions"), std::string::npos);
  // Where each robot's mean following error accrued, one line per robot.
  metrics::RunMetrics split = run.metrics;
  split.robots[0].mean_following_error_m = 0.5;
  split.robots[0].following_error_by_mode_m = {0.0, 0.1, 0.15, 0.25, 0.0};
  split.robots[0].following_error_stopped_by_cause_m = {0.0, 0.05, 0.2, 0.0, 0.0};
  EXPECT_NE(FormatRunTable(split).find("robot 0 mean following error 0.500 m, accrued while following 0.100 m "
                                       "avoiding 0.150 m stopped 0.250 m (of which rehabilitee 0.050 m side_beam "
                                       "0.200 m)"),
            std::string::npos)
      << FormatRunTable(split);
  split.robots[0].following_error_by_mode_m = {0.0, 0.5, 0.0, 0.0001, 0.0};  // stopped 0.1 mm: prints as 0
  split.robots[0].following_error_stopped_by_cause_m = {0.0, 0.0, 0.0001, 0.0, 0.0};
  EXPECT_NE(FormatRunTable(split).find("robot 0 mean following error 0.500 m, accrued while following 0.500 m\n"),
            std::string::npos)
      << FormatRunTable(split);
  split.robots[0].following_error_by_mode_m = {};  // read from a report written before the split
  split.robots[0].following_error_stopped_by_cause_m = {};
  EXPECT_EQ(FormatRunTable(split).find("robot 0 mean following error"), std::string::npos) << FormatRunTable(split);
  metrics::RunMetrics failed = run.metrics;
  metrics::PassCriteria strict;
  strict.min_clearance_to_person_m = 5.0;
  metrics::Evaluate(strict, &failed);
  EXPECT_NE(FormatRunTable(failed).find("verdict: FAIL (min_clearance_to_person_m)"), std::string::npos);
  const std::vector<metrics::RunMetrics> runs{run.metrics, failed};
  const std::string summary = FormatSummaryTable(runs);
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 2 + 2);  // header, rule, two rows
  EXPECT_NE(summary.find("FAIL (min_clearance_to_person_m)"), std::string::npos);
}

TEST(Report, BatchSummaryTableAndJson) {
  std::vector<metrics::RunMetrics> runs;
  std::vector<std::uint64_t> seeds;
  for (const char* id : {"a", "d"}) {
    runs.push_back(Synthetic(id, 4.0).metrics);
    seeds.push_back(runs.size());
  }
  runs[1].robots[0].robot_caused_collisions = 2;
  // Robot 0 is the worst of each run: 0.2 m all in following, then 0.4 m of which 0.1 m stopped
  // by a side beam.
  const auto following = static_cast<std::size_t>(metrics::RobotMode::kFollowing);
  const auto stopped = static_cast<std::size_t>(metrics::RobotMode::kStopped);
  runs[0].robots[0].mean_following_error_m = 0.2;
  runs[0].robots[0].following_error_by_mode_m[following] = 0.2;
  runs[1].robots[0].mean_following_error_m = 0.4;
  runs[1].robots[0].following_error_by_mode_m[following] = 0.3;
  runs[1].robots[0].following_error_by_mode_m[stopped] = 0.1;
  runs[1].robots[0].following_error_stopped_by_cause_m[static_cast<std::size_t>(metrics::StopCause::kSideBeam)] = 0.1;
  const metrics::BatchSummary summary = metrics::Summarize(seeds, runs);
  const std::string text = FormatBatchSummary("d_family", summary);
  EXPECT_NE(text.find("collision-free (robot-caused) 1/2 = 50.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("seed 2: 2 robot-caused collision(s)"), std::string::npos) << text;
  const nlohmann::json j = ToJson(summary);
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["worst_seeds"][0]["seed"], 2);
  EXPECT_DOUBLE_EQ(j["collision_free_rate"].get<double>(), 0.5);
  EXPECT_NE(text.find("worst robot's mean following error (mean 0.300 m), accrued while following 0.250 m "
                      "stopped 0.050 m (of which side_beam 0.050 m)"),
            std::string::npos)
      << text;
  double parts = 0.0;
  for (const auto& [mode, part] : j["worst_following_error_by_mode_m"].items()) parts += part.get<double>();
  EXPECT_NEAR(parts, j["worst_mean_following_error_m"]["mean"].get<double>(), 1e-12);
}

}  // namespace
}  // namespace swarmcare::report
