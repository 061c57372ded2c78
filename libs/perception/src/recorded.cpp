#include "swarmcare/perception/recorded.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

namespace swarmcare::perception {

DepthLoadResult LoadDepthPng(const std::string& path, const CameraIntrinsics& intrinsics,
                             double metres_per_unit, double stamp_s, int expected_width,
                             int expected_height) {
  DepthLoadResult result;
  auto fail = [&](LoadStatus status, const std::string& why) {
    result.status = status;
    result.message = path + ": " + why;
    return result;
  };
  if (!std::isfinite(metres_per_unit) || metres_per_unit <= 0.0) {
    return fail(LoadStatus::kBadArgument, "metres_per_unit must be finite and > 0");
  }
  if (!std::isfinite(intrinsics.fx_px) || !std::isfinite(intrinsics.fy_px) ||
      !std::isfinite(intrinsics.cx_px) || !std::isfinite(intrinsics.cy_px) ||
      intrinsics.fx_px <= 0.0 || intrinsics.fy_px <= 0.0) {
    return fail(LoadStatus::kBadArgument, "intrinsics must be finite with fx, fy > 0");
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return fail(LoadStatus::kFileMissing, "no such file");
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) return fail(LoadStatus::kUnreadable, "OpenCV cannot decode the file");
  if (image.type() != CV_16UC1) {
    return fail(LoadStatus::kNot16Bit, "expected a single-channel 16-bit image, got OpenCV type " +
                                           std::to_string(image.type()));
  }
  if ((expected_width > 0 && image.cols != expected_width) ||
      (expected_height > 0 && image.rows != expected_height)) {
    return fail(LoadStatus::kWrongSize, "size " + std::to_string(image.cols) + "x" +
                                            std::to_string(image.rows) + ", expected " +
                                            std::to_string(expected_width) + "x" +
                                            std::to_string(expected_height));
  }
  DepthFrame& frame = result.frame;
  frame.width = image.cols;
  frame.height = image.rows;
  frame.intrinsics = intrinsics;
  frame.metres_per_unit = metres_per_unit;
  frame.stamp_s = stamp_s;
  frame.data.resize(static_cast<std::size_t>(image.cols) * static_cast<std::size_t>(image.rows));
  for (int r = 0; r < image.rows; ++r) {
    const std::uint16_t* src = image.ptr<std::uint16_t>(r);
    std::copy(src, src + image.cols, frame.data.begin() + static_cast<std::ptrdiff_t>(r) * image.cols);
  }
  return result;
}

TrajectoryLoadResult LoadTrajectoryLog(const std::string& path) {
  TrajectoryLoadResult result;
  std::ifstream in(path);
  if (!in) {
    result.status = LoadStatus::kFileMissing;
    result.message = path + ": cannot open";
    return result;
  }
  std::string line;
  int line_number = 0;
  auto fail = [&](const std::string& why) {
    result.status = LoadStatus::kParseError;
    result.message = path + ":" + std::to_string(line_number) + ": " + why;
    result.camera_to_world.clear();
    return result;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream header(line);
    long long a = 0, b = 0, c = 0;
    if (!(header >> a >> b >> c)) return fail("expected a header line \"i j k\"");
    Eigen::Matrix4d pose;
    for (int row = 0; row < 4; ++row) {
      if (!std::getline(in, line)) return fail("file ends inside a 4x4 matrix");
      ++line_number;
      std::istringstream values(line);
      for (int col = 0; col < 4; ++col) {
        double value = 0.0;
        if (!(values >> value) || !std::isfinite(value)) return fail("expected 4 finite numbers");
        pose(row, col) = value;
      }
    }
    result.camera_to_world.push_back(pose);
  }
  if (result.camera_to_world.empty()) {
    result.status = LoadStatus::kParseError;
    result.message = path + ": no poses";
  }
  return result;
}

}  // namespace swarmcare::perception
