#include "asv_simulation/vessel_dynamics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asv_simulation {
namespace {

using State13 = Eigen::Matrix<double, 13, 1>;

// Below this cosine between body z and world z the hull is on its beam ends; columns would be
// infinitely long, so their length is capped through this floor (never reached in service).
constexpr double kMinTiltCosine = 0.2;

State13 pack(const VesselState& s) {
  State13 x;
  x << s.position_map_m, s.orientation_map_base.w(), s.orientation_map_base.x(),
      s.orientation_map_base.y(), s.orientation_map_base.z(), s.linear_velocity_base_mps,
      s.angular_velocity_base_radps;
  return x;
}

void unpack(const State13& x, VesselState* s) {
  s->position_map_m = x.segment<3>(0);
  s->orientation_map_base = Eigen::Quaterniond(x(3), x(4), x(5), x(6)).normalized();
  s->linear_velocity_base_mps = x.segment<3>(7);
  s->angular_velocity_base_radps = x.segment<3>(10);
}

State13 toVector(const StateDerivative& d) {
  State13 x;
  x << d.position_rate_map_mps, d.orientation_rate, d.linear_acceleration_base_mps2,
      d.angular_acceleration_base_radps2;
  return x;
}

}  // namespace

VesselDynamics::VesselDynamics(const VesselParameters& p) : parameters_(p) {
  if (!(p.mass_kg > 0.0 && p.hull_length_m > 0.0 && p.hull_beam_m > 0.0 && p.hull_height_m > 0.0 &&
        p.columns_along > 0 && p.columns_across > 0 && p.water_density_kgpm3 > 0.0 &&
        (p.inertia_kgm2.array() > 0.0).all() && (p.added_mass.array() >= 0.0).all())) {
    throw std::invalid_argument("VesselDynamics: non-physical vessel parameters");
  }
  if (p.model == VesselModel::kLinearFossen &&
      !((p.linear_fossen.inertia_kgm2.array() > 0.0).all() &&
        (p.linear_fossen.damping.array() >= 0.0).all() &&
        (p.linear_fossen.restoring.array() >= 0.0).all())) {
    throw std::invalid_argument("VesselDynamics: non-physical linear Fossen parameters");
  }
  if (p.equilibriumDraft() >= p.hull_height_m) {
    throw std::invalid_argument("VesselDynamics: the hull cannot float this mass");
  }
  column_spacing_along_m_ = p.hull_length_m / p.columns_along;
  column_spacing_across_m_ = p.hull_beam_m / p.columns_across;
  column_area_m2_ = column_spacing_along_m_ * column_spacing_across_m_;
  const Eigen::Vector3d keel_center_base = -p.cog_from_keel_center_m;
  for (int i = 0; i < p.columns_along; ++i) {
    for (int j = 0; j < p.columns_across; ++j) {
      columns_base_m_.push_back(
          keel_center_base +
          Eigen::Vector3d(-0.5 * p.hull_length_m + (i + 0.5) * column_spacing_along_m_,
                          -0.5 * p.hull_beam_m + (j + 0.5) * column_spacing_across_m_, 0.0));
    }
  }
  mass_linear_kg_ = Eigen::Vector3d::Constant(p.mass_kg) + p.added_mass.head<3>();
  mass_angular_kgm2_ = p.inertia_kgm2 + p.added_mass.tail<3>();
}

VesselState VesselDynamics::restingState(const Eigen::Vector2d& position_map_m,
                                         double enu_yaw_rad) const {
  VesselState s;
  const double cog_height_m =
      parameters_.model == VesselModel::kLinearFossen ? 0.0 : parameters_.equilibriumCogHeight();
  s.position_map_m << position_map_m, cog_height_m;
  s.orientation_map_base =
      Eigen::Quaterniond(Eigen::AngleAxisd(enu_yaw_rad, Eigen::Vector3d::UnitZ()));
  s.thrust_n.assign(parameters_.thrusters.size(), 0.0);
  return s;
}

double VesselDynamics::saturate(std::size_t index, double command_n) const {
  const ThrusterParameters& t = parameters_.thrusters[index];
  if (!std::isfinite(command_n)) return 0.0;
  return std::min(t.max_thrust_n, std::max(t.min_thrust_n, command_n));
}

