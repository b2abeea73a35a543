# Omni-wheel AGV with the unmodelled spring-coupled burden (rfpt.md §5.1, A.6.2), component-wise
# SISO RFPT on (x'', y'', q3'') with the source's Kctrl = -4000, Bctrl = 1, Actrl = 1e-4 and the
# AGV PID kinematic block (P = 50/s^2, D = 10/s, I = 5/s^3). The controller's model: wheel masses
# 0.8 M, centre mass 1.6 M at the centre (m_hat = 120 kg, Theta_hat = 96 kg m^2); the plant: 150
# kg, mass centre offset (0.06, 0.02) m, Theta_S = 120.9 kg m^2, burden 13.5 kg on a 1000 N/m
# spring to wheel C. Compare with agv_rfpt_nonadaptive.yaml (deformation off).
description: "AGV, SISO RFPT (K = -4000, B = 1, A = 1e-4), 1 ms control"
plant:
  model: agv_omni
  parameters: {m: 150, Theta_S: 120.9, R: 1.1547005383792515, cx: 0.06, cy: 0.02,
               mb: 13.5, kb: 1000, L0: 1, mub: 5}      # kg, kg m^2, m, m, m, kg, N/m, m, N s/m
controller:
  type: rfpt
  model: agv_omni                        # the approximate inverse model (A.6.2.1)
  model_parameters: {m_hat: 120, Theta_hat: 96}        # kg, kg m^2
  kinematic: {type: pid, P: 50, D: 10, I: 5}           # 1/s^2, 1/s, 1/s^3
  deformation: siso
  K: -4000                               # m/s^2 (rad/s^2 on q3)
  B: 1
  A: 1.0e-4                              # s^2/m (s^2/rad on q3)
trajectory:
  type: sine                             # x = sin 0.5t m, y = 0.8 sin t m, q3 = 0.5 sin 0.5t rad
  axes:
    - {offset: 0, amplitude: 1.0, frequency_hz: 0.07957747154594767}
    - {offset: 0, amplitude: 0.8, frequency_hz: 0.15915494309189535}
    - {offset: 0, amplitude: 0.5, frequency_hz: 0.07957747154594767}
  duration_s: 20.0
duration_s: 20.0
sampling: {mode: sampled, period_s: 0.001}
integrator: {method: rk4, substeps: 2}
metrics: {window_s: [5.0, 20.0]}         # after the start-up transient
