#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <ostream>
#include <stdexcept>

#include "swarmcare/report/report.h"

namespace swarmcare::report {

std::string JsonText(const nlohmann::json& json, int indent) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}


namespace {

using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

// JSON has no infinity: an infinite clearance ("nothing to measure") is written as null.
json Number(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }
double NumberOf(const json& j) { return j.is_null() ? kInf : j.get<double>(); }

// An enum-indexed array as an object keyed by the enum's names (metrics::StopCauseName, ...).
template <typename Enum, std::size_t Count>
json ByName(const std::array<double, Count>& values, const char* (*namer)(Enum)) {
  json out = json::object();
  for (std::size_t i = 0; i < Count; ++i) out[namer(static_cast<Enum>(i))] = values[i];
  return out;
}
json ByStopCause(const std::array<double, metrics::kStopCauseCount>& values) {
  return ByName(values, metrics::StopCauseName);
}
json ByMode(const std::array<double, metrics::kRobotModeCount>& values) { return ByName(values, metrics::RobotModeName); }

template <typename Enum, std::size_t Count>
void ReadByName(const json& object, const char* (*namer)(Enum), std::array<double, Count>* values) {
  for (std::size_t i = 0; i < Count; ++i) (*values)[i] = object.at(namer(static_cast<Enum>(i))).template get<double>();
}

json RobotJson(const metrics::RobotMetrics& m) {
  return {{"mean_following_error_m", m.mean_following_error_m},
          {"max_following_error_m", m.max_following_error_m},
          {"min_clearance_obstacles_m", Number(m.min_clearance_obstacles_m)},
          {"min_clearance_person_m", Number(m.min_clearance_person_m)},
          {"min_clearance_passers_by_m", Number(m.min_clearance_passers_by_m)},
          {"min_clearance_robots_m", Number(m.min_clearance_robots_m)},
          {"ripple_rms_m", m.ripple_rms_m},
          {"max_lateral_deviation_m", m.max_lateral_deviation_m},
          {"time_in_mode_s", ByMode(m.time_in_mode_s)},
          {"time_stopped_by_cause_s", ByStopCause(m.time_stopped_by_cause_s)},
          {"following_error_by_mode_m", ByMode(m.following_error_by_mode_m)},
          {"following_error_stopped_by_cause_m", ByStopCause(m.following_error_stopped_by_cause_m)},
          {"target_lost_s", m.target_lost_s},
          {"robot_caused_collisions", m.robot_caused_collisions},
          {"passer_by_contacts", m.passer_by_contacts},
          {"other_contacts", m.other_contacts}};
}

metrics::RobotMetrics RobotFromJson(const json& j) {
  metrics::RobotMetrics m;
  m.mean_following_error_m = j.at("mean_following_error_m").get<double>();
  m.max_following_error_m = j.at("max_following_error_m").get<double>();
  m.min_clearance_obstacles_m = NumberOf(j.at("min_clearance_obstacles_m"));
  m.min_clearance_person_m = NumberOf(j.at("min_clearance_person_m"));
  m.min_clearance_passers_by_m = NumberOf(j.at("min_clearance_passers_by_m"));
  m.min_clearance_robots_m = NumberOf(j.at("min_clearance_robots_m"));
  m.ripple_rms_m = j.at("ripple_rms_m").get<double>();
  m.max_lateral_deviation_m = j.at("max_lateral_deviation_m").get<double>();
  ReadByName(j.at("time_in_mode_s"), metrics::RobotModeName, &m.time_in_mode_s);
  // Reports written before the stop cause (or the error's breakdown) existed have no such object.
  if (const auto causes = j.find("time_stopped_by_cause_s"); causes != j.end())
    ReadByName(*causes, metrics::StopCauseName, &m.time_stopped_by_cause_s);
  if (const auto parts = j.find("following_error_by_mode_m"); parts != j.end())
    ReadByName(*parts, metrics::RobotModeName, &m.following_error_by_mode_m);
  if (const auto parts = j.find("following_error_stopped_by_cause_m"); parts != j.end())
    ReadByName(*parts, metrics::StopCauseName, &m.following_error_stopped_by_cause_m);
  m.target_lost_s = j.at("target_lost_s").get<double>();
  m.robot_caused_collisions = j.at("robot_caused_collisions").get<int>();
  m.passer_by_contacts = j.at("passer_by_contacts").get<int>();
  m.other_contacts = j.at("other_contacts").get<int>();
  return m;
}

template <typename Enum, int Count>
Enum EnumFromName(const std::string& name, const char* (*namer)(Enum), const char* what) {
  for (int i = 0; i < Count; ++i)
    if (name == namer(static_cast<Enum>(i))) return static_cast<Enum>(i);
  throw std::invalid_argument(std::string("report: unknown ") + what + " '" + name + "'");
}

}  // namespace

