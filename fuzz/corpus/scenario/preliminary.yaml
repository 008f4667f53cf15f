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