double VesselDynamics::laggedThrust(std::size_t index, double thrust_start_n, double command_n,
                                    double elapsed_s) const {
  const double target = saturate(index, command_n);
  const double tau = parameters_.thrusters[index].time_constant_s;
  if (tau <= 0.0) return target;
  return target + (thrust_start_n - target) * std::exp(-elapsed_s / tau);
}

VesselDynamics::Wrench VesselDynamics::hydrostatics(const Eigen::Vector3d& position,
                                                    const Eigen::Matrix3d& rotation,
                                                    const StepInputs& inputs,
                                                    double stage_offset_s) const {
  Wrench w;
  const double tilt_cosine = std::max(kMinTiltCosine, rotation(2, 2));
  const double weight_per_length =
      parameters_.water_density_kgpm3 * parameters_.gravity_mps2 * column_area_m2_;
  Eigen::Vector3d force_map = Eigen::Vector3d::Zero();
  const bool has_water = inputs.water != nullptr && inputs.water->size() == columns_base_m_.size();
  for (std::size_t c = 0; c < columns_base_m_.size(); ++c) {
    const Eigen::Vector3d bottom_map = position + rotation * columns_base_m_[c];
    double water_level = 0.0;
    if (has_water) {
      const WaterSurfaceSample& s = (*inputs.water)[c];
      water_level = s.elevation_m + s.elevation_rate_mps * stage_offset_s +
                    s.slope.dot(bottom_map.head<2>() - s.position_map_m);
    }
    // Each column is a filament along body z: its wetted length is exact for a thin column and
    // its buoyancy acts at the middle of that length, which makes the field conservative.
    const double wetted_length = std::min(
        parameters_.hull_height_m, std::max(0.0, (water_level - bottom_map.z()) / tilt_cosine));
    if (wetted_length <= 0.0) continue;
    const double buoyancy_n = weight_per_length * wetted_length;
    const Eigen::Vector3d force_base = rotation.row(2).transpose() * buoyancy_n;
    const Eigen::Vector3d application_base =
        columns_base_m_[c] + Eigen::Vector3d(0.0, 0.0, 0.5 * wetted_length);
    w.moment_base += application_base.cross(force_base);
    force_map.z() += buoyancy_n;
    if (parameters_.wave_slope_force && has_water) {
      // -grad p over the column's volume A l: the gradient is uniform along the column, so the
      // force acts at its middle, like the buoyancy.
      const Eigen::Vector2d& slope = (*inputs.water)[c].slope;
      const Eigen::Vector3d slope_force_map(-buoyancy_n * slope.x(), -buoyancy_n * slope.y(), 0.0);
      w.moment_base += application_base.cross(rotation.transpose() * slope_force_map);
      force_map.head<2>() += slope_force_map.head<2>();
    }
  }
  w.force_base = rotation.transpose() * force_map;
  return w;
}

