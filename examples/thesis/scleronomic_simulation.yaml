# Thesis 4.4: the scleronomic constraint in simulation (Gazebo in the thesis). Same task as 4.5: eq 4.9 for
# 40 s from Table 4.2 while the point 50 mm from F4 towards F5 keeps zero velocity along x of its frame
# (eq 4.10). The thesis' Gazebo model carried a claw, so its start tip was Table 4.6's (1070, -114, 328) mm;
# this model has no claw, so the start is Table 4.3's, and the trajectory is the same shape about it.
name: scleronomic_simulation
description: "Thesis 4.4: eq 4.9 for 40 s from Table 4.2 with the scleronomic elbow constraint (eq 4.10), an ideal plant; KC, QP and SQP."
model:
  urdf: ../../models/baxter/baxter_right_arm_thesis.urdf   # Baxter's right arm with Table 4.1 limits
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]         # Table 4.2
task:
  period_s: 0.05                 # T of KC and SQP (thesis 4.2); the QP block sets its own
  duration_s: 40
  position_only: true            # S of eq 4.1
  # The thesis imposes D V_c = v_d with no drift feedback (eqs 3.8, 3.28b, 3.84b; the feedback is its future
  # work), so k_c = 0 here. --set task.constraint_feedback_per_s=4 (0.2 / T) switches it on (docs/methods.md).
  constraint_feedback_per_s: 0
  trajectory:
    type: thesis_4_9             # about p(0) = FK(theta(0))
  constraints:
    - name: elbow_plane          # thesis 4.3: b = 4, L_c = 50 mm from F4 towards F5
      link: right_lower_elbow    # the child link of joint 4, i.e. F4
      offset_m: [0.05, 0, 0]     # F5 lies along x of F4
      rows: [[1, 0, 0, 0, 0, 0]] # eq 4.10; v_d = 0 (scleronomic)
plant:
  type: ideal                    # a simulation: each command is applied exactly for one period
methods:
  # The six columns of Table 4.7 (Figures 4.16-4.20).
  - name: kc_kb1000_kr0
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]   # K_p of thesis 4.2
    k_b: 1000                    # eq 3.15
    k_r: 0                       # eq 3.16
  - name: kc_kb5_kr10
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]
    k_b: 5
    k_r: 10
  - name: qp_ab10_ar0
    type: qp
    period_s: 0.012              # the thesis ran its QP at T = 0.012 s
    k1_per_s: 6.0                # eq 3.28a
    alpha_b: 10                  # eq 3.27
    alpha_r: 0
  - name: qp_ab2_ar02
    type: qp
    period_s: 0.012
    k1_per_s: 6.0
    alpha_b: 2
    alpha_r: 0.2
  - name: sqp_a000
    type: sqp
    alpha: 0.0                   # eq 3.83
    epsilon_radps: 0.5           # trust box; the thesis gives no value
  - name: sqp_a077
    type: sqp
    alpha: 0.77
    epsilon_radps: 0.5
  # Not the thesis' law: the SQP a practitioner would send to a real arm (README, "Which SQP block"). The same
  # program as the blocks above (eq 3.83-3.85) planned over 5 periods, with a motion cost, a gentler trust box, the
  # latency compensated and the measured tip error decayed rather than cancelled in one period.
  - name: sqp_recommended
    type: sqp
    alpha: 0.77                   # the weight of the thesis' sqp_a077
    epsilon_radps: 0.05           # |u - u_prev| per period: 1 rad/s^2
    horizon: 5                    # N = 5 periods (0.25 s) with the terminal braking rows
    smoothing_weight: 0.3         # w_s |u_k - u_k-1|^2
    latency_s: 0                  # the ideal plant acts at once; set your arm's latency (the kinematic plant: 0.01)
    tracking_gain_per_s: 4        # k_e: the measured error decays by 1 - k_e T = 0.8 a period
    objective: {thesis: 1, velocity_norm: 0.005, joint_limit_distance: 0.15}   # eq 3.83 + 0.005 |u|^2 + 0.15 (-beta), Table 3.4