json ToJson(const metrics::RunMetrics& run) {
  json robots = json::array();
  for (const metrics::RobotMetrics& m : run.robots) robots.push_back(RobotJson(m));
  json collisions = json::array();
  for (const metrics::CollisionEvent& e : run.collisions)
    collisions.push_back({{"robot", e.robot},
                          {"start_time_s", e.start_time_s},
                          {"duration_s", e.duration_s},
                          {"what", metrics::ContactKindName(e.what)},
                          {"what_index", e.what_index},
                          {"max_penetration_m", e.max_penetration_m},
                          {"cause", metrics::CollisionCauseName(e.cause)}});
  json stops = json::array();
  for (const metrics::ProtectiveStopEvent& e : run.protective_stops)
    stops.push_back({{"robot", e.robot},
                     {"passer_by", e.passer_by},
                     {"enter_time_s", e.enter_time_s},
                     {"stopped", e.stopped},
                     {"reaction_time_s", e.reaction_time_s},
                     {"inside_duration_s", e.inside_duration_s},
                     {"left", e.left}});
  json intervals = json::array();
  for (const metrics::Interval& i : run.team.unhealthy_intervals)
    intervals.push_back({{"start_time_s", i.start_time_s}, {"end_time_s", i.end_time_s}});
  json criteria = json::array();
  for (const metrics::CriterionResult& c : run.criteria)
    criteria.push_back({{"name", c.name}, {"limit", c.limit}, {"measured", Number(c.measured)}, {"passed", c.passed}});
  return {{"name", run.name},
          {"duration_s", run.duration_s},
          {"sample_count", run.sample_count},
          {"passed", run.passed},
          {"first_failure", run.FirstFailure()},
          {"robots", robots},
          {"team", {{"formation_health", run.team.formation_health}, {"unhealthy_intervals", intervals}}},
          {"collisions", collisions},
          {"protective_stops", stops},
          {"person_standstill_s", run.person_standstill_s},
          {"person_longest_standstill_s", run.person_longest_standstill_s},
          {"person_min_clearance_static_m", Number(run.person_min_clearance_static_m)},
          {"person_inside_static_s", run.person_inside_static_s},
          {"criteria", criteria}};
}