StateDerivative VesselDynamics::linearFossenDerivative(const VesselState& state,
                                                       const StepInputs& inputs,
                                                       double stage_offset_s) const {
  const VesselParameters& p = parameters_;
  const LinearFossenParameters& lf = p.linear_fossen;
  const Eigen::Matrix3d rotation = state.orientation_map_base.toRotationMatrix();
  // The paper writes the model in NED/FRD; R_ned_frd = P R_enu_flu F with the axis maps P
  // (ENU<->NED) and F (FLU<->FRD). F is a proper rotation (pi about x), so the inertial,
  // Coriolis and damping terms keep their form in FLU; only the restoring terms need the NED
  // roll and pitch.
  Eigen::Matrix3d enu_from_ned;
  enu_from_ned << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Eigen::Matrix3d flu_from_frd = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  const Eigen::Matrix3d r_ned_frd = enu_from_ned * rotation * flu_from_frd;
  const double roll_ned = std::atan2(r_ned_frd(2, 1), r_ned_frd(2, 2));
  const double pitch_ned = -std::asin(std::max(-1.0, std::min(1.0, r_ned_frd(2, 0))));
  const double down_m = -state.position_map_m.z();
  // Restoring terms of Eq. 4 in FRD, then back to FLU.
  const Eigen::Vector3d restoring_force_frd(0.0, 0.0, lf.restoring.x() * down_m);
  const Eigen::Vector3d restoring_moment_frd(lf.restoring.y() * roll_ned,
                                             lf.restoring.z() * pitch_ned, 0.0);

  Eigen::Vector3d force_base = -flu_from_frd * restoring_force_frd;
  Eigen::Vector3d moment_base = -flu_from_frd * restoring_moment_frd;
  for (std::size_t i = 0; i < p.thrusters.size(); ++i) {
    const double start = i < state.thrust_n.size() ? state.thrust_n[i] : 0.0;
    const double command = i < inputs.thrust_command_n.size() ? inputs.thrust_command_n[i] : 0.0;
    const Eigen::Vector3d f =
        p.thrusters[i].direction_base * laggedThrust(i, start, command, stage_offset_s);
    force_base += f;
    moment_base += p.thrusters[i].position_base_m.cross(f);
  }
  const Eigen::Vector3d& v = state.linear_velocity_base_mps;
  const Eigen::Vector3d& omega = state.angular_velocity_base_radps;
  // Eq. 2-3: M nu_dot + C(nu) nu + D nu + G eta = tau with M = diag(m, m, m, I), C(nu) nu =
  // [m omega x v; omega x (I omega)].
  StateDerivative d;
  d.linear_acceleration_base_mps2 =
      (force_base - p.mass_kg * omega.cross(v) - lf.damping.head<3>().cwiseProduct(v)) / p.mass_kg;
  d.angular_acceleration_base_radps2 =
      (moment_base - omega.cross(lf.inertia_kgm2.cwiseProduct(omega)) -
       lf.damping.tail<3>().cwiseProduct(omega))
          .cwiseQuotient(lf.inertia_kgm2);
  d.position_rate_map_mps = rotation * v;
  const Eigen::Quaterniond& q = state.orientation_map_base;
  const Eigen::Quaterniond q_dot = q * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  d.orientation_rate << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();
  return d;
}

StateDerivative VesselDynamics::derivative(const VesselState& state, const StepInputs& inputs,
                                           double stage_offset_s) const {
  if (parameters_.model == VesselModel::kLinearFossen) {
    return linearFossenDerivative(state, inputs, stage_offset_s);
  }
  const VesselParameters& p = parameters_;
  const Eigen::Matrix3d rotation = state.orientation_map_base.toRotationMatrix();
  const Eigen::Vector3d& v = state.linear_velocity_base_mps;
  const Eigen::Vector3d& omega = state.angular_velocity_base_radps;

  Wrench total = hydrostatics(state.position_map_m, rotation, inputs, stage_offset_s);
  total.force_base += rotation.transpose() * Eigen::Vector3d(0.0, 0.0, -p.mass_kg * p.gravity_mps2);

  // Damping acts on the velocity through the water, not over ground.
  const Eigen::Vector3d v_rel = v - rotation.transpose() * inputs.current_map_mps;
  Vector6d nu_rel;
  nu_rel << v_rel, omega;
  const Vector6d damping =
      -(p.linear_damping.array() + p.quadratic_damping.array() * nu_rel.array().abs()) *
      nu_rel.array();
  total.force_base += damping.head<3>();
  total.moment_base += damping.tail<3>();

  // Windage from the apparent wind (air velocity relative to the boat) in the horizontal plane.
  Eigen::Vector3d apparent_wind_map = inputs.wind_map_mps - rotation * v;
  apparent_wind_map.z() = 0.0;
  const Eigen::Vector3d apparent_wind_base = rotation.transpose() * apparent_wind_map;
  const double apparent_speed = apparent_wind_base.head<2>().norm();
  const Eigen::Vector3d wind_force_base(
      0.5 * p.air_density_kgpm3 * p.drag_coefficient_longitudinal * p.frontal_area_m2 *
          apparent_speed * apparent_wind_base.x(),
      0.5 * p.air_density_kgpm3 * p.drag_coefficient_lateral * p.lateral_area_m2 * apparent_speed *
          apparent_wind_base.y(),
      0.0);
  total.force_base += wind_force_base;
  total.moment_base += p.wind_center_of_effort_base_m.cross(wind_force_base);

  for (std::size_t i = 0; i < p.thrusters.size(); ++i) {
    const double start = i < state.thrust_n.size() ? state.thrust_n[i] : 0.0;
    const double command = i < inputs.thrust_command_n.size() ? inputs.thrust_command_n[i] : 0.0;
    const Eigen::Vector3d f =
        p.thrusters[i].direction_base * laggedThrust(i, start, command, stage_offset_s);
    total.force_base += f;
    total.moment_base += p.thrusters[i].position_base_m.cross(f);
  }

  // Kirchhoff equations: the rigid-body part with the velocity over ground, the added-mass
  // part with the velocity through the water. Their Coriolis terms do no work.
  const Eigen::Vector3d momentum_rigid = p.mass_kg * v;
  const Eigen::Vector3d momentum_added = p.added_mass.head<3>().cwiseProduct(v_rel);
  const Eigen::Vector3d angular_momentum = mass_angular_kgm2_.cwiseProduct(omega);
  StateDerivative d;
  d.linear_acceleration_base_mps2 =
      (total.force_base - omega.cross(momentum_rigid + momentum_added))
          .cwiseQuotient(mass_linear_kg_);
  d.angular_acceleration_base_radps2 =
      (total.moment_base - omega.cross(angular_momentum) - v_rel.cross(momentum_added))
          .cwiseQuotient(mass_angular_kgm2_);
  d.position_rate_map_mps = rotation * v;
  const Eigen::Quaterniond& q = state.orientation_map_base;
  const Eigen::Quaterniond q_dot = q * Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z());
  d.orientation_rate << 0.5 * q_dot.w(), 0.5 * q_dot.x(), 0.5 * q_dot.y(), 0.5 * q_dot.z();
  return d;
}

