# Thesis 4.6: a rheonomic constraint on the real Baxter. The tip tracks eq 4.15 for 12 s from Table 4.9 while
# the point 50 mm from F4 towards F5 moves along x of its frame at v_d(t) = 0.01 sin(t) m/s (Figures 4.28-4.32,
# Table 4.11). Only SQP satisfied it in the thesis; KC is here for the comparison the thesis leaves open.
name: rheonomic
description: "Thesis 4.6: eq 4.15 for 12 s from Table 4.9 with v_d = 0.01 sin(t) m/s on the elbow constraint; SQP alpha = 0.33 and 0.36, and KC."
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
