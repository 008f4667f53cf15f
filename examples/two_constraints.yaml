# Two holonomic constraints on two links of the 7-DoF Baxter arm (thesis 3.1 with m = 2 rows): the thesis 4.5 elbow
# point (50 mm from F4 towards F5) keeps zero velocity along x of F4 (eq 4.10), and the wrist, the origin of F6, keeps
# zero velocity along z of F6, while the tip tracks eq 4.9. 3 tracking rows + 2 constraint rows leave 2 of the 7
# joints' freedom (one of them joint 7, which moves nothing the program sees). QP and SQP impose both rows; KC's law
# (eqs 3.15-3.16) is written for one row and refuses the file if a kc block is added, naming the key. The thesis'
# one-step law (`sqp`) meets both rows but, with one free direction and a trust box on the change of u (an
# acceleration bound), it cannot brake in time at the maximum of w_b, overshoots it and swings joints 2-6 back and
# forth at up to 1.5 rad/s (period ~0.6 s) from t = 10 s (rms_du 0.48 rad/s); `sqp_recommended` plans 5 periods ahead
# and stays below 0.18 rad/s (rms_du 0.003).
# Run it:  holotrack run examples/two_constraints.yaml
name: two_constraints
description: "Thesis 4.5's tracking with the elbow plane (F4) and a wrist plane (F6): QP and SQP on the ideal arm, 20 s."
model:
  urdf: ../models/baxter/baxter_right_arm_thesis.urdf   # Baxter's right arm with Table 4.1 limits
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]         # Table 4.2
task:
  period_s: 0.05
  duration_s: 20
  position_only: true
  constraint_feedback_per_s: 0   # v_d exactly, as in the thesis (eqs 3.28b, 3.84b)
  trajectory:
    type: thesis_4_9
  constraints:
    - name: elbow_plane          # thesis 4.3: b = 4, L_c = 50 mm from F4 towards F5
      link: right_lower_elbow
      offset_m: [0.05, 0, 0]
      rows: [[1, 0, 0, 0, 0, 0]] # eq 4.10; v_d = 0
    - name: wrist                # the origin of F6: no velocity along z of F6
      frame: 6
      offset_m: [0, 0, 0]
      rows: [[0, 0, 1, 0, 0, 0]]
plant:
  type: ideal                    # each command applied exactly for one period: the rows are met to the solver's tolerance
methods:
  - name: qp
    type: qp
    period_s: 0.012              # the thesis ran its QP at T = 0.012 s
    k1_per_s: 6.0                # eq 3.28a
    alpha_b: 2                   # eq 3.27
    alpha_r: 0.2
  - name: sqp
    type: sqp
    alpha: 0.9                   # eq 3.83
    epsilon_radps: 0.5
  - name: sqp_recommended        # the thesis scenarios' recommended SQP (README, "Which SQP block"), no latency here
    type: sqp
    alpha: 0.9
    epsilon_radps: 0.05
    horizon: 5
    smoothing_weight: 0.3
    tracking_gain_per_s: 4
    objective: {thesis: 1, velocity_norm: 0.005, joint_limit_distance: 0.15}
