#include "swarmcare/world/sensors.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "swarmcare/world/geometry.h"

namespace swarmcare::world {

namespace {
void Require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("swarmcare::world sensors: " + what);
}
}  // namespace

ProximitySensors::ProximitySensors(const ProximityModel& model, std::uint64_t seed)
    : model_(model), rng_(seed) {
  Require(model.min_range_m > 0.0 && model.min_range_m < model.max_range_m,
          "ProximityModel: need 0 < min_range_m < max_range_m");
  Require(model.relative_sigma >= 0.0, "ProximityModel: relative_sigma must be ≥ 0");
  Require(model.mount_height_m >= 0.0, "ProximityModel: mount_height_m must be ≥ 0");
}

bool ProximitySensors::BuriedInABody(const Scene& scene, Vec2 origin_m, int self_body_id) const {
  for (const Primitive& p : scene.primitives()) {
    if (p.body_id == self_body_id || model_.mount_height_m < p.z_min_m || model_.mount_height_m > p.z_max_m)
      continue;
    if (SignedDistance(origin_m, p) < 0.0) return true;
  }
  return false;
}

ProximityReadings ProximitySensors::ReadNoiseless(const Scene& scene, const Pose2D& pose,
                                                  int self_body_id) const {
  ProximityReadings out;
  for (int i = 0; i < kProximitySensorCount; ++i) {
    const ProximityMount& m = model_.layout[i];
    const Vec2 origin = RobotToWorld(pose, {m.x_m, m.y_m});
    const double angle = pose.heading_rad + m.heading_rad;
    ProximityReading& r = out[i];
    if (BuriedInABody(scene, origin, self_body_id)) {
      r = {model_.min_range_m, true, ProximityReading::Status::kTooClose};
      continue;
    }
    const RayHit hit = scene.CastRay(origin, {std::cos(angle), std::sin(angle)},
                                     model_.mount_height_m, model_.max_range_m, self_body_id);
    if (!hit.hit) {
      r = {model_.max_range_m, false, ProximityReading::Status::kNoEcho};
    } else if (hit.range_m < model_.min_range_m) {
      r = {model_.min_range_m, true, ProximityReading::Status::kTooClose};
    } else {
      r = {hit.range_m, true, ProximityReading::Status::kOk};
    }
  }
  return out;
}

ProximityReadings ProximitySensors::Read(const Scene& scene, const Pose2D& pose, int self_body_id) {
  ProximityReadings out = ReadNoiseless(scene, pose, self_body_id);
  for (ProximityReading& r : out) {
    if (r.status != ProximityReading::Status::kOk) continue;
    const double noisy = r.range_m * (1.0 + model_.relative_sigma * normal_(rng_));
    if (noisy > model_.max_range_m) {
      r = {model_.max_range_m, false, ProximityReading::Status::kNoEcho};
    } else if (noisy < model_.min_range_m) {
      r = {model_.min_range_m, true, ProximityReading::Status::kTooClose};
    } else {
      r.range_m = noisy;
    }
  }
  return out;
}

RfidSensor::RfidSensor(const RfidModel& model, std::uint64_t seed) : model_(model), rng_(seed) {
  Require(model.rate_hz > 0.0, "RfidModel: rate_hz must be > 0");
  Require(model.tag_pitch_m > 0.0, "RfidModel: tag_pitch_m must be > 0");
  Require(model.read_jitter_m >= 0.0 && model.person_sigma_m >= 0.0, "RfidModel: σ must be ≥ 0");
  Require(model.miss_probability >= 0.0 && model.miss_probability <= 1.0 &&
              model.person_dropout_probability >= 0.0 && model.person_dropout_probability <= 1.0,
          "RfidModel: probabilities must be in [0, 1]");
}

bool RfidSensor::Due(Schedule* s, double stamp_s) const {
  const double period = 1.0 / model_.rate_hz;
  if (!s->started) {
    s->started = true;
    s->next_due_s = stamp_s + period;
    return true;
  }
  if (stamp_s + 1e-9 < s->next_due_s) return false;
  // Keep the 10 Hz grid of read times; skip slots if the caller skipped ticks.
  s->next_due_s += period * std::max(1.0, std::floor((stamp_s + 1e-9 - s->next_due_s) / period) + 1.0);
  return true;
}

Vec2 RfidSensor::NearestTag(Vec2 p) const {
  const double pitch = model_.tag_pitch_m;
  const Vec2 rel = p - model_.grid_origin_m;
  return model_.grid_origin_m + Vec2{pitch * std::round(rel.x / pitch), pitch * std::round(rel.y / pitch)};
}

RfidReading RfidSensor::ReadFloorTag(Vec2 reader_position_m, double stamp_s) {
  RfidReading r;
  r.stamp_s = stamp_s;
  if (!Due(&floor_schedule_, stamp_s)) return r;
  const Vec2 jitter{model_.read_jitter_m * normal_(rng_), model_.read_jitter_m * normal_(rng_)};
  const bool missed = uniform_(rng_) < model_.miss_probability;
  r.status = missed ? RfidReading::Status::kMissed : RfidReading::Status::kOk;
  if (!missed) r.position_m = NearestTag(reader_position_m + jitter);
  return r;
}

RfidReading RfidSensor::ReadPersonTag(Vec2 person_position_m, double stamp_s) {
  RfidReading r;
  r.stamp_s = stamp_s;
  if (!Due(&person_schedule_, stamp_s)) return r;
  const Vec2 noise{model_.person_sigma_m * normal_(rng_), model_.person_sigma_m * normal_(rng_)};
  const bool missed = uniform_(rng_) < model_.person_dropout_probability;
  r.status = missed ? RfidReading::Status::kMissed : RfidReading::Status::kOk;
  if (!missed) r.position_m = person_position_m + noise;
  return r;
}

WheelEncoders::WheelEncoders(const EncoderModel& model, std::uint64_t seed)
    : model_(model), rng_(seed) {
  Require(model.sigma_radps >= 0.0, "EncoderModel: sigma_radps must be ≥ 0");
  Require(model.slip_start_probability >= 0.0 && model.slip_start_probability <= 1.0,
          "EncoderModel: slip_start_probability must be in [0, 1]");
  Require(model.slip_duration_s >= 0.0 && model.max_slip_ratio >= 0.0,
          "EncoderModel: slip duration and ratio must be ≥ 0");
}

double WheelEncoders::ReadWheel(double true_radps, double stamp_s, Slip* slip, bool* slipping) {
  if (stamp_s >= slip->until_s && uniform_(rng_) < model_.slip_start_probability) {
    slip->until_s = stamp_s + model_.slip_duration_s;
    slip->ratio = model_.max_slip_ratio * uniform_(rng_);
  }
  *slipping = stamp_s < slip->until_s;
  const double factor = *slipping ? 1.0 + slip->ratio : 1.0;
  return true_radps * factor + model_.sigma_radps * normal_(rng_);
}

EncoderReading WheelEncoders::Read(double true_left_radps, double true_right_radps, double stamp_s) {
  EncoderReading r;
  r.stamp_s = stamp_s;
  r.left_radps = ReadWheel(true_left_radps, stamp_s, &left_slip_, &r.left_slipping);
  r.right_radps = ReadWheel(true_right_radps, stamp_s, &right_slip_, &r.right_slipping);
  return r;
}

}  // namespace swarmcare::world
