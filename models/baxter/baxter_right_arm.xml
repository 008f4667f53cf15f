<?xml version="1.0"?>
<!-- MuJoCo model of baxter_right_arm: the bodies, joints and inertials of baxter_right_arm.urdf, number for number
     (official Baxter description, baxter_common, BSD license: LICENSE.baxter_common), one body per URDF
     link (same name, same frame), plus a velocity servo per joint. sim::MujocoPlant takes the joint ranges
     and the servo gains from the scenario; the kv here are the ones it derives for 10 Hz at the thesis'
     start (2 pi 10 M_ii - damping), so that the file is a usable arm on its own. -->
<mujoco model="baxter_right_arm">
  <compiler angle="radian" eulerseq="XYZ"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <worldbody>
    <body name="torso" pos="0 0 0" euler="0 0 0">
      <inertial pos="0.000000 0.000000 0.000000" mass="35.336455" fullinertia="1.849155 1.662671 0.802239 -0.000354 -0.154188 0.003292"/>
      <site name="torso" pos="0 0 0" size="0.01"/>
      <body name="right_arm_mount" pos="0.024645 -0.219645 0.118588" euler="0 0 -0.7854">
        <inertial pos="0 0 0" mass="0.0001" fullinertia="1e-08 1e-08 1e-08 0 0 0"/>
        <site name="right_arm_mount" pos="0 0 0" size="0.01"/>
        <body name="right_upper_shoulder" pos="0.055695 0 0.011038" euler="0 0 0">
          <inertial pos="0.01783 0.00086 0.19127" mass="5.70044" fullinertia="0.04709102262 0.03766976455 0.03595988478 0.00012787556 0.00614870039 0.00078086899"/>
          <joint name="right_s0" type="hinge" axis="0 0 1" limited="true" range="-1.70167993878 1.70167993878" damping="0.7" frictionloss="0.0"/>
          <site name="right_upper_shoulder" pos="0 0 0" size="0.01"/>
          <body name="right_lower_shoulder" pos="0.069 0 0.27035" euler="-1.57079632679 0 0">
            <inertial pos="0.06845 0.00269 -0.00529" mass="3.22698" fullinertia="0.01175209419 0.0278859752 0.02078749298 -0.00030096398 0.00207675762 -0.00018821993"/>
            <joint name="right_s1" type="hinge" axis="0 0 1" limited="true" range="-2.147 1.047" damping="0.7" frictionloss="0.0"/>
            <site name="right_lower_shoulder" pos="0 0 0" size="0.01"/>
            <body name="right_upper_elbow" pos="0.102 0 0" euler="1.57079632679 0 1.57079632679">
              <inertial pos="-0.00276 0.00132 0.18086" mass="4.31272" fullinertia="0.02661733557 0.02844355207 0.01248008322 0.00029270634 0.00392189887 0.0010838933"/>
              <joint name="right_e0" type="hinge" axis="0 0 1" limited="true" range="-3.05417993878 3.05417993878" damping="0.7" frictionloss="0.0"/>
              <site name="right_upper_elbow" pos="0 0 0" size="0.01"/>
              <body name="right_lower_elbow" pos="0.069 0 0.26242" euler="-1.57079632679 -1.57079632679 0">
                <inertial pos="0.02611 0.00159 -0.01117" mass="2.07206" fullinertia="0.00711582686 0.01318227876 0.00926852064 0.00036036173 0.0007459496 -0.00019663418"/>
                <joint name="right_e1" type="hinge" axis="0 0 1" limited="true" range="-0.05 2.618" damping="0.7" frictionloss="0.0"/>
                <site name="right_lower_elbow" pos="0 0 0" size="0.01"/>
                <body name="right_upper_forearm" pos="0.10359 0 0" euler="1.57079632679 0 1.57079632679">
                  <inertial pos="-0.00168 0.0046 0.13952" mass="2.24665" fullinertia="0.01667742825 0.01675457264 0.0037463115 0.00018403705 0.00018657629 -0.00064732352"/>
                  <joint name="right_w0" type="hinge" axis="0 0 1" limited="true" range="-3.059 3.059" damping="0.7" frictionloss="0.0"/>
                  <site name="right_upper_forearm" pos="0 0 0" size="0.01"/>
                  <body name="right_lower_forearm" pos="0.01 0 0.2707" euler="-1.57079632679 -1.57079632679 0">
                    <inertial pos="0.06041 0.00697 0.006" mass="1.60979" fullinertia="0.00387607152 0.00700537914 0.0055275524 -0.00044384784 -0.00021115038 0.00015348067"/>
                    <joint name="right_w1" type="hinge" axis="0 0 1" limited="true" range="-1.57079632679 2.094" damping="0.7" frictionloss="0.0"/>
                    <site name="right_lower_forearm" pos="0 0 0" size="0.01"/>
                    <body name="right_wrist" pos="0.115975 0 0" euler="1.57079632679 0 1.57079632679">
                      <inertial pos="0.00198 0.00125 0.01855" mass="0.35093" fullinertia="0.00025289155 0.0002688601 0.0003074118 0.00000575311 -0.00000159345 -0.00000519818"/>
                      <joint name="right_w2" type="hinge" axis="0 0 1" limited="true" range="-3.059 3.059" damping="0.7" frictionloss="0.0"/>
                      <site name="right_wrist" pos="0 0 0" size="0.01"/>
                      <body name="right_hand" pos="0 0 0.11355" euler="0 0 0">
                        <inertial pos="0.01093 0.00042 -0.01532" mass="0.19125" fullinertia="0.00017588 0.00021166377 0.00023745397 0.00000147073 0.0000243633 0.00000172689"/>
                        <site name="right_hand" pos="0 0 0" size="0.01"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <velocity name="right_s0" joint="right_s0" kv="206.7" ctrllimited="true" ctrlrange="-1.5 1.5" forcelimited="true" forcerange="-50.0 50.0"/>
    <velocity name="right_s1" joint="right_s1" kv="152.7" ctrllimited="true" ctrlrange="-1.5 1.5" forcelimited="true" forcerange="-100.0 100.0"/>
    <velocity name="right_e0" joint="right_e0" kv="34.0" ctrllimited="true" ctrlrange="-1.5 1.5" forcelimited="true" forcerange="-50.0 50.0"/>
    <velocity name="right_e1" joint="right_e1" kv="35.2" ctrllimited="true" ctrlrange="-1.5 1.5" forcelimited="true" forcerange="-50.0 50.0"/>
    <velocity name="right_w0" joint="right_w0" kv="0.87" ctrllimited="true" ctrlrange="-4.0 4.0" forcelimited="true" forcerange="-15.0 15.0"/>
    <velocity name="right_w1" joint="right_w1" kv="1.0" ctrllimited="true" ctrlrange="-4.0 4.0" forcelimited="true" forcerange="-15.0 15.0"/>
    <velocity name="right_w2" joint="right_w2" kv="0" ctrllimited="true" ctrlrange="-4.0 4.0" forcelimited="true" forcerange="-15.0 15.0"/>
  </actuator>
</mujoco>
