# Thesis 4.5: the real Baxter tracks eq 4.9 for 40 s while a point 50 mm from F4 towards F5 keeps zero
# velocity along the x axis of its frame (D of eq 4.10, v_d = 0), maximising w_b and w_r (Figures 4.21-4.26,
# Table 4.8). The thesis' QP never satisfied the constraint on the robot; the QP blocks check that.
# Run it:  holotrack run examples/thesis/scleronomic_experiment.yaml
name: scleronomic_experiment
description: "Thesis 4.5: eq 4.9 for 40 s from Table 4.2 with the scleronomic elbow constraint (eq 4.10); KC and SQP as in Table 4.8, QP as in 4.4."
model:
  urdf: ../../models/baxter/baxter_right_arm_thesis.urdf   # Baxter's right arm with Table 4.1 limits
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]         # Table 4.2 (tip at Table 4.3's 1071, -109, 326 mm)
task:
  period_s: 0.05                 # T of KC and SQP (thesis 4.2)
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
  # The robot rather than the model: an assumed realistic Baxter.
  type: kinematic
  bandwidth_hz: 10               # first-order joint-velocity loop behind Baxter's series elastic actuators
  substeps: 10
  latency_s: 0.01                # assumed: ROS messaging and the solve put ~10 ms between reading the angles and the joints acting
  encoder_resolution_rad: 3.835e-4   # 2 pi / 2^14, an assumed 14-bit joint encoder
  angle_noise_rad: 0
  position_disturbance_m: 0.005  # the +-5 mm accuracy the thesis cites for Baxter (4.2)
  seed: 1
methods:
  # The two Pareto solutions of each method that Figures 4.22-4.26 and Table 4.8 show.
  - name: kc_kb5_kr10
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]   # K_p of thesis 4.2
    k_b: 5                       # eq 3.15
    k_r: 10                      # eq 3.16
  - name: kc_kb500_kr5
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]
    k_b: 500
    k_r: 5
  - name: sqp_a089
    type: sqp
    alpha: 0.89                  # eq 3.83
    epsilon_radps: 0.5           # trust box; the thesis gives no value
  - name: sqp_a090
    type: sqp
    alpha: 0.90
    epsilon_radps: 0.5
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
  # Not the thesis' law: the QP a practitioner would send to a real arm. 4.4's second QP setting (Table 4.7) at the
  # period of the KC and SQP blocks, with a velocity cost that keeps the command off the limits (docs/methods.md, QP).
  - name: qp_recommended
    type: qp
    k1_per_s: 6.0
    alpha_b: 2
    alpha_r: 0.2
    velocity_weight: 0.01        # + 0.01 |u|^2 in eq 3.27: max abs(u) 0.23 instead of 4 rad/s, every step solved
  # Not the thesis' law: the SQP a practitioner would send to a real arm (README, "Which SQP block"). The same
  # program as the blocks above (eq 3.83-3.85) planned over 5 periods, with a motion cost, a gentler trust box, the
  # latency compensated and the measured tip error decayed rather than cancelled in one period.
  - name: sqp_recommended
    type: sqp
    alpha: 0.9                    # a Pareto weight of the thesis (Table 4.8)
    epsilon_radps: 0.05           # |u - u_prev| per period: 1 rad/s^2
    horizon: 5                    # N = 5 periods (0.25 s) with the terminal braking rows
    smoothing_weight: 0.3         # w_s |u_k - u_k-1|^2
    latency_s: 0.01               # the plant's latency: plan from the angles predicted to when the command acts
    tracking_gain_per_s: 4        # k_e: the measured error decays by 1 - k_e T = 0.8 a period
    objective: {thesis: 1, velocity_norm: 0.005, joint_limit_distance: 0.15}   # eq 3.83 + 0.005 |u|^2 + 0.15 (-beta), Table 3.4
