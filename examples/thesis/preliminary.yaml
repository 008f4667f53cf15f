# Thesis 4.2: the preliminary experiment. The real Baxter tracks eq 4.9 for 40 s with no holonomic
# constraint, to show that KC, QP and SQP all drive the robot (Figures 4.7-4.8, Table 4.4).
name: preliminary
description: "Thesis 4.2: eq 4.9 for 40 s from Table 4.2, no constraint; KC, QP and SQP with the thesis' parameters."
model:
  urdf: ../../models/baxter/baxter_right_arm_thesis.urdf   # Baxter's right arm with Table 4.1 limits
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]         # Table 4.2 (tip at Table 4.3's 1071, -109, 326 mm)
task:
  period_s: 0.05                 # T of KC and SQP (thesis 4.2); the QP block sets its own
  duration_s: 40
  position_only: true            # S of eq 4.1
  # The thesis imposes D V_c = v_d with no drift feedback (eqs 3.8, 3.28b, 3.84b; the feedback is its future
  # work), so k_c = 0 here. --set task.constraint_feedback_per_s=4 (0.2 / T) switches it on (docs/methods.md).
  constraint_feedback_per_s: 0
  trajectory:
    type: thesis_4_9             # about p(0) = FK(theta(0))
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
  - name: kc
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]   # K_p = diag(2.5, 3.0, 3.75), thesis 4.2
  - name: qp
    type: qp
    period_s: 0.012              # the thesis ran its QP at T = 0.012 s
    k1_per_s: 6.0                # eq 3.28a
  - name: sqp
    type: sqp
    alpha: 0.5                   # eq 3.83
    epsilon_radps: 0.5           # trust box; the thesis gives no value
  # Not the thesis' law: the SQP a practitioner would send to a real arm (README, "Which SQP block"). The same
  # program as the blocks above (eq 3.83-3.85) planned over 5 periods, with a motion cost, a gentler trust box, the
  # latency compensated and the measured tip error decayed rather than cancelled in one period.
  - name: sqp_recommended
    type: sqp
    alpha: 0.5                    # the weight of the sqp block above
    epsilon_radps: 0.05           # |u - u_prev| per period: 1 rad/s^2
    horizon: 5                    # N = 5 periods (0.25 s) with the terminal braking rows
    smoothing_weight: 0.3         # w_s |u_k - u_k-1|^2
    latency_s: 0.01               # the plant's latency: plan from the angles predicted to when the command acts
    tracking_gain_per_s: 4        # k_e: the measured error decays by 1 - k_e T = 0.8 a period
    objective: {thesis: 1, velocity_norm: 0.005, joint_limit_distance: 0.15}   # eq 3.83 + 0.005 |u|^2 + 0.15 (-beta), Table 3.4
