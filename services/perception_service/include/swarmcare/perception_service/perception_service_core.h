// The perception service's core: one robot's Kinect depth frames → obstacle scans, through
// libs/perception (the same code real and recorded frames take), wired to topics through the
// transport::Bus interface (DDS in services/perception_service/src/main.cc; in-process in tests
// and the batch runner).
//
// Topics (team partition): reads DepthFrame and WheelEncoders (its own robot_id only; encoders
// give the ego-motion for the compensated approach rates); writes ObstacleScan — one per frame,
// with the frame's stamp and sim_tick. A frame the perception rejects (wrong size for its
// intrinsics, NaN intrinsics, all invalid, non-monotonic stamp) still yields a scan, with every
// sector "no data": the robot node then has no Kinect obstacle data for that frame instead of an
// old value, and lockstep goes on. Rejections are counted per reason.
// Lockstep (services/common lockstep.h): a frame of tick k is processed with the encoder sample
// of tick k, so the result does not depend on arrival order.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>

#include "swarmcare/dynamics/plant.h"
#include "swarmcare/msgs/messages.h"
#include "swarmcare/perception/depth_processor.h"
#include "swarmcare/transport/bus.h"

namespace swarmcare::perception_service {

struct ServiceSettings {
  std::uint32_t team_id = 0;
  std::uint32_t robot_id = 1;
  CameraMount mount{0.1, 0.0, 0.45, 0.0, 0.1745};  // world::PaperKinectMount(): 10° down
  perception::PerceptionSettings perception;
  dynamics::BodyParams body;  // wheel radius and half-track for the ego-motion (eq 3)
  bool lockstep = false;
};

struct ServiceCounters {
  std::uint64_t frames = 0;
  std::uint64_t scans_published = 0;
  std::array<std::uint64_t, 8> rejected_by_error{};  // indexed by perception::FrameError
  std::uint64_t frames_without_ego_motion = 0;
};

msgs::ObstacleScan ToScan(const perception::PerceptionResult& result, const msgs::DepthFrame& frame,
                          const perception::PerceptionSettings& settings);

class PerceptionServiceCore {
 public:
  // @throws std::invalid_argument naming the field when the perception settings are invalid.
  PerceptionServiceCore(transport::Bus& bus, const ServiceSettings& settings);

  // Processes what arrived; returns the number of frames processed. In lockstep a frame waits
  // until the encoder sample of its tick is there.
  int Poll();

  // Lockstep: true when the frame of `tick` has been answered.
  bool Answered(std::uint64_t tick) const { return last_answered_tick_ >= tick; }

  // Lockstep: frames received but still waiting for their tick's encoder sample.
  bool HasWaitingFrames() const { return !waiting_.empty(); }
  transport::ReaderBase* frames() { return frame_reader_.get(); }
  // Lockstep start-up: scans are volatile; before the first frame is answered the robot node's
  // scan reader must be matched. False after timeout.
  bool WaitForRobotNode(transport::Duration timeout) { return scan_writer_->WaitForReaders(1, timeout); }
  transport::ReaderBase* encoders() { return encoder_reader_.get(); }
  const ServiceCounters& counters() const { return counters_; }
  const perception::PerceptionResult& last_result() const { return result_; }

 private:
  void Process(msgs::DepthFrame& frame, const perception::EgoMotion& ego);

  ServiceSettings settings_;
  perception::DepthSectorProcessor processor_;
  std::unique_ptr<transport::Reader<msgs::DepthFrame>> frame_reader_;
  std::unique_ptr<transport::Reader<msgs::WheelEncoders>> encoder_reader_;
  std::unique_ptr<transport::Writer<msgs::ObstacleScan>> scan_writer_;
  std::map<std::uint64_t, perception::EgoMotion> ego_by_tick_;  // lockstep
  perception::EgoMotion latest_ego_;
  std::vector<msgs::DepthFrame> waiting_;  // lockstep: frames waiting for their encoder sample
  std::uint64_t last_answered_tick_ = 0;
  perception::PerceptionResult result_;
  DepthFrame frame_;  // reused buffer
  ServiceCounters counters_;
};

}  // namespace swarmcare::perception_service
