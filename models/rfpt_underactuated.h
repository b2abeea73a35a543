// SISO RFPT on the underactuated cart + two pendulums (rfpt.md §5.3(a), A.6.4; plant
// cart_two_pendulums_underactuated, Q3 = 0). Per control cycle:
//   1. qdd3_Des from the kinematic block on q3 (A.6.4: third-order PID, Lambda = 12/s), deformed
//      by the SISO RFPT (rfpt.h, with the optional tuning of A) into r3;
//   2. the "safe-region" choice of the ancillary accelerations (C = 10/s): with q1 in
//      [pi/4, 3pi/4], qdd2 = C^2 (pi/2 - q2) - 2 C q2' and row 3 of the model with Q3 = 0,
//        0 = -m1L1 s1 qdd1 - m2L2 s2 qdd2 + Mtot r3 - m1L1 c1 q1'^2 - m2L2 c2 q2'^2,
//      solved for qdd1 (the divisor m1L1 s1 >= m1L1 / sqrt 2 there); otherwise the roles swap
//      (qdd1 from the PD rule, qdd2 from row 3);
//   3. Q1, Q2 from model rows 1-2 with (qdd1, qdd2, r3); Q3 = 0.
// The model is the cart_two_pendulums regressor with the approximate parameters. Only qdd3 is
// deformed (§5.3(a) step 5: "deforming qdd3 alone already works"; the literal reading deforms
// qdd1 too and is not implemented). Logged besides the q3 axis block: qdd1_des, qdd2_des, the
// safe-region flag and Q30, the cart force row 3 of the model would need (A.6.3.2's "Q30").
#pragma once

#include <memory>
#include <string>

#include "models/controller.h"
#include "models/rfpt.h"

namespace adaptune {

struct RfptUnderactuatedOptions {
  // model (cart_two_pendulums), model_parameters, the kinematic block (per axis; only q3's gain
  // is used), K, B, A, squash, warmup, tuning; deformation none = the non-adaptive baseline.
  RfptOptions rfpt;
  double C_per_s = 10.0;                     // safe-region PD rate C [1/s], > 0
  double safe_low_rad = 0.7853981633974483;  // q1 safe region [pi/4, 3pi/4] [rad]
  double safe_high_rad = 2.356194490192345;
  double target_rad = 1.5707963267948966;  // the angles' set point pi/2 [rad]
};

std::unique_ptr<Controller> MakeRfptUnderactuated(const RfptUnderactuatedOptions& options,
                                                  const std::string& field = "controller");

}  // namespace adaptune
