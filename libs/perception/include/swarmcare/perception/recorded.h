// Recorded depth input: 16-bit PNG depth images → DepthFrame, and the TUM/Redwood trajectory.log
// camera poses. The only file I/O of the perception library; errors are returned, not thrown.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "swarmcare/common/types.h"

namespace swarmcare::perception {

enum class LoadStatus : std::uint8_t {
  kOk = 0,
  kFileMissing,   // no such file
  kUnreadable,    // exists but OpenCV cannot decode it
  kNot16Bit,      // decoded, but not a single-channel 16-bit image
  kWrongSize,     // not the expected width × height
  kBadArgument,   // non-positive metres_per_unit or intrinsics
  kParseError,    // trajectory.log malformed
};

struct DepthLoadResult {
  LoadStatus status = LoadStatus::kOk;
  std::string message;  // empty when kOk; names the file and the problem otherwise
  DepthFrame frame;
  bool ok() const { return status == LoadStatus::kOk; }
};

// Loads a 16-bit single-channel PNG (cv::imread IMREAD_UNCHANGED). expected_width/height ≤ 0
// accept any size.
DepthLoadResult LoadDepthPng(const std::string& path, const CameraIntrinsics& intrinsics,
                             double metres_per_unit, double stamp_s, int expected_width = 0,
                             int expected_height = 0);

struct TrajectoryLoadResult {
  LoadStatus status = LoadStatus::kOk;
  std::string message;
  std::vector<Eigen::Matrix4d> camera_to_world;  // one per frame, in file order
  bool ok() const { return status == LoadStatus::kOk; }
};

// Parses a trajectory.log: per frame a line "i j k" then four rows of a row-major 4×4
// camera-to-world matrix in metres.
TrajectoryLoadResult LoadTrajectoryLog(const std::string& path);

}  // namespace swarmcare::perception
