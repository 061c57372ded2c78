// Eq 7 integrated exactly, with saturation.
#include "swarmcare/control/reference_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace swarmcare::control {
namespace {

const ReferenceModelParams kRef{2.0, 20.0, 2.5, 2.5, 20.0, 20.0};
const MotionLimits kLimits{0.8, 1.5, 24.0};

TEST(ReferenceModel, ConstantInputsGiveTheExactFirstOrderResponse) {
  ReferenceState s;
  const double torque = 1.0, force = 10.0, I = 0.2, M = 10.0;
  double t = 0.0;
  for (int i = 0; i < 50; ++i) {
    s = StepReferenceModel(s, torque, force, I, M, kRef, kLimits, 0.01);
    t += 0.01;
  }
  // φ̇_d → τ/C_φ = 0.5 with time constant I/C_φ = 0.1 s; v_d → F/C_v = 0.5 with M/C_v = 0.5 s.
  EXPECT_NEAR(s.turn_rate_radps, 0.5 * (1 - std::exp(-t / 0.1)), 1e-12);
  EXPECT_NEAR(s.speed_mps, 0.5 * (1 - std::exp(-t / 0.5)), 1e-12);
}

TEST(ReferenceModel, SaturatesToTheLimitsAndNeverReverses) {
  ReferenceState s;
  for (int i = 0; i < 1000; ++i) s = StepReferenceModel(s, 100.0, 1000.0, 0.2, 10.0, kRef, kLimits, 0.01);
  EXPECT_DOUBLE_EQ(s.speed_mps, 0.8);
  EXPECT_DOUBLE_EQ(s.turn_rate_radps, 1.5);
  for (int i = 0; i < 1000; ++i) s = StepReferenceModel(s, -100.0, -1000.0, 0.2, 10.0, kRef, kLimits, 0.01);
  EXPECT_DOUBLE_EQ(s.speed_mps, 0.0);
  EXPECT_DOUBLE_EQ(s.turn_rate_radps, -1.5);
}

}  // namespace
}  // namespace swarmcare::control
