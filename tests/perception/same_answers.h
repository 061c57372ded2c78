// Comparison of two perception results to the bit (NaN equal to NaN), for the tests that run the
// same frames through DepthSectorProcessor's kernel sets.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "swarmcare/perception/depth_processor.h"

namespace swarmcare::test {

using perception::DepthSectorProcessor;
using perception::FrameStats;
using perception::PerceptionResult;
using perception::SectorReading;

inline bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

inline std::string DescribeSector(const SectorReading& s) {
  char text[256];
  std::snprintf(text, sizeof text, "status %d range %.17g point (%.17g, %.17g) raw %.17g comp %.17g pixels %d/%d",
                static_cast<int>(s.status), s.range_m, s.nearest_point_m.x, s.nearest_point_m.y,
                s.approach_rate_raw_mps, s.approach_rate_compensated_mps, s.obstacle_pixels, s.valid_pixels);
  return text;
}

inline ::testing::AssertionResult SameSector(const SectorReading& a, const SectorReading& b) {
  const bool same = a.status == b.status && SameBits(a.range_m, b.range_m) &&
                    SameBits(a.nearest_point_m.x, b.nearest_point_m.x) &&
                    SameBits(a.nearest_point_m.y, b.nearest_point_m.y) && a.nearest_on_edge == b.nearest_on_edge &&
                    a.rate_valid == b.rate_valid && SameBits(a.approach_rate_raw_mps, b.approach_rate_raw_mps) &&
                    a.compensated_rate_valid == b.compensated_rate_valid &&
                    SameBits(a.approach_rate_compensated_mps, b.approach_rate_compensated_mps) &&
                    a.valid_pixels == b.valid_pixels && a.obstacle_pixels == b.obstacle_pixels;
  if (same) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << DescribeSector(a) << "\n   against " << DescribeSector(b);
}

// Every field a consumer reads: the error, the frame statistics, every sector, and the labels.
inline ::testing::AssertionResult SameAnswers(const PerceptionResult& a, const PerceptionResult& b,
                                              const cv::Mat& labels_a, const cv::Mat& labels_b) {
  if (a.error != b.error) return ::testing::AssertionFailure() << "errors differ";
  const FrameStats &sa = a.stats, &sb = b.stats;
  if (sa.grid_pixels != sb.grid_pixels || sa.valid_pixels != sb.valid_pixels ||
      sa.flying_pixels != sb.flying_pixels || sa.floor_pixels != sb.floor_pixels ||
      sa.above_pixels != sb.above_pixels || sa.beyond_pixels != sb.beyond_pixels ||
      sa.obstacle_pixels != sb.obstacle_pixels)
    return ::testing::AssertionFailure() << "frame statistics differ: obstacles " << sa.obstacle_pixels
                                         << " against " << sb.obstacle_pixels << ", floor " << sa.floor_pixels
                                         << " against " << sb.floor_pixels;
  for (std::size_t i = 0; i < a.proximity_sectors.size(); ++i) {
    if (auto same = SameSector(a.proximity_sectors[i], b.proximity_sectors[i]); !same)
      return same << " (proximity sector " << i << ")";
  }
  if (a.fine_sectors.size() != b.fine_sectors.size()) return ::testing::AssertionFailure() << "fine sector counts differ";
  for (std::size_t i = 0; i < a.fine_sectors.size(); ++i) {
    if (auto same = SameSector(a.fine_sectors[i], b.fine_sectors[i]); !same) return same << " (fine sector " << i << ")";
  }
  if (labels_a.size() != labels_b.size() || (!labels_a.empty() && cv::countNonZero(labels_a != labels_b) != 0))
    return ::testing::AssertionFailure() << "labels differ";
  return ::testing::AssertionSuccess();
}

// The kernel sets wider than the baseline that this CPU has (printing the ones it lacks).
inline std::vector<DepthSectorProcessor::Kernels> WiderKernelSetsHere() {
  using Kernels = DepthSectorProcessor::Kernels;
  std::vector<Kernels> sets;
  for (const Kernels wider : {Kernels::kAvx2, Kernels::kAvx512}) {
    DepthSectorProcessor probe;
    probe.set_kernels(wider);
    if (probe.kernels() == wider) {
      sets.push_back(wider);
    } else {
      std::printf("kernel set %d not on this CPU: not compared\n", static_cast<int>(wider));
    }
  }
  return sets;
}

// Calls compare(baseline, wide, what) once per wider kernel set this CPU has and per setting of
// fine_rate_against_previous_frame, each time with a fresh pair of processors (their rate filters
// and previous frames are state): `baseline` on the baseline kernels, `wide` on the wider set.
template <typename Compare>
void ForEachKernelPair(Compare compare) {
  for (const DepthSectorProcessor::Kernels wider : WiderKernelSetsHere()) {
    for (const bool against_previous : {false, true}) {
      perception::PerceptionSettings settings;
      settings.fine_rate_against_previous_frame = against_previous;
      DepthSectorProcessor baseline(settings), wide(settings);
      baseline.set_kernels(DepthSectorProcessor::Kernels::kBaseline);
      wide.set_kernels(wider);
      const std::string what = "kernel set " + std::to_string(static_cast<int>(wider)) +
                               ", against the previous frame " + (against_previous ? "on" : "off");
      compare(baseline, wide, what);
    }
  }
}

}  // namespace swarmcare::test
