// Nonlinear 6-DOF model of the box-hulled survey boat: rigid body with added mass, Coriolis and
// centripetal terms (Kirchhoff form, energy conserving), linear plus quadratic damping relative
// to the current, hydrostatics integrated over a grid of hull-bottom columns against the local
// water elevation (no small-angle linearisation), windage, and thrusters with first-order lag
// and saturation. Frames: map ENU, base_link FLU at the centre of gravity (CoG).
//
// This is deliberately not the estimators' linear Fossen model (paper Eq. 1-4, Table 1): the
// simulated truth must be independent of the model under test.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "asv_simulation/wave_field.h"

namespace asv_simulation {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct ThrusterParameters {
  std::string name;                                           // e.g. "port"
  Eigen::Vector3d position_base_m = Eigen::Vector3d::Zero();  // from the CoG, base_link [m]
  Eigen::Vector3d direction_base = Eigen::Vector3d::UnitX();  // unit thrust axis, base_link
  double time_constant_s = 0.3;                               // first-order lag [s]
  double min_thrust_n = -30.0;                                // saturation [N]
  double max_thrust_n = 60.0;                                 // saturation [N]
};

/// Which equations of motion the simulator integrates. kLinearFossen is a TEST-ONLY mode: the
/// boat then IS the paper's linear model (Eq. 1-4), written here independently of the
/// estimators, so that model identification can be checked against known parameters.
enum class VesselModel { kNonlinear, kLinearFossen };

/// Parameters of the linear Fossen model (paper Table 1 layout); the mass is
/// VesselParameters::mass_kg. Its equilibrium is the CoG at map z = 0, level; waves, wind and
/// current are ignored.
struct LinearFossenParameters {
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(5.0, 2.0, 190.0);  // I_phi, I_theta, I_psi
  // D_x, D_y, D_z [kg/s], D_phi, D_theta, D_psi [kg m^2/s]
  Vector6d damping = (Vector6d() << 80.0, 1000.0, 900.0, 0.5, 0.5, 200.0).finished();
  // G_z [kg/s^2] on the CoG height, G_phi, G_theta [kg m^2/s^2] on NED roll and pitch.
  Eigen::Vector3d restoring = Eigen::Vector3d(600.0, 70.0, 70.0);
};

struct VesselParameters {
  VesselModel model = VesselModel::kNonlinear;
  LinearFossenParameters linear_fossen;  // used only when model == kLinearFossen
  double mass_kg = 155.0;
  double hull_length_m = 2.5, hull_beam_m = 1.8, hull_height_m = 0.9;  // box hull [m]
  // CoG relative to the centre of the hull's bottom face, FLU [m] (z = height above keel).
  Eigen::Vector3d cog_from_keel_center_m = Eigen::Vector3d(0.0, 0.0, 0.3);
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(45.0, 80.0, 110.0);  // about the CoG, principal
  Vector6d added_mass = Vector6d::Zero();         // [kg, kg, kg, kg m^2, kg m^2, kg m^2]
  Vector6d linear_damping = Vector6d::Zero();     // [kg/s x3, kg m^2/s x3]
  Vector6d quadratic_damping = Vector6d::Zero();  // [kg/m x3, kg m^2 x3]
  int columns_along = 8, columns_across = 6;      // hydrostatic grid on the hull bottom [-]
  // The hydrostatic pressure rho g (eta - z) under a sloped surface also pushes on the hull's
  // sides: -rho g V grad(eta) horizontally at each wetted column's centre. Without it the wave
  // slope rolls the hull with m g BM alpha instead of m g GM alpha, 14 times too hard for the
  // tender hull of ship_swell.yaml (17.6 instead of 1.6 deg RMS of roll); the stiff small boat
  // (BM ~ GM) barely notices, and its scenarios keep it off so that their bags stay as they were.
  bool wave_slope_force = false;
  double water_density_kgpm3 = 1000.0;
  double gravity_mps2 = 9.81;
  // Windage: drag on the above-water body, applied at the centre of effort.
  double air_density_kgpm3 = 1.225;
  double frontal_area_m2 = 1.2, lateral_area_m2 = 2.0;
  double drag_coefficient_longitudinal = 0.8, drag_coefficient_lateral = 1.0;
  Eigen::Vector3d wind_center_of_effort_base_m = Eigen::Vector3d(0.0, 0.0, 0.4);
  std::vector<ThrusterParameters> thrusters;

