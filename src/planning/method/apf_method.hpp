// The built-in avoidance methods, on the method interface
// (avoidance_method.hpp): the paper's field evaluated at the sensor (or the
// centre of mass, apf.evaluate_at), switched and read into a command by the
// supervisor's ApfSwitch (supervisor.hpp).
//   modified:     F_rt + F_rr, no attraction (the paper's method)
//   conventional: F_rt only (k_rr = 0), no attraction (the baseline that stalls)
//   khatib:       F_rt only plus the attraction k_att (q_g - q), always active
// With apf.lookahead_s > 0 (an extension) each tracked cluster is moved along
// its estimated velocity by the look-ahead before the forces are evaluated.
#pragma once

#include "planning/method/avoidance_method.hpp"

namespace apfsim::planning {

class ApfMethod : public AvoidanceMethod {
 public:
  enum class Variant { kModified, kConventional, kKhatib };
  explicit ApfMethod(Variant variant) : variant_(variant) {}

  Status reset(const MethodContext& context) override;
  MotionCommand command(const MethodObservation& obs) override;
  const ApfForces* apf_forces() const override { return &forces_; }

  // The parameters in use after reset (k_rr is 0 for conventional and khatib).
  const ApfParams& params() const { return params_; }

 private:
  const std::vector<PerceivedObstacle>& looked_ahead(const std::vector<PerceivedObstacle>& obstacles);

  Variant variant_;
  ApfParams params_;
  double lookahead_s_ = 0.0;
  bool at_sensor_ = true;
  std::vector<double> offsets_s_;
  ApfSwitch switch_;
  ApfForces forces_;
  std::vector<PerceivedObstacle> shifted_;  // work: the looked-ahead clusters
};

}  // namespace apfsim::planning