metrics::RunMetrics RunMetricsFromJson(const json& j) {
  metrics::RunMetrics run;
  run.name = j.at("name").get<std::string>();
  run.duration_s = j.at("duration_s").get<double>();
  run.sample_count = j.at("sample_count").get<int>();
  run.passed = j.at("passed").get<bool>();
  for (const json& r : j.at("robots")) run.robots.push_back(RobotFromJson(r));
  run.team.formation_health = j.at("team").at("formation_health").get<double>();
  for (const json& i : j.at("team").at("unhealthy_intervals"))
    run.team.unhealthy_intervals.push_back({i.at("start_time_s").get<double>(), i.at("end_time_s").get<double>()});
  for (const json& c : j.at("collisions")) {
    metrics::CollisionEvent e;
    e.robot = c.at("robot").get<int>();
    e.start_time_s = c.at("start_time_s").get<double>();
    e.duration_s = c.at("duration_s").get<double>();
    e.what = EnumFromName<metrics::ContactKind, 6>(c.at("what").get<std::string>(), metrics::ContactKindName,
                                                   "contact kind");
    e.what_index = c.at("what_index").get<int>();
    e.max_penetration_m = c.at("max_penetration_m").get<double>();
    e.cause = EnumFromName<metrics::CollisionCause, 3>(c.at("cause").get<std::string>(),
                                                       metrics::CollisionCauseName, "collision cause");
    run.collisions.push_back(e);
  }
  for (const json& s : j.at("protective_stops")) {
    metrics::ProtectiveStopEvent e;
    e.robot = s.at("robot").get<int>();
    e.passer_by = s.at("passer_by").get<int>();
    e.enter_time_s = s.at("enter_time_s").get<double>();
    e.stopped = s.at("stopped").get<bool>();
    e.reaction_time_s = s.at("reaction_time_s").get<double>();
    e.inside_duration_s = s.at("inside_duration_s").get<double>();
    e.left = s.at("left").get<bool>();
    run.protective_stops.push_back(e);
  }
  run.person_standstill_s = j.at("person_standstill_s").get<double>();
  run.person_longest_standstill_s = j.at("person_longest_standstill_s").get<double>();
  // Absent from reports written before 2026-12-14: left at "not measured" (+inf, 0 s).
  if (j.contains("person_min_clearance_static_m"))
    run.person_min_clearance_static_m = NumberOf(j.at("person_min_clearance_static_m"));
  if (j.contains("person_inside_static_s")) run.person_inside_static_s = j.at("person_inside_static_s").get<double>();
  for (const json& c : j.at("criteria"))
    run.criteria.push_back({c.at("name").get<std::string>(), c.at("limit").get<double>(),
                            NumberOf(c.at("measured")), c.at("passed").get<bool>()});
  return run;
}

json ToJson(const metrics::BatchSummary& s) {
  auto dist = [](const metrics::Distribution& d) {
    return json{{"min", Number(d.min)}, {"p05", Number(d.p05)}, {"p50", Number(d.p50)},
                {"p95", Number(d.p95)}, {"max", Number(d.max)},   {"mean", Number(d.mean)}};
  };
  json worst = json::array();
  for (const metrics::WorstSeed& w : s.worst_seeds)
    worst.push_back({{"seed", w.seed}, {"reason", w.reason}, {"robot_caused_collisions", w.robot_caused_collisions},
                     {"min_clearance_to_people_m", Number(w.min_clearance_to_people_m)}});
  return {{"runs", s.runs},
          {"collision_free_runs", s.collision_free_runs},
          {"collision_free_rate", s.collision_free_rate},
          {"passed_runs", s.passed_runs},
          {"pass_rate", s.pass_rate},
          {"runs_with_passer_by_contacts", s.runs_with_passer_by_contacts},
          {"worst_mean_following_error_m", dist(s.worst_mean_following_error_m)},
          {"max_following_error_m", dist(s.max_following_error_m)},
          {"min_clearance_to_person_m", dist(s.min_clearance_to_person_m)},
          {"min_clearance_to_people_m", dist(s.min_clearance_to_people_m)},
          {"ripple_rms_m", dist(s.ripple_rms_m)},
          {"person_longest_standstill_s", dist(s.person_longest_standstill_s)},
          {"runs_with_person_standstill_over_10_s", s.runs_with_long_person_standstill},
          {"runs_with_person_inside_static", s.runs_with_person_inside_static},
          {"worst_protective_stop_reaction_s", s.worst_protective_stop_reaction_s},
          {"mean_time_stopped_by_cause_s", ByStopCause(s.mean_time_stopped_by_cause_s)},
          {"worst_following_error_by_mode_m", ByMode(s.worst_following_error_by_mode_m)},
          {"worst_following_error_stopped_by_cause_m", ByStopCause(s.worst_following_error_stopped_by_cause_m)},
          {"worst_seeds", worst}};
}

