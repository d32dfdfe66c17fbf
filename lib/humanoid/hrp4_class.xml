<!--
  steplab's HRP-4-class humanoid (docs/humanoid.md). Written for steplab, not
  derived from any other model file. Units: m, kg, s, rad, N, N·m.

  Floating base (the pelvis), two 6-DoF legs (hip yaw/roll/pitch, knee, ankle
  pitch/roll), a torso welded to the pelvis that carries the arms and head
  (arms fixed: part of the torso's rigid body). Total mass 39 kg, the CoM at
  0.75 m in the walking posture (keyframe "walk"), rectangular soles of
  0.20 x 0.10 m (larger than the hrp4_seed ZMP box d_z = 0.08 x 0.08 m).
  The hips are 0.20 m apart, the preset's nominal foot distance ell.

  Contacts: four small spheres at the corners of each sole make the foot's
  contact with the floor (contype 2 collides with the floor only, so the legs
  never collide with each other); every other body has collision geoms too,
  so that a fall touches the floor and is seen (sim: a body other than a foot
  on the ground). Torque limits (actuator ctrlrange) and joint ranges are
  those of an HRP-4-class robot, assumptions documented in docs/humanoid.md.
  Physics at 1 kHz.
-->
<mujoco model="steplab_hrp4_class">
  <compiler angle="radian" autolimits="true" inertiafromgeom="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>

  <default>
    <joint armature="0.02" damping="0" limited="true"/>
    <geom contype="2" conaffinity="1" condim="3" friction="1 0.005 0.0001"
          rgba="0.7 0.7 0.75 1"/>
    <motor ctrllimited="true"/>
    <default class="sole_corner">
      <geom type="sphere" size="0.005" mass="0.01" rgba="0.2 0.2 0.2 1"/>
    </default>
  </default>

  <worldbody>
    <geom name="floor" type="plane" size="50 50 0.1" contype="1" conaffinity="1"
          rgba="0.85 0.85 0.85 1"/>
    <body name="pelvis" pos="0 0 0.72">
      <freejoint name="root"/>
      <geom name="pelvis_geom" type="box" size="0.08 0.12 0.05" pos="0 0 0.05" mass="6"/>
      <body name="torso" pos="0 0 0.10">
        <!-- trunk, chest, head and both (fixed) arms: 19 kg -->
        <geom name="trunk_geom" type="box" size="0.09 0.12 0.17" pos="-0.035 0 0.17" mass="12.5"/>
        <geom name="head_geom" type="sphere" size="0.09" pos="-0.035 0 0.46" mass="2.5"/>
        <geom name="l_arm_geom" type="capsule" size="0.035" fromto="-0.035 0.17 0.30 -0.035 0.19 -0.05"
              mass="2"/>
        <geom name="r_arm_geom" type="capsule" size="0.035" fromto="-0.035 -0.17 0.30 -0.035 -0.19 -0.05"
              mass="2"/>
        <site name="head" pos="-0.035 0 0.55" size="0.01"/>
      </body>
      <body name="l_thigh" pos="0 0.1 0">
        <joint name="l_hip_yaw" type="hinge" axis="0 0 1" range="-0.785 0.785"/>
        <joint name="l_hip_roll" type="hinge" axis="1 0 0" range="-0.52 0.785"/>
        <joint name="l_hip_pitch" type="hinge" axis="0 1 0" range="-2.09 0.785"/>
        <site name="l_hip" pos="0 0 0" size="0.01"/>
        <geom name="l_thigh_geom" type="capsule" size="0.045" fromto="0 0 -0.04 0 0 -0.30"
              mass="3.5"/>
        <body name="l_shank" pos="0 0 -0.34">
          <joint name="l_knee" type="hinge" axis="0 1 0" range="0 2.62"/>
          <site name="l_knee" pos="0 0 0" size="0.01"/>
          <geom name="l_shank_geom" type="capsule" size="0.04" fromto="0 0 -0.04 0 0 -0.30"
                mass="2.5"/>
          <body name="l_foot" pos="0 0 -0.34">
            <joint name="l_ankle_pitch" type="hinge" axis="0 1 0" range="-1.31 0.785"/>
            <joint name="l_ankle_roll" type="hinge" axis="1 0 0" range="-0.52 0.52"/>
            <site name="l_ankle" pos="0 0 0" size="0.01"/>
            <site name="l_sole" pos="0 0 -0.09" size="0.01"/>
            <geom name="l_foot_geom" type="box" size="0.095 0.045 0.02" pos="0 0 -0.06"
                  mass="0.96"/>
            <geom name="l_sole_0" class="sole_corner" pos="0.095 0.045 -0.085"/>
            <geom name="l_sole_1" class="sole_corner" pos="-0.095 0.045 -0.085"/>
            <geom name="l_sole_2" class="sole_corner" pos="-0.095 -0.045 -0.085"/>
            <geom name="l_sole_3" class="sole_corner" pos="0.095 -0.045 -0.085"/>
          </body>
        </body>
      </body>
      <body name="r_thigh" pos="0 -0.1 0">
        <joint name="r_hip_yaw" type="hinge" axis="0 0 1" range="-0.785 0.785"/>
        <joint name="r_hip_roll" type="hinge" axis="1 0 0" range="-0.785 0.52"/>
        <joint name="r_hip_pitch" type="hinge" axis="0 1 0" range="-2.09 0.785"/>
        <site name="r_hip" pos="0 0 0" size="0.01"/>
        <geom name="r_thigh_geom" type="capsule" size="0.045" fromto="0 0 -0.04 0 0 -0.30"
              mass="3.5"/>
        <body name="r_shank" pos="0 0 -0.34">
          <joint name="r_knee" type="hinge" axis="0 1 0" range="0 2.62"/>
          <site name="r_knee" pos="0 0 0" size="0.01"/>
          <geom name="r_shank_geom" type="capsule" size="0.04" fromto="0 0 -0.04 0 0 -0.30"
                mass="2.5"/>
          <body name="r_foot" pos="0 0 -0.34">
            <joint name="r_ankle_pitch" type="hinge" axis="0 1 0" range="-1.31 0.785"/>
            <joint name="r_ankle_roll" type="hinge" axis="1 0 0" range="-0.52 0.52"/>
            <site name="r_ankle" pos="0 0 0" size="0.01"/>
            <site name="r_sole" pos="0 0 -0.09" size="0.01"/>
            <geom name="r_foot_geom" type="box" size="0.095 0.045 0.02" pos="0 0 -0.06"
                  mass="0.96"/>
            <geom name="r_sole_0" class="sole_corner" pos="0.095 0.045 -0.085"/>
            <geom name="r_sole_1" class="sole_corner" pos="-0.095 0.045 -0.085"/>
            <geom name="r_sole_2" class="sole_corner" pos="-0.095 -0.045 -0.085"/>
            <geom name="r_sole_3" class="sole_corner" pos="0.095 -0.045 -0.085"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- The walking posture: hips 0.72 m above the floor, knees bent 0.771 rad,
       soles flat on the floor under the hips. -->
  <keyframe>
    <key name="walk" qpos="0 0 0.72 1 0 0 0
                           0 0 -0.3857 0.7714 -0.3857 0
                           0 0 -0.3857 0.7714 -0.3857 0"/>
  </keyframe>

  <actuator>
    <motor name="l_hip_yaw" joint="l_hip_yaw" ctrlrange="-60 60"/>
    <motor name="l_hip_roll" joint="l_hip_roll" ctrlrange="-150 150"/>
    <motor name="l_hip_pitch" joint="l_hip_pitch" ctrlrange="-150 150"/>
    <motor name="l_knee" joint="l_knee" ctrlrange="-200 200"/>
    <motor name="l_ankle_pitch" joint="l_ankle_pitch" ctrlrange="-120 120"/>
    <motor name="l_ankle_roll" joint="l_ankle_roll" ctrlrange="-80 80"/>
    <motor name="r_hip_yaw" joint="r_hip_yaw" ctrlrange="-60 60"/>
    <motor name="r_hip_roll" joint="r_hip_roll" ctrlrange="-150 150"/>
    <motor name="r_hip_pitch" joint="r_hip_pitch" ctrlrange="-150 150"/>
    <motor name="r_knee" joint="r_knee" ctrlrange="-200 200"/>
    <motor name="r_ankle_pitch" joint="r_ankle_pitch" ctrlrange="-120 120"/>
    <motor name="r_ankle_roll" joint="r_ankle_roll" ctrlrange="-80 80"/>
  </actuator>
</mujoco>
