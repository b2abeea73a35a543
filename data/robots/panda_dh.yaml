# Franka Emika Panda as a modified (Craig) DH table, written by the adaptune project from the
# facts in ../shared/spec/serial-robots.md (DH table of ../shared/data/franka-panda-gaz2019/README.md,
# datasheet limits). Row i: T_{i-1,i} = Rot_x(alpha_rad) Trans_x(a_m) Rot_z(theta_rad + q_i) Trans_z(d_m).
# The same model as data/robots/panda.urdf (tests/data check that both give identical regressors).
#
# PLACEHOLDER INERTIALS: every `inertial` below (1 kg at the link origin, 0.01 kg m^2 about each
# axis) is a placeholder, not a measured or published value. Identification finds the real ones.
name: panda
convention: modified_dh
base_link: panda_link0
gravity_m_s2: [0, 0, -9.81]
joints:
  - name: panda_joint1
    link: panda_link1
    type: revolute
    a_m: 0
    d_m: 0.333
    alpha_rad: 0
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.175, acceleration: 15, effort: 87}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint2
    link: panda_link2
    type: revolute
    a_m: 0
    d_m: 0
    alpha_rad: -1.5707963267948966  # -pi/2
    limits: {lower: -1.7628, upper: 1.7628, velocity: 2.175, acceleration: 7.5, effort: 87}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint3
    link: panda_link3
    type: revolute
    a_m: 0
    d_m: 0.316
    alpha_rad: 1.5707963267948966  # pi/2
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.175, acceleration: 10, effort: 87}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint4
    link: panda_link4
    type: revolute
    a_m: 0.0825
    d_m: 0
    alpha_rad: 1.5707963267948966  # pi/2
    limits: {lower: -3.0718, upper: -0.0698, velocity: 2.175, acceleration: 12.5, effort: 87}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint5
    link: panda_link5
    type: revolute
    a_m: -0.0825
    d_m: 0.384
    alpha_rad: -1.5707963267948966  # -pi/2
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.61, acceleration: 15, effort: 12}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint6
    link: panda_link6
    type: revolute
    a_m: 0
    d_m: 0
    alpha_rad: 1.5707963267948966  # pi/2
    limits: {lower: -0.0175, upper: 3.7525, velocity: 2.61, acceleration: 20, effort: 12}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint7
    link: panda_link7
    type: revolute
    a_m: 0.088
    d_m: 0
    alpha_rad: 1.5707963267948966  # pi/2
    limits: {lower: -2.8973, upper: 2.8973, velocity: 2.61, acceleration: 20, effort: 12}
    inertial: {mass_kg: 1.0, com_m: [0, 0, 0], inertia_kg_m2: [0.01, 0, 0, 0.01, 0, 0.01]}  # PLACEHOLDER
  - name: panda_joint8  # flange
    link: panda_link8
    type: fixed
    a_m: 0
    d_m: 0.107
    alpha_rad: 0
