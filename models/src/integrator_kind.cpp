#include "pivotal/models/scenario.h"

namespace pivotal::models {

std::string_view to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::CPodes: return "cpodes";
    case IntegratorKind::RungeKuttaMerson: return "rk-merson";
    case IntegratorKind::Cvode: return "cvode";
    case IntegratorKind::SemiExplicitEuler2: return "semi-explicit-euler2";
    case IntegratorKind::RungeKutta3: return "rk3";
    case IntegratorKind::DormandPrince: return "dopri5";
  }
  return "?";
}

std::string_view to_string(PlantKind k) {
  switch (k) {
    case PlantKind::TorqueServo: return "torque-servo";
    case PlantKind::HighGain: return "high-gain";
  }
  return "?";
}

}  // namespace pivotal::models
