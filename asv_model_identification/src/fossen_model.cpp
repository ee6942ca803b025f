#include "asv_model_identification/fossen_model.h"

namespace asv_model_identification {
namespace {

const char* const kNames[kParameterCount] = {"D_x",     "D_y",   "D_z",   "D_phi",
                                             "D_theta", "D_psi", "I_phi", "I_theta",
                                             "I_psi",   "G_z",   "G_phi", "G_theta"};
const char* const kUnits[kParameterCount] = {"kg/s",     "kg/s",     "kg/s",       "kg m^2/s",
                                             "kg m^2/s", "kg m^2/s", "kg m^2",     "kg m^2",
                                             "kg m^2",   "kg/s^2",   "kg m^2/s^2", "kg m^2/s^2"};

}  // namespace

const char* parameterName(int index) {
  return index >= 0 && index < kParameterCount ? kNames[index] : "?";
}
const char* parameterUnit(int index) {
  return index >= 0 && index < kParameterCount ? kUnits[index] : "?";
}

ParameterVector parametersOf(const asv_estimation::BoatModelParams& m) {
  ParameterVector p;
  p.head<6>() = m.damping;
  p.segment<3>(kIphi) = m.inertia_kgm2;
  p(kGz) = m.restoring_z;
  p(kGphi) = m.restoring_roll;
  p(kGtheta) = m.restoring_pitch;
  return p;
}

asv_estimation::BoatModelParams withParameters(const asv_estimation::BoatModelParams& model,
                                               const ParameterVector& p) {
  asv_estimation::BoatModelParams m = model;
  m.damping = p.head<6>();
  m.inertia_kgm2 = p.segment<3>(kIphi);
  m.restoring_z = p(kGz);
  m.restoring_roll = p(kGphi);
  m.restoring_pitch = p(kGtheta);
  return m;
}

}  // namespace asv_model_identification
