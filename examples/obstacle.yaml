# Distance constraints: the tip follows eq 4.9 (thesis 4.2 start, 20 s), which drives the hand into a ball at
# t ~ 5 s and through a table top at t ~ 15 s. The QP keeps the tool (a sphere at the end effector) and the wrist
# (a capsule from the wrist to the end effector) 10 mm from both, with velocity dampers (docs/obstacles.md),
# tracking as closely as the obstacles allow; the SQP keeps d(theta + uT) >= 10 mm as nonlinear inequalities, and the
# receding-horizon SQP (sqp_horizon, 5 periods) keeps d(theta_k+1) >= 10 mm at every stage of its plan.
# Set obstacles.enforce: false to see the collisions.
name: obstacle
description: "Distance constraints: eq 4.9 from Table 4.2 runs into a ball and a table; the QP's velocity dampers keep 10 mm."
model:
  urdf: ../models/baxter/baxter_right_arm_thesis.urdf
  base_link: base
  tip_link: thesis_end_effector
start:
  q_rad: [pi/6, -pi/6, pi/3, pi/4, -pi/3, pi/4, 0]   # Table 4.2: the tip at (1072.25, -106.23, 328.28) mm
task:
  period_s: 0.05
  duration_s: 20
  trajectory:
    type: thesis_4_9
obstacles:
  min_distance_mm: 10            # d_s
  influence_distance_mm: 60      # d_i: the dampers act below it
  damper_speed_mps: 0.05         # xi
  shapes:
    - name: ball                 # 72 mm above the tip's start, 60 mm to its left: the path at t = 5 s passes 21 mm from its centre
      sphere: {center_mm: [1072.25, -46.23, 368.28], radius_mm: 30}
    - name: table                # 40 mm below the tip's start (20 mm below the tool); the path dips 30 mm at t = 15 s
      plane: {normal: [0, 0, 1], point_mm: [0, 0, 288.28]}
  bodies:
    - name: tool
      from: {link: thesis_end_effector}
      radius_mm: 20
    - name: wrist
      from: {link: right_wrist}
      to: {link: thesis_end_effector}
      radius_mm: 20
plant:
  type: ideal
methods:
  - name: qp
    type: qp
    k1_per_s: 6.0
  - name: sqp
    type: sqp                    # d(theta + uT) >= d_s as nonlinear inequalities, holotrack's own SQP (docs/obstacles.md)
    alpha: 0.5
    epsilon_radps: 0.5
    smoothing_weight: 0.1
    tolerance: 1e-8
  - name: sqp_nlopt
    type: sqp                    # the same program with NLopt's SLSQP
    backend: nlopt_slsqp
    alpha: 0.5
    epsilon_radps: 0.5
    smoothing_weight: 0.1
    tolerance: 1e-8
  - name: sqp_horizon
    type: sqp                    # the receding-horizon SQP: d(theta_k+1) >= d_s at every stage of 5 periods (docs/methods.md)
    horizon: 5
    alpha: 0.5
    epsilon_radps: 0.5
    smoothing_weight: 0.1
    tolerance: 1e-8
    horizon_metric: 0.01         # B_0 = 0.01 I: most steps here are elastic, where B_0 = I (the default) models the
                                 # elastic Lagrangian poorly (36.8 mm, 4.5 ms a step, against 28.8 mm, 0.53 ms; docs/methods.md)
