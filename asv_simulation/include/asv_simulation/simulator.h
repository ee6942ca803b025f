// The mission loop: autopilot, environment, vessel dynamics and sensors in fixed steps.
#pragma once

#include <memory>
#include <vector>

#include "asv_simulation/environment.h"
#include "asv_simulation/laser_model.h"
#include "asv_simulation/mission.h"
#include "asv_simulation/samples.h"
#include "asv_simulation/scenario.h"
#include "asv_simulation/sensor_models.h"
#include "asv_simulation/vessel_dynamics.h"
#include "asv_simulation/wave_field.h"

namespace asv_simulation {

class Simulator {
 public:
  explicit Simulator(const Scenario& scenario);

  /// Advances by one integration step; the first step also emits the static transforms.
  void step(SampleSink* sink);
  /// Advances by `duration_s` (rounded to whole steps).
  void run(double duration_s, SampleSink* sink);

  double time() const { return static_cast<double>(step_index_) * scenario_.integration_step_s; }
  const VesselState& state() const { return state_; }
  const VesselDynamics& dynamics() const { return dynamics_; }
  const WaveField& waves() const { return waves_; }
  const Scenario& scenario() const { return scenario_; }
  /// Horizontal distance travelled by the CoG [m].
  double trueDistance() const { return distance_m_; }
  double meanGpsHorizontalError() const { return gps_ ? gps_->meanHorizontalError() : 0.0; }
  std::string activeSegment() const { return controller_.activeSegment(); }

 private:
  Scenario scenario_;
  VesselDynamics dynamics_;
  WaveField waves_;
  WindModel wind_;
  MissionController controller_;
  VesselState state_;
  std::vector<double> thrust_command_n_;
  std::vector<std::unique_ptr<SensorModel>> sensors_;
  GpsModel* gps_ = nullptr;
  std::unique_ptr<LaserModel> laser_;
  TruthSnapshot previous_truth_;
  std::vector<WaterSurfaceSample> water_;
  long step_index_ = 0;
  long next_control_step_ = 0;
  long control_period_steps_ = 1;
  double distance_m_ = 0.0;
};

}  // namespace asv_simulation
