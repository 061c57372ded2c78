#include "swarmcare/simulator/ground_truth.h"

#include <fstream>
#include <limits>
#include <stdexcept>

namespace swarmcare::simulator {

namespace {

std::ofstream OpenForWriting(const std::filesystem::path& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out.precision(std::numeric_limits<double>::max_digits10);
  return out;
}

void Close(std::ofstream& out, const std::filesystem::path& path) {
  out.close();
  if (!out) throw std::runtime_error("error writing " + path.string());
}

}  // namespace

void WriteGroundTruthCsv(const GroundTruthRecord& record, const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error) throw std::runtime_error("cannot create " + dir.string() + ": " + error.message());

  const std::filesystem::path robots_path = dir / "robots.csv";
  std::ofstream robots = OpenForWriting(robots_path);
  robots << "sim_tick,time_s,team_id,robot_id,x_m,y_m,heading_rad,speed_mps,turn_rate_radps,"
            "right_voltage_v,left_voltage_v,clearance_m,closest_kind,people_clearance_m,"
            "collision,approach_speed_mps,status_known,mode,role,stop_reason,stop_cause\n";
  for (const GroundTruthFrame& frame : record.frames) {
    for (const RobotTruth& r : frame.robots) {
      robots << frame.sim_tick << ',' << frame.time_s << ',' << r.team_id << ',' << r.robot_id
             << ',' << r.x_m << ',' << r.y_m << ',' << r.heading_rad << ',' << r.speed_mps << ','
             << r.turn_rate_radps << ',' << r.right_voltage_v << ',' << r.left_voltage_v << ','
             << r.clearance_m << ',' << r.closest_kind << ',' << r.people_clearance_m << ','
             << (r.collision ? 1 : 0) << ',' << r.approach_speed_mps << ','
             << (r.status_known ? 1 : 0) << ',' << static_cast<std::uint32_t>(r.mode) << ','
             << static_cast<std::uint32_t>(r.role) << ','
             << static_cast<std::uint32_t>(r.stop_reason) << ','
             << static_cast<std::uint32_t>(r.stop_cause) << '\n';
    }
  }
  Close(robots, robots_path);

  const std::filesystem::path people_path = dir / "people.csv";
  std::ofstream people = OpenForWriting(people_path);
  people << "sim_tick,time_s,team_id,passer_by_index,x_m,y_m,heading_rad,vx_mps,vy_mps\n";
  for (const GroundTruthFrame& frame : record.frames) {
    for (const PersonTruth& p : frame.people) {
      people << frame.sim_tick << ',' << frame.time_s << ',' << p.team_id << ','
             << p.passer_by_index << ',' << p.x_m << ',' << p.y_m << ',' << p.heading_rad << ','
             << p.vx_mps << ',' << p.vy_mps << '\n';
    }
  }
  Close(people, people_path);
}

}  // namespace swarmcare::simulator
