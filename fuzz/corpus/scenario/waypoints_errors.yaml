name: small
model:
  urdf: ../../models/baxter/baxter_right_arm_thesis.urdf
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 1e999]
task:
  period_s: 0.05
  duration_s: 1
  trajectory:
    type: thesis_4_15
  constraints:
    - name: twin
      link: right_lower_elbow
      offset_m: [0.05, 0, 0]
      rows: [[1, 0, 0, 0, 0, 0], [0.6, 0.8, 0, 0, 0, 0]]
      vd: {offset: [0, 0], amplitude: [0.01, 0.02], omega_radps: 1}
plant:
  type: ideal
methods:
  - {name: a, type: qp, alpha_b: 0.5}
  - {name: b, type: sqp, alpha: 1.5, backend: nlopt}
