# Other SQP objectives on the thesis 4.5 study (ideal plant): the same tracking and elbow constraint, with the objective
# of eq 3.83 replaced by, or summed with, other terms evaluated at the end of the period (docs/methods.md,
# "SQP objectives"). Each block names its weights; a term it does not name has weight 0.
# Run it:  holotrack run examples/objectives.yaml
name: objectives
description: "Thesis 4.5 with SQP objectives: eq 3.83, the tip manipulability, the joint-limit distance, the minimum velocity norm, the relative index, and the ellipsoid, polytope, extended, null-space and avoidance indexes."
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
  type: ideal
methods:
  - name: thesis
    type: sqp
    alpha: 0.90                  # eq 3.83 (the default objective)
  - name: min_velocity
    type: sqp
    objective: {velocity_norm: 1}            # |u|^2
  - name: joint_limits
    type: sqp
    objective: {joint_limit_distance: 1}     # -beta(theta + u T), Table 3.4
  - name: tip_manipulability
    type: sqp
    objective: {tip_manipulability: 1}       # -w(S J_e(theta + u T)), eq 2.49
  - name: relative
    type: sqp
    objective: {relative_manipulability: 1}  # -w_n(theta + u T), the relative index (eq 2.51)
  - name: weighted
    type: sqp
    alpha: 0.90
    objective: {thesis: 1, velocity_norm: 0.01, joint_limit_distance: 0.1}
  - name: min_semi_axis
    type: sqp
    objective: {min_semi_axis: 1}            # -sigma_min(S J_e), the velocity ellipsoid's smallest semi-axis
  - name: inverse_condition
    type: sqp
    objective: {inverse_condition: 1}        # -sigma_min / sigma_max of S J_e
  - name: polytope_volume
    type: sqp
    objective: {polytope_volume: 1}          # -vol of the velocity polytope (zonotope, eqs 2.52-2.54), (m/s)^3
  - name: extended
    type: sqp
    objective: {extended_manipulability: 1}  # -w_em (eq 2.66), the joint-limit penalties on the nearer side
    horizon_metric: 0.001        # B_0 = 1e-3 I: this term asks for fast joints, which B_0 = I (the default) damps
                                 # into 20 of 201 steps infeasible over 10 s (7 with 1e-3; docs/methods.md)
  - name: null_space
    type: sqp
    objective: {null_space_manipulability: 1, failed_joints: [right_w0]}  # -w_rm (eq 2.67) if right_w0 failed
  - name: avoidance
    type: sqp
    objective:                               # -||J_A (I - J_e^+ J_e)||_F^2 (eq 2.60) of the elbow (F4)
      avoidance: 1
      avoidance_point: {link: right_lower_elbow, offset_m: [0, 0, 0]}