void VesselDynamics::step(const StepInputs& inputs, double dt_s, VesselState* state,
                          const StateDerivative* first_stage) const {
  const State13 x0 = pack(*state);
  VesselState stage = *state;
  const State13 k1 = toVector(first_stage ? *first_stage : derivative(*state, inputs, 0.0));
  unpack(x0 + 0.5 * dt_s * k1, &stage);
  const State13 k2 = toVector(derivative(stage, inputs, 0.5 * dt_s));
  unpack(x0 + 0.5 * dt_s * k2, &stage);
  const State13 k3 = toVector(derivative(stage, inputs, 0.5 * dt_s));
  unpack(x0 + dt_s * k3, &stage);
  const State13 k4 = toVector(derivative(stage, inputs, dt_s));
  unpack(x0 + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), state);
  state->thrust_n.resize(parameters_.thrusters.size(), 0.0);
  for (std::size_t i = 0; i < parameters_.thrusters.size(); ++i) {
    const double command = i < inputs.thrust_command_n.size() ? inputs.thrust_command_n[i] : 0.0;
    state->thrust_n[i] = laggedThrust(i, state->thrust_n[i], command, dt_s);
  }
}

double VesselDynamics::mechanicalEnergy(const VesselState& state) const {
  const VesselParameters& p = parameters_;
  const Eigen::Matrix3d rotation = state.orientation_map_base.toRotationMatrix();
  const Eigen::Vector3d& v = state.linear_velocity_base_mps;
  const Eigen::Vector3d& omega = state.angular_velocity_base_radps;
  double energy = 0.5 * v.dot(mass_linear_kg_.cwiseProduct(v)) +
                  0.5 * omega.dot(mass_angular_kgm2_.cwiseProduct(omega)) +
                  p.mass_kg * p.gravity_mps2 * state.position_map_m.z();
  // Potential of a filament of wetted length l starting at height z_b and rising at cos(tilt)
  // per metre: -rho g A (z_b l + cos l^2 / 2), the integral of its buoyancy.
  const double tilt_cosine = std::max(kMinTiltCosine, rotation(2, 2));
  for (const Eigen::Vector3d& column : columns_base_m_) {
    const double z_bottom = (state.position_map_m + rotation * column).z();
    const double l = std::min(p.hull_height_m, std::max(0.0, -z_bottom / tilt_cosine));
    energy -= p.water_density_kgpm3 * p.gravity_mps2 * column_area_m2_ *
              (z_bottom * l + 0.5 * tilt_cosine * l * l);
  }
  return energy;
}

double VesselDynamics::submergedVolume(const VesselState& state) const {
  const Eigen::Matrix3d rotation = state.orientation_map_base.toRotationMatrix();
  const double tilt_cosine = std::max(kMinTiltCosine, rotation(2, 2));
  double volume = 0.0;
  for (const Eigen::Vector3d& column : columns_base_m_) {
    const double z_bottom = (state.position_map_m + rotation * column).z();
    volume += column_area_m2_ *
              std::min(parameters_.hull_height_m, std::max(0.0, -z_bottom / tilt_cosine));
  }
  return volume;
}

}  // namespace asv_simulation
