// The complete control step in closed loop with the plant (eq 1-4), at 100 Hz.
#include "swarmcare/control/controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "swarmcare/dynamics/plant.h"

namespace swarmcare::control {
namespace {

constexpr double kFar = std::numeric_limits<double>::infinity();

ControllerParams Params() {
  ControllerParams p;
  p.body = {10.0, 0.2, 0.14, 0.05, 0.005, 0.05, 0.5};
  p.proximity = PaperProximityLayout(0.14);
  return p;
}

// Closed loop: controller at 100 Hz, plant RK4 at 1 kHz.
struct Loop {
  explicit Loop(const ControllerParams& p) : params(p), controller(p) {}
  ControlOutputs Step(ControlInputs in, ControlMode mode) {
    in.pose = {plant.x_m, plant.y_m, plant.heading_rad};
    in.measured_wheel_rates = {plant.wheel_rate_right_radps, plant.wheel_rate_left_radps};
    const ControlOutputs out = controller.Step(in, mode);
    for (int i = 0; i < 10; ++i) plant = dynamics::StepPlant(plant, out.voltages, params.body, 0.001);
    return out;
  }
  double Speed() const {
    return dynamics::BodyVelocityFromWheels(plant.wheel_rate_right_radps, plant.wheel_rate_left_radps,
                                            params.body).speed_mps;
  }
  ControllerParams params;
  Controller controller;
  dynamics::PlantState plant;
};

ControlInputs Clear() {
  ControlInputs in;
  in.obstacle_distance_m = {kFar, kFar, kFar, kFar};
  return in;
}

TEST(Controller, FollowsATargetWalkingStraightIntoItsSlot) {
  Loop loop(Params());
  for (int k = 0; k < 3000; ++k) {  // 30 s
    const double t = k * 0.01;
    const Pose2D person{1.5 + 0.5 * t, 0.0, 0.0};
    ControlInputs in = Clear();
    in.target = {SlotBehind(person, 1.0), 0.0, 0.5};
    loop.Step(in, ControlMode::kFollow);
  }
  const double t = 30.0;
  const Vec2 slot = SlotBehind({1.5 + 0.5 * t, 0.0, 0.0}, 1.0);
  EXPECT_NEAR(loop.plant.x_m, slot.x, 0.05);
  EXPECT_NEAR(loop.plant.y_m, 0.0, 1e-6);
  EXPECT_NEAR(loop.Speed(), 0.5, 0.01);
}

TEST(Controller, ObstacleOnTheRightTurnsTheRobotLeft) {
  Loop loop(Params());
  for (int k = 0; k < 100; ++k) {
    ControlInputs in = Clear();
    in.obstacle_distance_m[0] = 0.25;  // right side sensor
    in.target = {{loop.plant.x_m + 2.0, 0.0}, 0.0, 0.5};  // straight ahead
    loop.Step(in, ControlMode::kFollow);
  }
  EXPECT_GT(loop.plant.heading_rad, 0.05);
}

TEST(Controller, AnApproachingObstacleBrakes) {
  Loop approaching(Params()), calm(Params());
  for (int k = 0; k < 300; ++k) {
    ControlInputs in = Clear();
    in.target = {{calm.plant.x_m + 3.0, 0.0}, 0.0, 0.8};
    calm.Step(in, ControlMode::kFollow);
    in.target = {{approaching.plant.x_m + 3.0, 0.0}, 0.0, 0.8};
    if (k >= 150) in.approach_rate_mps = {-1.0, -1.0};  // something comes at the robot
    approaching.Step(in, ControlMode::kFollow);
  }
  EXPECT_LT(approaching.Speed(), calm.Speed() - 0.3);
}

TEST(Controller, AForwardSpeedCapHoldsTheReferenceSpeedAndLeavesTurningAlone) {
  Loop capped(Params());
  for (int k = 0; k < 500; ++k) {
    ControlInputs in = Clear();
    in.target = {{capped.plant.x_m + 3.0, 1.0}, 0.0, 0.8};  // ahead and to the left
    in.max_forward_speed_mps = 0.3;
    const ControlOutputs out = capped.Step(in, ControlMode::kFollow);
    ASSERT_LE(out.reference.speed_mps, 0.3) << "step " << k;
  }
  EXPECT_NEAR(capped.Speed(), 0.3, 0.02);
  EXPECT_GT(capped.plant.heading_rad, 0.05);  // it still turned towards the target
  // A cap of zero: it turns on the spot, no forward speed.
  Loop held(Params());
  for (int k = 0; k < 200; ++k) {
    ControlInputs in = Clear();
    in.target = {{held.plant.x_m, held.plant.y_m + 2.0}, 0.0, 0.5};  // to the left
    in.max_forward_speed_mps = 0.0;
    held.Step(in, ControlMode::kFollow);
  }
  EXPECT_LT(std::hypot(held.plant.x_m, held.plant.y_m), 0.01);
  EXPECT_GT(held.plant.heading_rad, 0.5);
}

TEST(Controller, ProtectiveStopReachesStandstillWithin500ms) {
  Loop loop(Params());
  for (int k = 0; k < 1000; ++k) {
    ControlInputs in = Clear();
    in.target = {{loop.plant.x_m + 3.0, 0.0}, 0.0, 0.8};
    loop.Step(in, ControlMode::kFollow);
  }
  ASSERT_GT(loop.Speed(), 0.7);
  int steps = 0;
  while (std::abs(loop.Speed()) > 0.01 && steps < 100) {
    loop.Step(Clear(), ControlMode::kProtectiveStop);
    ++steps;
  }
  EXPECT_LE(steps * 0.01, 0.5) << "standstill took " << steps * 10 << " ms";
  EXPECT_DOUBLE_EQ(loop.controller.reference().speed_mps, 0.0);
}

// A protective stop brakes and never backs the robot up (h_family seed 223, 7.55 s: the PI run to
// a zero reference braked 0.65 m/s to -0.025 m/s within 50 ms, its integral wound up against the
// motion, and the robot backed into a passer-by walking up behind it). It stops about as fast as
// the PI did, holds still, and drives off again without a backward lurch.
TEST(Controller, AProtectiveStopBrakesWithoutBackingUpAndDrivesOffCleanly) {
  for (const double speed : {0.3, 0.65, 0.8}) {
    Loop loop(Params());
    for (int k = 0; k < 1000; ++k) {
      ControlInputs in = Clear();
      in.target = {{loop.plant.x_m + 3.0, 0.0}, 0.0, speed};
      loop.Step(in, ControlMode::kFollow);
    }
    ASSERT_GT(loop.Speed(), speed - 0.05);
    double slowest_rim_mps = 0.0;
    int steps_to_standstill = -1;
    for (int k = 0; k < 100; ++k) {
      loop.Step(Clear(), ControlMode::kProtectiveStop);
      slowest_rim_mps = std::min({slowest_rim_mps, loop.plant.wheel_rate_right_radps * loop.params.body.wheel_radius_m,
                                  loop.plant.wheel_rate_left_radps * loop.params.body.wheel_radius_m});
      if (steps_to_standstill < 0 && std::abs(loop.Speed()) <= 0.01) steps_to_standstill = k + 1;
    }
    std::printf("from %.2f m/s: standstill after %d ms, slowest rim %.4f m/s\n", speed, steps_to_standstill * 10,
                slowest_rim_mps);
    EXPECT_GE(slowest_rim_mps, -0.002) << "it backed up, from " << speed << " m/s";
    EXPECT_GT(steps_to_standstill, 0) << "from " << speed << " m/s";
    EXPECT_LE(steps_to_standstill * 0.01, 0.2) << "from " << speed << " m/s";
    EXPECT_LT(std::abs(loop.Speed()), 0.002) << "it did not hold still, from " << speed << " m/s";
    const double stopped_x = loop.plant.x_m;
    double least_x = stopped_x;
    for (int k = 0; k < 100; ++k) {
      ControlInputs in = Clear();
      in.target = {{loop.plant.x_m + 3.0, 0.0}, 0.0, speed};
      loop.Step(in, ControlMode::kFollow);
      least_x = std::min(least_x, loop.plant.x_m);
    }
    std::printf("  driving off: least x %.4f m behind the stop, speed after 1 s %.3f m/s\n", stopped_x - least_x,
                loop.Speed());
    EXPECT_LT(stopped_x - least_x, 0.002) << "it backed up on driving off, from " << speed << " m/s";
    EXPECT_GT(loop.Speed(), 0.2) << "from " << speed << " m/s";
  }
}

}  // namespace
}  // namespace swarmcare::control

namespace swarmcare::control {
namespace {

TEST(Controller, NonFiniteInputsNeverReachTheIntegrators) {
  Controller controller(Params());
  ControlInputs in = Clear();
  in.target = {{2.0, 0.0}, 0.0, 0.5};
  in.approach_rate_mps = {std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::infinity()};
  ControlOutputs out = controller.Step(in, ControlMode::kFollow);
  EXPECT_TRUE(std::isfinite(out.voltages.left_v) && std::isfinite(out.voltages.right_v));
  in.measured_wheel_rates.left_radps = std::numeric_limits<double>::quiet_NaN();
  out = controller.Step(in, ControlMode::kFollow);
  EXPECT_EQ(out.voltages.left_v, 0.0);
  EXPECT_EQ(out.voltages.right_v, 0.0);
  in = Clear();
  in.target = {{2.0, 0.0}, 0.0, 0.5};
  out = controller.Step(in, ControlMode::kFollow);
  EXPECT_TRUE(std::isfinite(out.voltages.left_v));
  EXPECT_GT(out.voltages.left_v, 0.0);  // drives again, from a clean state
}

}  // namespace
}  // namespace swarmcare::control
