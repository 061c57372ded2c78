#include "swarmcare/perception/rate_filter.h"

#include <algorithm>
#include <cmath>

namespace swarmcare::perception {

ApproachRateFilter::Output ApproachRateFilter::Update(double stamp_s, double range_m,
                                                      double ego_rate_mps, bool ego_valid) {
  Output out;
  if (!std::isfinite(stamp_s) || !std::isfinite(range_m)) {
    Reset();
    return out;
  }
  if (has_previous_) {
    const double dt_s = stamp_s - previous_stamp_s_;
    const double jump_m = std::abs(range_m - previous_range_m_);
    const bool restart = !(dt_s > 0.0) || dt_s > settings_.max_gap_s ||
                         jump_m > settings_.clip_mps * dt_s + settings_.jump_margin_m;
    if (restart) {
      Reset();
    } else {
      const double clip = settings_.clip_mps;
      const double alpha = 1.0 - std::exp(-dt_s / settings_.time_constant_s);
      const double raw_sample = std::clamp((range_m - previous_range_m_) / dt_s, -clip, clip);
      raw_mps_ = has_raw_ ? raw_mps_ + alpha * (raw_sample - raw_mps_) : raw_sample;
      has_raw_ = true;
      out.rate_valid = true;
      out.raw_mps = raw_mps_;
      if (ego_valid && std::isfinite(ego_rate_mps)) {
        const double compensated_sample =
            std::clamp((range_m - previous_range_m_) / dt_s - ego_rate_mps, -clip, clip);
        compensated_mps_ = has_compensated_
                               ? compensated_mps_ + alpha * (compensated_sample - compensated_mps_)
                               : compensated_sample;
        has_compensated_ = true;
        out.compensated_valid = true;
        out.compensated_mps = compensated_mps_;
      } else {
        has_compensated_ = false;  // odometry gap: restart the compensated twin only
      }
    }
  }
  has_previous_ = true;
  previous_stamp_s_ = stamp_s;
  previous_range_m_ = range_m;
  return out;
}

ApproachRateFilter::Output ApproachRateFilter::UpdateWithCompensatedSample(double stamp_s, double range_m,
                                                                           double compensated_sample_mps) {
  // Update() forms the sample as (range − previous)/Δt − ḋ_ego: give it the ḋ_ego that makes it
  // this one. Without a previous sample there is no interval; Update() then gives no rate.
  double ego_rate_mps = 0.0;
  if (has_previous_ && std::isfinite(stamp_s) && stamp_s > previous_stamp_s_)
    ego_rate_mps = (range_m - previous_range_m_) / (stamp_s - previous_stamp_s_) - compensated_sample_mps;
  return Update(stamp_s, range_m, ego_rate_mps, std::isfinite(compensated_sample_mps));
}

void ApproachRateFilter::Reset() {
  has_previous_ = false;
  has_raw_ = false;
  has_compensated_ = false;
  raw_mps_ = 0.0;
  compensated_mps_ = 0.0;
}

}  // namespace swarmcare::perception
