// Validation and evaluation of the simulation options (simulator.h).
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "models/simulator.h"

namespace adaptune {
namespace {

[[noreturn]] void Fail(const std::string& field, double value, const std::string& rule) {
  std::ostringstream os;
  os << field << " = " << value << "; expected " << rule;
  throw std::invalid_argument(os.str());
}

}  // namespace

double DisturbanceSpec::Evaluate(double t) const {
  if (t < start_s) return 0.0;
  const double tau = t - start_s;
  switch (shape) {
    case Shape::kConstant:
      return value;
    case Shape::kStep:
      return t < end_s ? value : 0.0;
    case Shape::kSine:
      return offset + amplitude * std::sin(2.0 * M_PI * frequency_hz * tau + phase_rad);
    case Shape::kPulseTrain: {
      const double phase = tau - period_s * std::floor(tau / period_s);
      return phase < duty * period_s ? value : 0.0;
    }
  }
  return 0.0;
}

void DisturbanceSpec::Validate(const std::string& field) const {
  auto finite = [&](const char* name, double v) {
    if (!std::isfinite(v)) Fail(field + "." + name, v, "a finite number");
  };
  finite("value", value);
  finite("amplitude", amplitude);
  finite("phase_rad", phase_rad);
  finite("offset", offset);
  if (!(start_s >= 0) || !std::isfinite(start_s)) Fail(field + ".start_s", start_s, ">= 0");
  if (shape == Shape::kStep && !(end_s > start_s))
    Fail(field + ".end_s", end_s, "> start_s (" + std::to_string(start_s) + ")");
  if (shape == Shape::kSine && (!(frequency_hz >= 0) || !std::isfinite(frequency_hz)))
    Fail(field + ".frequency_hz", frequency_hz, ">= 0");
  if (shape == Shape::kPulseTrain) {
    if (!(period_s > 0) || !std::isfinite(period_s)) Fail(field + ".period_s", period_s, "> 0");
    if (!(duty > 0 && duty <= 1)) Fail(field + ".duty", duty, "in (0, 1]");
  }
}

void SimulationOptions::Validate() const {
  if (!(duration_s > 0) || !std::isfinite(duration_s)) Fail("duration_s", duration_s, "> 0");
  if (!(sample_period_s > 0)) Fail("sampling.period_s", sample_period_s, "> 0");
  if (substeps < 1) Fail("integrator.substeps", substeps, ">= 1");
  if (!(step_s > 0)) Fail("integrator.step_s", step_s, "> 0");
  if (!(rel_tol > 0)) Fail("integrator.rel_tol", rel_tol, "> 0");
  if (!(abs_tol > 0)) Fail("integrator.abs_tol", abs_tol, "> 0");
  if (log_every < 1) Fail("log.every", log_every, ">= 1");
  if (!(error_bound > 0)) Fail("divergence.error_bound", error_bound, "> 0");
  if (!(state_bound > 0)) Fail("divergence.state_bound", state_bound, "> 0");
  if (!(feedback.motor_weight >= 0)) Fail("controller.motor_weight", feedback.motor_weight, ">= 0");
  if (!(feedback.end_effector_weight >= 0))
    Fail("controller.end_effector_weight", feedback.end_effector_weight, ">= 0");
  if (!(feedback.motor_weight + feedback.end_effector_weight > 0))
    Fail("controller.motor_weight", feedback.motor_weight,
         "motor_weight + end_effector_weight > 0");
  for (std::size_t i = 0; i < sensors.size(); ++i)
    sensors[i].Validate("sensors[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < disturbances.size(); ++i)
    disturbances[i].Validate("disturbances[" + std::to_string(i) + "]");
}

}  // namespace adaptune
