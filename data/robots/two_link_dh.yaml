# A planar two-link arm as a modified (Craig) DH table (docs/serial_chain.md), for the closed-form
# tests and small examples of the serial-chain plant and controller. Both joints turn about z;
# gravity acts along -y of the base, so the arm moves in a vertical plane:
#   link 1: 1 m, 2 kg, centre of mass at 0.5 m;  link 2: 0.8 m, 1 kg, centre of mass at 0.4 m;
#   thin rods, I_com = m l^2 / 12 about the axes normal to the rod (0.1 % of it along the rod).
name: two_link
convention: modified_dh
base_link: base
gravity_m_s2: [0, -9.81, 0]
joints:
  - name: joint1
    link: link1
    type: revolute
    a_m: 0
    d_m: 0
    alpha_rad: 0
    limits: {lower: -3.1, upper: 3.1, velocity: 4, acceleration: 20, effort: 60}
    friction: {viscous: 0.5, coulomb: 0.3}
    inertial: {mass_kg: 2.0, com_m: [0.5, 0, 0], inertia_kg_m2: [0.000167, 0, 0, 0.166667, 0, 0.166667]}
  - name: joint2
    link: link2
    type: revolute
    a_m: 1.0
    d_m: 0
    alpha_rad: 0
    limits: {lower: -3.1, upper: 3.1, velocity: 4, acceleration: 20, effort: 30}
    friction: {viscous: 0.2, coulomb: 0.1}
    inertial: {mass_kg: 1.0, com_m: [0.4, 0, 0], inertia_kg_m2: [0.0000533, 0, 0, 0.053333, 0, 0.053333]}