void WriteJson(const std::string& path, const metrics::RunMetrics& run) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << JsonText(ToJson(run)) << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void WriteTimeSeriesCsv(std::ostream& out, const metrics::Recording& recording, const metrics::RunMetrics& run) {
  const std::size_t n = recording.samples.size();
  const std::size_t robots = static_cast<std::size_t>(recording.info.robot_count);
  const metrics::TimeSeries& s = run.series;
  if (s.time_s.size() != n || s.following_error_m.size() != robots || s.formation_healthy.size() != n)
    throw std::invalid_argument("report: the metrics' time series does not match the recording "
                                "(compute them with MetricsOptions::keep_time_series)");
  out << "time_s,person_x_m,person_y_m,person_heading_rad";
  for (std::size_t r = 0; r < robots; ++r) {
    const std::string p = "robot" + std::to_string(r) + "_";
    out << ',' << p << "x_m," << p << "y_m," << p << "heading_rad," << p << "speed_mps," << p << "mode," << p
        << "role," << p << "following_error_m," << p << "clearance_obstacles_m," << p << "clearance_people_m,"
        << p << "lateral_deviation_m," << p << "stop_cause";
  }
  for (int p = 0; p < recording.info.passer_by_count; ++p)
    out << ",passer" << p << "_x_m,passer" << p << "_y_m";
  out << ",formation_healthy\n";
  auto value = [&](double v) {
    if (std::isfinite(v)) out << v;  // empty cell: not defined at this sample
  };
  out.precision(9);
  for (std::size_t k = 0; k < n; ++k) {
    const metrics::Sample& sample = recording.samples[k];
    out << sample.time_s << ',' << sample.person.x_m << ',' << sample.person.y_m << ',' << sample.person.heading_rad;
    for (std::size_t r = 0; r < robots; ++r) {
      const metrics::RobotSample& rs = sample.robots[r];
      out << ',' << rs.pose.x_m << ',' << rs.pose.y_m << ',' << rs.pose.heading_rad << ',' << rs.speed_mps << ','
          << metrics::RobotModeName(rs.mode) << ',' << metrics::RobotRoleName(rs.role) << ',';
      value(s.following_error_m[r][k]);
      out << ',';
      value(s.clearance_obstacles_m[r][k]);
      out << ',';
      value(s.clearance_people_m[r][k]);
      out << ',';
      value(s.lateral_deviation_m[r][k]);
      // What held a Figure-6 stop (mode stopped); "none" otherwise.
      out << ',' << metrics::StopCauseName(rs.mode == metrics::RobotMode::kStopped ? rs.stop_cause : metrics::StopCause::kNone);
    }
    for (const metrics::PasserBySample& p : sample.passers_by) out << ',' << p.position_m.x << ',' << p.position_m.y;
    out << ',' << (s.formation_healthy[k] ? 1 : 0) << '\n';
  }
}

void WriteTimeSeriesCsv(const std::string& path, const metrics::Recording& recording, const metrics::RunMetrics& run) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  WriteTimeSeriesCsv(out, recording, run);
  if (!out) throw std::runtime_error(path + ": write failed");
}

json ToJson(const metrics::Recording& recording) {
  const metrics::RecordingInfo& info = recording.info;
  json samples = json::array();
  for (const metrics::Sample& s : recording.samples) {
    json passers = json::array();
    for (const metrics::PasserBySample& p : s.passers_by)
      passers.push_back({p.position_m.x, p.position_m.y, p.velocity_mps.x, p.velocity_mps.y});
    json robots = json::array();
    for (const metrics::RobotSample& r : s.robots)
      robots.push_back({r.pose.x_m, r.pose.y_m, r.pose.heading_rad, r.speed_mps, static_cast<int>(r.mode),
                        static_cast<int>(r.role), r.target, r.has_slot, r.slot_m.x, r.slot_m.y, r.target_lost,
                        static_cast<int>(r.stop_cause)});
    samples.push_back({s.time_s, s.person.x_m, s.person.y_m, s.person.heading_rad, s.person_velocity_mps.x,
                       s.person_velocity_mps.y, passers, robots});
  }
  return {{"info",
           {{"name", info.name},
            {"robot_radius_m", info.robot_radius_m},
            {"robot_height_m", info.robot_height_m},
            {"person_radius_m", info.person_radius_m},
            {"passer_by_radius_m", info.passer_by_radius_m},
            {"passer_by_inattentive", info.passer_by_inattentive},
            {"robot_count", info.robot_count},
            {"passer_by_count", info.passer_by_count}}},
          {"samples", samples}};
}

