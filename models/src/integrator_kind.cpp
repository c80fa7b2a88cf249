#include "pivotal/models/scenario.h"

namespace pivotal::models {

std::string_view to_string(IntegratorKind k) {
  switch (k) {
    case IntegratorKind::CPodes: return "cpodes";
    case IntegratorKind::RungeKuttaMerson: return "rk-merson";
    case IntegratorKind::Cvode: return "cvode";
  }
  return "?";
}

}  // namespace pivotal::models