  /// Draft of the flat-water equilibrium, m / (rho L B) [m].
  double equilibriumDraft() const {
    return mass_kg / (water_density_kgpm3 * hull_length_m * hull_beam_m);
  }
  /// Height of the CoG above the mean water line at equilibrium [m].
  double equilibriumCogHeight() const { return cog_from_keel_center_m.z() - equilibriumDraft(); }
};

struct VesselState {
  Eigen::Vector3d position_map_m = Eigen::Vector3d::Zero();  // CoG in map (ENU) [m]
  Eigen::Quaterniond orientation_map_base = Eigen::Quaterniond::Identity();
  Eigen::Vector3d linear_velocity_base_mps = Eigen::Vector3d::Zero();  // of the CoG
  Eigen::Vector3d angular_velocity_base_radps = Eigen::Vector3d::Zero();
  std::vector<double> thrust_n;  // produced thrust of each thruster after its lag [N]
};

/// Everything outside the hull during one integration step (held constant over the step,
/// except the water surface which is extrapolated linearly in time and space).
struct StepInputs {
  const std::vector<WaterSurfaceSample>* water = nullptr;  // nullptr: flat water at z = 0
  Eigen::Vector3d current_map_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d wind_map_mps = Eigen::Vector3d::Zero();  // air velocity, horizontal
  std::vector<double> thrust_command_n;                    // before saturation [N]
};

struct StateDerivative {
  Eigen::Vector3d position_rate_map_mps = Eigen::Vector3d::Zero();
  Eigen::Vector4d orientation_rate = Eigen::Vector4d::Zero();  // (w, x, y, z) per second
  Eigen::Vector3d linear_acceleration_base_mps2 = Eigen::Vector3d::Zero();  // d/dt of velocity
  Eigen::Vector3d angular_acceleration_base_radps2 = Eigen::Vector3d::Zero();
};

class VesselDynamics {
 public:
  explicit VesselDynamics(const VesselParameters& parameters);

  const VesselParameters& parameters() const { return parameters_; }
  /// Flat-water equilibrium: level, at rest, CoG at equilibriumCogHeight() above the water.
  VesselState restingState(const Eigen::Vector2d& position_map_m, double enu_yaw_rad) const;

  /// Rate of the state `stage_offset_s` seconds into the current step (thrust follows its lag
  /// analytically from `state.thrust_n` towards the saturated command).
  StateDerivative derivative(const VesselState& state, const StepInputs& inputs,
                             double stage_offset_s) const;
  /// Fixed-step RK4; `first_stage` may pass derivative(state, inputs, 0) when already computed.
  void step(const StepInputs& inputs, double dt_s, VesselState* state,
            const StateDerivative* first_stage = nullptr) const;

  /// Column centres on the hull bottom in base_link [m], row-major along x then y.
  const std::vector<Eigen::Vector3d>& bottomColumns() const { return columns_base_m_; }
  /// Column spacing in base_link [m].
  double columnSpacingAlong() const { return column_spacing_along_m_; }
  double columnSpacingAcross() const { return column_spacing_across_m_; }

  /// Kinetic (with added mass) plus gravitational plus hydrostatic potential energy in flat
  /// water [J]; with waves, wind, current and thrust off it can only decrease.
  double mechanicalEnergy(const VesselState& state) const;
  /// Submerged volume [m^3] in flat water.
  double submergedVolume(const VesselState& state) const;
  /// Thrust of thruster `index` after `elapsed_s` of its lag towards the saturated command [N].
  double laggedThrust(std::size_t index, double thrust_start_n, double command_n,
                      double elapsed_s) const;
  double saturate(std::size_t index, double command_n) const;

 private:
  struct Wrench {
    Eigen::Vector3d force_base = Eigen::Vector3d::Zero();
    Eigen::Vector3d moment_base = Eigen::Vector3d::Zero();
  };
  StateDerivative linearFossenDerivative(const VesselState& state, const StepInputs& inputs,
                                         double stage_offset_s) const;
  Wrench hydrostatics(const Eigen::Vector3d& position_map_m, const Eigen::Matrix3d& rotation,
                      const StepInputs& inputs, double stage_offset_s) const;

  VesselParameters parameters_;
  std::vector<Eigen::Vector3d> columns_base_m_;
  double column_area_m2_ = 0.0;
  double column_spacing_along_m_ = 0.0, column_spacing_across_m_ = 0.0;
  Eigen::Vector3d mass_linear_kg_, mass_angular_kgm2_;  // rigid body + added
};

}  // namespace asv_simulation