metrics::Recording RecordingFromJson(const json& j) {
  metrics::Recording recording;
  metrics::RecordingInfo& info = recording.info;
  const json& i = j.at("info");
  info.name = i.at("name").get<std::string>();
  info.robot_radius_m = i.at("robot_radius_m").get<double>();
  info.robot_height_m = i.at("robot_height_m").get<double>();
  info.person_radius_m = i.at("person_radius_m").get<double>();
  info.passer_by_radius_m = i.at("passer_by_radius_m").get<std::vector<double>>();
  info.passer_by_inattentive = i.at("passer_by_inattentive").get<std::vector<bool>>();
  info.robot_count = i.at("robot_count").get<int>();
  info.passer_by_count = i.at("passer_by_count").get<int>();
  const json& samples = j.at("samples");
  recording.samples.reserve(samples.size());
  for (const json& s : samples) {
    metrics::Sample sample;
    sample.time_s = s.at(0).get<double>();
    sample.person = {s.at(1).get<double>(), s.at(2).get<double>(), s.at(3).get<double>()};
    sample.person_velocity_mps = {s.at(4).get<double>(), s.at(5).get<double>()};
    for (const json& p : s.at(6))
      sample.passers_by.push_back({{p.at(0).get<double>(), p.at(1).get<double>()},
                                   {p.at(2).get<double>(), p.at(3).get<double>()}});
    for (const json& r : s.at(7)) {
      metrics::RobotSample robot;
      robot.pose = {r.at(0).get<double>(), r.at(1).get<double>(), r.at(2).get<double>()};
      robot.speed_mps = r.at(3).get<double>();
      const int mode = r.at(4).get<int>(), role = r.at(5).get<int>();
      if (mode < 0 || mode >= metrics::kRobotModeCount || role < 0 || role > 2)
        throw std::invalid_argument("report: recording sample at t = " + std::to_string(sample.time_s) +
                                    " s has robot mode " + std::to_string(mode) + ", role " + std::to_string(role));
      robot.mode = static_cast<metrics::RobotMode>(mode);
      robot.role = static_cast<metrics::RobotRole>(role);
      robot.target = r.at(6).get<int>();
      robot.has_slot = r.at(7).get<bool>();
      robot.slot_m = {r.at(8).get<double>(), r.at(9).get<double>()};
      robot.target_lost = r.at(10).get<bool>();
      // Recordings written before the stop cause existed have 11 elements.
      if (r.size() > 11) {
        const int cause = r.at(11).get<int>();
        if (cause < 0 || cause >= metrics::kStopCauseCount)
          throw std::invalid_argument("report: recording sample at t = " + std::to_string(sample.time_s) +
                                      " s has stop cause " + std::to_string(cause));
        robot.stop_cause = static_cast<metrics::StopCause>(cause);
      }
      sample.robots.push_back(robot);
    }
    recording.samples.push_back(std::move(sample));
  }
  return recording;
}

void WriteRecordingJson(const std::string& path, const metrics::Recording& recording) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << JsonText(ToJson(recording), -1) << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

namespace {
json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}
}  // namespace

metrics::Recording ReadRecordingJson(const std::string& path) {
  try {
    return RecordingFromJson(ReadJsonFile(path));
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

metrics::RunMetrics ReadRunMetricsJson(const std::string& path) {
  try {
    return RunMetricsFromJson(ReadJsonFile(path));
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

RunReportFiles WriteRunReport(const std::filesystem::path& dir, const std::string& prefix,
                              const metrics::Recording& recording, const world::SceneDescription& scene,
                              const metrics::RunMetrics& run, bool time_series_csv) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error("cannot create " + dir.string() + ": " + error.message());
  RunReportFiles files;
  files.metrics_json = prefix + "metrics.json";
  WriteJson((dir / files.metrics_json).string(), run);
  files.recording_json = prefix + "recording.json";
  WriteRecordingJson((dir / files.recording_json).string(), recording);
  files.trajectory_png = prefix + "trajectory.png";
  PlotOptions plot;
  plot.title = run.name + ": " + (run.passed ? "PASS" : "FAIL (" + run.FirstFailure() + ")");
  WriteTrajectoryPng((dir / files.trajectory_png).string(), recording, scene, &run, plot);
  if (time_series_csv) {
    files.time_series_csv = prefix + "time_series.csv";
    WriteTimeSeriesCsv((dir / files.time_series_csv).string(), recording, run);
  }
  return files;
}

}  // namespace swarmcare::report
