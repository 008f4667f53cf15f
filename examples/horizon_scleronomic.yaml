# Receding-horizon SQP on the thesis 4.5 study (the settings of examples/thesis/scleronomic_experiment.yaml) with a
# tight trust box: the one-step SQP of eq 3.83 drives a joint into its limit faster than epsilon lets it brake, so
# whole stretches of steps are infeasible (tens of mm of error); planning N = 10 periods ahead with the terminal
# braking rows keeps every step feasible (docs/methods.md, "Receding-horizon SQP").
# Run it:  holotrack run examples/horizon_scleronomic.yaml --plant ideal
name: horizon_scleronomic
description: "Thesis 4.5 with epsilon = 0.1 and 0.2 rad/s: the one-step SQP against the receding-horizon SQP (N = 10)."
model:
  urdf: ../models/baxter/baxter_right_arm_thesis.urdf   # Baxter's right arm with Table 4.1 limits
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]         # Table 4.2 (tip at Table 4.3's 1071, -109, 326 mm)
task:
  period_s: 0.05                 # T of KC and SQP (thesis 4.2)
  duration_s: 40
  position_only: true            # S of eq 4.1
  constraint_feedback_per_s: 0   # the thesis law, as measured in docs/methods.md (the horizon takes k_c > 0 too)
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
  - name: sqp_eps01
    type: sqp
    alpha: 0.90                  # eq 3.83, Table 4.8
    epsilon_radps: 0.1
  - name: horizon10_eps01
    type: sqp
    alpha: 0.90
    epsilon_radps: 0.1
    horizon: 10                  # periods planned ahead; the first command is applied
    smoothing_weight: 0.01       # w_s |u_k - u_k-1|^2 at every stage
    tolerance: 1.0e-6            # on |c| and the KKT stop: ~130 us a step on the kinematic plant; 1e-10 costs ~0.28 ms on the ideal one (docs/performance.md)
  - name: sqp_eps02
    type: sqp
    alpha: 0.90
    epsilon_radps: 0.2
  - name: horizon10_eps02
    type: sqp
    alpha: 0.90
    epsilon_radps: 0.2
    horizon: 10
    smoothing_weight: 0.01
    tolerance: 1.0e-6
