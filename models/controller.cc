#include "models/controller.h"

#include <stdexcept>

namespace adaptune {

const ControllerSignalList& Controller::Empty() {
  static const ControllerSignalList empty;
  return empty;
}

void Controller::Compute(const ControllerSignals&, const double*, double*, double*) const {
  throw std::logic_error("controller " + Family() + " (" + Name() +
                         ") is a discrete-time law: it runs only at the control instants");
}

void Controller::Step(const ControllerSignals& s, const ControlInstant&, const double* xc, double*,
                      double* tau, double* xc_dot, double*) const {
  Compute(s, xc, tau, xc_dot);
}

}  // namespace adaptune
