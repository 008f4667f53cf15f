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
  # Table 4.7's settings are one --set away, e.g. --set methods.kc.k_b=1000 --set methods.kc.k_r=0,
  # --set methods.qp.alpha_b=10 --set methods.qp.alpha_r=0, --set methods.sqp.alpha=0.77.
  - name: kc
    type: kc
    kp_per_s: [2.5, 3.0, 3.75]   # K_p of thesis 4.2
    k_b: 0                       # eq 3.15
    k_r: 10                      # eq 3.16
  - name: qp
    type: qp
    period_s: 0.012              # the thesis ran its QP at T = 0.012 s
    k1_per_s: 6.0                # eq 3.28a
    alpha_b: 1                   # eq 3.27
    alpha_r: 1
  - name: sqp
    type: sqp
    alpha: 0.9                   # eq 3.83
    epsilon_radps: 0.5           # trust box; the thesis gives no value
