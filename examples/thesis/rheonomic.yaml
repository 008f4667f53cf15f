# Thesis 4.6: a rheonomic constraint on the real Baxter. The tip tracks eq 4.15 for 12 s from Table 4.9 while
# the point 50 mm from F4 towards F5 moves along x of its frame at v_d(t) = 0.01 sin(t) m/s (Figures 4.28-4.32,
# Table 4.11). Only SQP satisfied it in the thesis; KC and QP are here for the comparison the thesis leaves open.
name: rheonomic
description: "Thesis 4.6: eq 4.15 for 12 s from Table 4.9 with v_d = 0.01 sin(t) m/s on the elbow constraint; SQP alpha = 0.33 and 0.36, KC and QP."
model:
  urdf: ../../models/baxter/baxter_right_arm_thesis.urdf   # Baxter's right arm with Table 4.1 limits
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [0, -pi/6, pi/2, pi/4, -pi/3, pi/4, 0]            # Table 4.9
task:
  period_s: 0.05                 # T of KC and SQP (thesis 4.2)
  duration_s: 12
  position_only: true            # S of eq 4.1
  # The thesis imposes D V_c = v_d with no drift feedback (eqs 3.8, 3.28b, 3.84b; the feedback is its future
  # work), so k_c = 0 here. --set task.constraint_feedback_per_s=4 (0.2 / T) switches it on (docs/methods.md).
  constraint_feedback_per_s: 0
  trajectory:
    type: thesis_4_15            # about p(0) = FK(theta(0))
  constraints:
    - name: elbow_plane          # thesis 4.3: b = 4, L_c = 50 mm from F4 towards F5
      link: right_lower_elbow    # the child link of joint 4, i.e. F4
      offset_m: [0.05, 0, 0]     # F5 lies along x of F4
      rows: [[1, 0, 0, 0, 0, 0]] # eq 4.10
      vd: {offset: [0], amplitude: [0.01], omega_radps: 1.0, phase_rad: 0}   # v_d(t) = 0.01 sin(t) m/s
plant:
  # An assumed realistic Baxter, as in scleronomic_experiment.yaml.
  type: kinematic
  bandwidth_hz: 10               # first-order joint-velocity loop behind Baxter's series elastic actuators
  substeps: 10
  latency_s: 0.01                # assumed: ROS messaging and the solve put ~10 ms between reading the angles and the joints acting
  encoder_resolution_rad: 3.835e-4   # 2 pi / 2^14, an assumed 14-bit joint encoder
  angle_noise_rad: 0
  position_disturbance_m: 0.005  # the +-5 mm accuracy the thesis cites for Baxter (4.2)
  seed: 1
methods:
  - name: sqp_a033
    type: sqp
    alpha: 0.33                  # eq 3.83; Figures 4.29-4.31
    epsilon_radps: 0.5           # trust box; the thesis gives no value
  - name: sqp_a036
    type: sqp
    alpha: 0.36
    epsilon_radps: 0.5
  - name: kc
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]   # K_p of thesis 4.2
    k_b: 5                       # the setting of thesis 4.5 (eqs 3.15-3.16)
    k_r: 10
  # The thesis reports that QP could not satisfy the constraint here and shows no QP run; these are 4.4's two QP
  # settings (Table 4.7), to check that claim (docs/results.md).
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
  # Not the thesis' law: the SQP a practitioner would send to a real arm (README, "Which SQP block"). The same
  # program as the blocks above (eq 3.83-3.85) planned over 5 periods, with a motion cost, a gentler trust box, the
  # latency compensated and the measured tip error decayed rather than cancelled in one period.
  - name: sqp_recommended
    type: sqp
    alpha: 0.33                   # a Pareto weight of the thesis (Fig 4.28)
    epsilon_radps: 0.05           # |u - u_prev| per period: 1 rad/s^2
    horizon: 5                    # N = 5 periods (0.25 s) with the terminal braking rows
    smoothing_weight: 0.3         # w_s |u_k - u_k-1|^2
    latency_s: 0.01               # the plant's latency: plan from the angles predicted to when the command acts
    tracking_gain_per_s: 4        # k_e: the measured error decays by 1 - k_e T = 0.8 a period
    objective: {thesis: 1, velocity_norm: 0.005, joint_limit_distance: 0.15}   # eq 3.83 + 0.005 |u|^2 + 0.15 (-beta), Table 3.4
