// ApproachRateFilter: the filtered, clipped finite difference of one range over time (ḋ_i of
// eq 8), with an optional ego-motion compensated twin filtered identically so both carry the
// same lag. The filter law and its restarts are documented at RateFilterSettings.
#pragma once

#include "swarmcare/perception/settings.h"

namespace swarmcare::perception {

class ApproachRateFilter {
 public:
  struct Output {
    bool rate_valid = false;
    double raw_mps = 0.0;
    bool compensated_valid = false;
    double compensated_mps = 0.0;
  };

  // settings must have passed Validate().
  explicit ApproachRateFilter(const RateFilterSettings& settings = {}) : settings_(settings) {}

  // Feeds one range sample. ego_rate_mps is the rate the robot's own motion alone would cause
  // (ḋ_ego); ego_valid = false leaves the compensated output invalid. Stamps must increase; a
  // stamp ≤ the previous one restarts the filter.
  Output Update(double stamp_s, double range_m, double ego_rate_mps, bool ego_valid);

  // The same with the compensated sample (ḋ − ḋ_ego over the last interval) measured by other
  // means (DepthSectorProcessor: against the previous frame); the raw rate still comes from the
  // ranges. The sample is clipped like the rest.
  Output UpdateWithCompensatedSample(double stamp_s, double range_m, double compensated_sample_mps);

  // Forget the history (the source lost validity): the next Update gives no rate.
  void Reset();

 private:
  RateFilterSettings settings_;
  bool has_previous_ = false;
  double previous_stamp_s_ = 0.0;
  double previous_range_m_ = 0.0;
  bool has_raw_ = false;
  double raw_mps_ = 0.0;
  bool has_compensated_ = false;
  double compensated_mps_ = 0.0;
};

}  // namespace swarmcare::perception
