// Simulated robot sensors, each with a seeded noise model (its own std::mt19937_64; no global
// random state). The simulator calls them once per tick with ground truth; rate-limited sensors
// (RFID, 10 Hz) say when they have no new reading.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "swarmcare/common/types.h"
#include "swarmcare/world/scene.h"

namespace swarmcare::world {

// ---- Proximity sensors -------------------------------------------------------------------------
// Model: a Sharp GP2Y0A21YK0F-class IR triangulation ranger (datasheet: 10–80 cm measuring range).
// Each sensor casts one horizontal ray from its mount (robot frame, ProximityLayout) at the mount
// height; it sees bodies whose height range contains that height (so at 0.1 m it sees table legs,
// low tables, walls, people and robots, not a table top). Noise: Gaussian with σ = relative_sigma ·
// range (assumption: the ranger's output voltage is ∝ 1/range, so a constant voltage noise becomes
// a range error growing with range; 3 % matches the scatter such rangers show in bench tests).
// Beyond max_range_m there is no echo: status kNoEcho, valid = false, range_m = max_range_m. Closer
// than min_range_m the reading is clamped to min_range_m (status kTooClose, still valid: an
// obstacle is there), instead of the real sensor's ambiguous fold-back. A sensor whose mount is
// inside a body (the simulated robot has run into a table leg or a person: bodies overlap, where
// real ones would touch) reads kTooClose too, as one pressed against it would; its ray would start
// behind the body's faces and see past it.
struct ProximityModel {
  ProximityLayout layout = PaperProximityLayout(0.15);
  double mount_height_m = 0.1;
  double min_range_m = 0.10;
  double max_range_m = 0.80;
  double relative_sigma = 0.03;
};

struct ProximityReading {
  enum class Status : std::uint8_t { kOk, kNoEcho, kTooClose };
  double range_m = 0.0;
  bool valid = false;
  Status status = Status::kNoEcho;
};
using ProximityReadings = std::array<ProximityReading, kProximitySensorCount>;

class ProximitySensors {
 public:
  // Throws std::invalid_argument on an invalid model (ranges, σ < 0, height < 0).
  ProximitySensors(const ProximityModel& model, std::uint64_t seed);
  // Ground-truth ranges (no noise), skipping the robot's own body.
  ProximityReadings ReadNoiseless(const Scene& scene, const Pose2D& robot_pose,
                                  int self_body_id) const;
  ProximityReadings Read(const Scene& scene, const Pose2D& robot_pose, int self_body_id);
  const ProximityModel& model() const { return model_; }

 private:
  bool BuriedInABody(const Scene& scene, Vec2 origin_m, int self_body_id) const;

  ProximityModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// ---- RFID --------------------------------------------------------------------------------------
// The paper's localisation: passive tags in the floor on a square grid, read by the robot's reader
// (own position fix), and a tag on the person read by the leader. Assumptions (no datasheet in the
// paper): a floor-tag fix is the position of the tag nearest to the reader, where "nearest" is
// judged on the true position plus Gaussian jitter σ = read_jitter_m (the reader's field is not
// sharp, so near a cell boundary the neighbouring tag is sometimes read); the fix is therefore
// always on the grid (quantisation error up to pitch/2 per axis). Each read misses with
// miss_probability. The person's tag gives the true position plus Gaussian noise σ = 5 cm per axis
// (paper-setups.md) and drops out with dropout_probability. Both report at rate_hz.
struct RfidModel {
  double rate_hz = 10.0;
  double tag_pitch_m = 0.25;
  Vec2 grid_origin_m{0.0, 0.0};
  double read_jitter_m = 0.03;
  double miss_probability = 0.05;
  double person_sigma_m = 0.05;
  double person_dropout_probability = 0.02;
};

struct RfidReading {
  enum class Status : std::uint8_t { kNotDue, kMissed, kOk };
  Status status = Status::kNotDue;
  Vec2 position_m;
  double stamp_s = 0.0;
};

class RfidSensor {
 public:
  // Throws std::invalid_argument on an invalid model.
  RfidSensor(const RfidModel& model, std::uint64_t seed);
  // The robot's own fix from the floor tags under it.
  RfidReading ReadFloorTag(Vec2 reader_position_m, double stamp_s);
  // The person's tag as read by this robot's reader.
  RfidReading ReadPersonTag(Vec2 person_position_m, double stamp_s);
  // The grid point nearest to a position (what a perfect floor-tag read returns).
  Vec2 NearestTag(Vec2 position_m) const;
  const RfidModel& model() const { return model_; }

 private:
  struct Schedule {
    bool started = false;
    double next_due_s = 0.0;
  };
  bool Due(Schedule* schedule, double stamp_s) const;

  RfidModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  Schedule floor_schedule_, person_schedule_;
};

// ---- Wheel encoders ----------------------------------------------------------------------------
// Measured wheel angular velocities (rad/s) from the true ones. Noise: Gaussian σ = sigma_radps per
// wheel per reading, the equivalent of the quantisation of a 1000-line quadrature encoder read at
// 100 Hz (step 2π/4000/0.01 s = 0.157 rad/s, σ = step/√12 ≈ 0.045 rad/s). Slip: with
// slip_start_probability per reading a wheel starts slipping for slip_duration_s; while it slips
// the wheel turns faster than the ground moves by a factor (1 + s), s ~ U(0, max_slip_ratio) drawn at
// the start, so the encoder over-reads the ground speed (what odometry must tolerate on a smooth
// floor). Input is the ground-truth wheel speed (robot speed over wheel radius).
struct EncoderModel {
  double sigma_radps = 0.045;
  double slip_start_probability = 0.002;
  double slip_duration_s = 0.2;
  double max_slip_ratio = 0.2;
};

struct EncoderReading {
  double left_radps = 0.0;
  double right_radps = 0.0;
  double stamp_s = 0.0;
  bool left_slipping = false;  // ground truth, for tests and metrics
  bool right_slipping = false;
};

class WheelEncoders {
 public:
  WheelEncoders(const EncoderModel& model, std::uint64_t seed);
  EncoderReading Read(double true_left_radps, double true_right_radps, double stamp_s);
  const EncoderModel& model() const { return model_; }

 private:
  struct Slip {
    double until_s = -1.0;
    double ratio = 0.0;
  };
  double ReadWheel(double true_radps, double stamp_s, Slip* slip, bool* slipping);

  EncoderModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  Slip left_slip_, right_slip_;
};

}  // namespace swarmcare::world
