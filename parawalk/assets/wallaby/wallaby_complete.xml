<!-- Generated from parawalk/robots/wallaby/description.py: edit that file, not this one. -->
<mujoco model="wallaby">
  <compiler angle="radian" autolimits="true" />
  <option timestep="0.002" integrator="implicitfast" />
  <default>
    <geom contype="0" conaffinity="0" group="1" density="0" />
    <default class="collision">
      <geom contype="1" conaffinity="1" group="0" friction="1.0 0.02 0.001" condim="6" priority="1" solref="0.005 1" />
    </default>
  </default>
  <asset>
    <texture name="grid" type="2d" builtin="checker" width="512" height="512" rgb1="0.25 0.3 0.35" rgb2="0.35 0.4 0.45" />
    <material name="grid" texture="grid" texrepeat="8 8" />
  </asset>
  <worldbody>
    <body name="pelvis" pos="0 0 0">
      <inertial pos="0 0 0.08" mass="8.2" diaginertia="0.07899333333 0.03498666667 0.07899333333" />
      <freejoint name="root_joint" />
      <geom name="pelvis_geom" type="box" size="0.08 0.15 0.08" rgba="0.72 0.74 0.7 1" pos="0 0 0.08" />
      <body name="left_yaw_link" pos="0 0.1 -0.05">
        <inertial pos="0 0 -0.03" mass="2.8" diaginertia="0.007933333333 0.005693333333 0.006906666667" />
        <joint name="left_hip_yaw" type="hinge" axis="0 0 1" range="-0.5 0.5" />
        <geom name="left_yaw_link_geom" type="box" size="0.04 0.06 0.05" rgba="0.2 0.2 0.22 1" pos="0 0 -0.03" />
        <geom name="left_yaw_lever_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0.02 0 0.04 0.02" />
        <site name="closure:left_yaw_rod:2" pos="0 0.04 0.02" size="0.004" group="4" />
        <body name="left_hip_cross" pos="0 0 -0.11">
          <inertial pos="0 0 0" mass="0.25" diaginertia="0.0001041666667 0.0001041666667 0.0001041666667" />
          <joint name="left_hip_roll" type="hinge" axis="1 0 0" range="-0.3 0.3" />
          <body name="left_thigh" pos="0 0 0">
            <inertial pos="0 0 -0.04" mass="3.6" diaginertia="0.012 0.01068 0.00732" />
            <joint name="left_hip_pitch" type="hinge" axis="0 1 0" range="-1.3 0.3" />
            <geom name="left_thigh_geom" type="capsule" size="0.03" rgba="0.72 0.74 0.7 1" fromto="0 0 0 0 0 -0.21" />
            <geom name="left_thigh_motors_geom" type="cylinder" size="0.04" rgba="0.2 0.2 0.22 1" fromto="0 -0.06 0 0 0.06 0" />
            <geom name="left_hip_lever_a_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0.045 0 0.04696863564 0.045 -0.01714489037" />
            <geom name="left_hip_lever_b_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 -0.045 0 0.04696863564 -0.045 -0.01714489037" />
            <site name="closure:left_hip_rod_a:2" pos="0.04696863564 0.045 -0.01714489037" size="0.004" group="4" />
            <site name="closure:left_hip_rod_b:2" pos="0.04696863564 -0.045 -0.01714489037" size="0.004" group="4" />
            <body name="left_shin" pos="0 0 -0.21">
              <inertial pos="0 0 -0.1125" mass="0.7" diaginertia="0.003739166667 0.003739166667 0.0001866666667" />
              <joint name="left_knee" type="hinge" axis="0 1 0" range="0.15 1.9" />
              <geom name="left_shin_geom" type="capsule" size="0.022" rgba="0.72 0.74 0.7 1" fromto="0 0 0 0 0 -0.25" />
              <geom name="left_knee_lever_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.02971662682 0 -0.04628090416" />
              <site name="closure:left_knee_rod:2" pos="-0.02971662682 0 -0.04628090416" size="0.004" group="4" />
              <body name="left_ankle" pos="0 0 -0.25">
                <inertial pos="0 0 0" mass="0.05" diaginertia="7.5e-06 7.5e-06 7.5e-06" />
                <joint name="left_ankle_pitch" type="hinge" axis="0 1 0" range="-0.85 0.6" />
                <body name="left_foot" pos="0 0 0">
                  <inertial pos="0.015 0 -0.03" mass="0.4" diaginertia="0.0003 0.0008833333333 0.001123333333" />
                  <joint name="left_ankle_roll" type="hinge" axis="1 0 0" range="-0.35 0.35" />
                  <geom name="left_foot_geom" type="box" size="0.08 0.045 0.01" rgba="0.3 0.35 0.4 1" pos="0.015 0 -0.035" class="collision" />
                  <site name="left_sole" pos="0 0 -0.045" size="0.01" />
                  <site name="closure:left_ankle_rod_a_lower:2" pos="-0.045 0.035 0" size="0.004" group="4" />
                  <site name="closure:left_ankle_rod_b_lower:2" pos="-0.045 -0.035 0" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="left_knee_crank" pos="0 0 0">
              <inertial pos="-0.008104534588 0 -0.01262206477" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
              <joint name="left_knee_motor" type="hinge" axis="0 1 0" range="-0.1 2.5" armature="0.001" />
              <geom name="left_knee_crank_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.02701511529 0 -0.04207354924" />
              <geom name="left_knee_crank_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
              <body name="left_knee_cross" pos="-0.02701511529 0 -0.04207354924">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="left_knee_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="left_knee_rod" pos="0 0 0">
                  <inertial pos="-0.001350755765 0 -0.1071036775" mass="0.05" fullinertia="0.0001911867282 0.0001912170378 6.553096259e-07 0 -2.403300792e-06 0" />
                  <joint name="left_knee_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="left_knee_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.002701511529 0 -0.2142073549" />
                  <site name="closure:left_knee_rod:1" pos="-0.002701511529 0 -0.2142073549" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="left_bellcrank_a" pos="0 0.03 -0.21">
              <inertial pos="0 0 0" mass="0.06" diaginertia="5e-06 2.25e-05 1.85e-05" />
              <joint name="left_bellcrank_a" type="hinge" axis="0 1 0" armature="1e-05" />
              <geom name="left_bellcrank_a_geom" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0.04144774473 0 0.0175238254 0 0 0" />
              <geom name="left_bellcrank_a_geom2" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.04 0 0" />
              <site name="closure:left_ankle_rod_a_upper:2" pos="0.04144774473 0 0.0175238254" size="0.004" group="4" />
              <body name="left_ankle_a_lower_cross" pos="-0.04 0 0">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="left_ankle_a_lower_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="left_ankle_a_lower_rod" pos="0 0 0">
                  <inertial pos="-0.0025 0.0025 -0.125" mass="0.05" fullinertia="0.0002605210831 0.0002605210831 8.32833733e-07 1.039168665e-07 -5.195843325e-06 5.195843325e-06" />
                  <joint name="left_ankle_a_lower_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="left_ankle_a_lower_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.005 0.005 -0.25" />
                  <site name="closure:left_ankle_rod_a_lower:1" pos="-0.005 0.005 -0.25" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="left_ankle_crank_a" pos="0 0.03 0">
              <inertial pos="0.01243432342 0 0.005257147621" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
              <joint name="left_ankle_motor_a" type="hinge" axis="0 1 0" range="-1 2.9" armature="0.001" />
              <geom name="left_ankle_crank_a_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04144774473 0 0.0175238254" />
              <geom name="left_ankle_crank_a_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
              <body name="left_ankle_a_upper_cross" pos="0.04144774473 0 0.0175238254">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="left_ankle_a_upper_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="left_ankle_a_upper_rod" pos="0 0 0">
                  <inertial pos="0 0 -0.105" mass="0.05" fullinertia="0.00018375 0.00018375 6.25e-07 0 0 0" />
                  <joint name="left_ankle_a_upper_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="left_ankle_a_upper_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0 0 -0.21" />
                  <site name="closure:left_ankle_rod_a_upper:1" pos="0 0 -0.21" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="left_bellcrank_b" pos="0 -0.03 -0.21">
              <inertial pos="0 0 0" mass="0.06" diaginertia="5e-06 2.25e-05 1.85e-05" />
              <joint name="left_bellcrank_b" type="hinge" axis="0 1 0" armature="1e-05" />
              <geom name="left_bellcrank_b_geom" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0.04144774473 0 0.0175238254 0 0 0" />
              <geom name="left_bellcrank_b_geom2" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.04 0 0" />
              <site name="closure:left_ankle_rod_b_upper:2" pos="0.04144774473 0 0.0175238254" size="0.004" group="4" />
              <body name="left_ankle_b_lower_cross" pos="-0.04 0 0">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="left_ankle_b_lower_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="left_ankle_b_lower_rod" pos="0 0 0">
                  <inertial pos="-0.0025 -0.0025 -0.125" mass="0.05" fullinertia="0.0002605210831 0.0002605210831 8.32833733e-07 -1.039168665e-07 -5.195843325e-06 -5.195843325e-06" />
                  <joint name="left_ankle_b_lower_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="left_ankle_b_lower_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.005 -0.005 -0.25" />
                  <site name="closure:left_ankle_rod_b_lower:1" pos="-0.005 -0.005 -0.25" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="left_ankle_crank_b" pos="0 -0.03 0">
              <inertial pos="0.01243432342 0 0.005257147621" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
              <joint name="left_ankle_motor_b" type="hinge" axis="0 1 0" range="-1 2.9" armature="0.001" />
              <geom name="left_ankle_crank_b_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04144774473 0 0.0175238254" />
              <geom name="left_ankle_crank_b_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
              <body name="left_ankle_b_upper_cross" pos="0.04144774473 0 0.0175238254">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="left_ankle_b_upper_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="left_ankle_b_upper_rod" pos="0 0 0">
                  <inertial pos="0 0 -0.105" mass="0.05" fullinertia="0.00018375 0.00018375 6.25e-07 0 0 0" />
                  <joint name="left_ankle_b_upper_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="left_ankle_b_upper_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0 0 -0.21" />
                  <site name="closure:left_ankle_rod_b_upper:1" pos="0 0 -0.21" size="0.004" group="4" />
                </body>
              </body>
            </body>
          </body>
        </body>
        <body name="left_hip_crank_a" pos="0 0.045 -0.02">
          <inertial pos="0.01268153162 0 -0.004629120401" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
          <joint name="left_hip_motor_a" type="hinge" axis="0 1 0" range="-2.3 1" armature="0.001" />
          <geom name="left_hip_crank_a_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04227177208 0 -0.01543040134" />
          <geom name="left_hip_crank_a_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
          <body name="left_hip_a_cross" pos="0.04227177208 0 -0.01543040134">
            <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
            <joint name="left_hip_a_u1" type="hinge" axis="0 1 0" armature="1e-05" />
            <body name="left_hip_a_rod" pos="0 0 0">
              <inertial pos="0.002348431782 0 -0.04585724452" mass="0.05" fullinertia="3.504974945e-05 3.514003344e-05 7.152839967e-07 0 1.762953194e-06 0" />
              <joint name="left_hip_a_u2" type="hinge" axis="1 0 0" armature="1e-05" />
              <geom name="left_hip_a_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.004696863564 0 -0.09171448904" />
              <site name="closure:left_hip_rod_a:1" pos="0.004696863564 0 -0.09171448904" size="0.004" group="4" />
            </body>
          </body>
        </body>
        <body name="left_hip_crank_b" pos="0 -0.045 -0.02">
          <inertial pos="0.01268153162 0 -0.004629120401" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
          <joint name="left_hip_motor_b" type="hinge" axis="0 1 0" range="-2.3 1" armature="0.001" />
          <geom name="left_hip_crank_b_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04227177208 0 -0.01543040134" />
          <geom name="left_hip_crank_b_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
          <body name="left_hip_b_cross" pos="0.04227177208 0 -0.01543040134">
            <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
            <joint name="left_hip_b_u1" type="hinge" axis="0 1 0" armature="1e-05" />
            <body name="left_hip_b_rod" pos="0 0 0">
              <inertial pos="0.002348431782 0 -0.04585724452" mass="0.05" fullinertia="3.504974945e-05 3.514003344e-05 7.152839967e-07 0 1.762953194e-06 0" />
              <joint name="left_hip_b_u2" type="hinge" axis="1 0 0" armature="1e-05" />
              <geom name="left_hip_b_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.004696863564 0 -0.09171448904" />
              <site name="closure:left_hip_rod_b:1" pos="0.004696863564 0 -0.09171448904" size="0.004" group="4" />
            </body>
          </body>
        </body>
      </body>
      <body name="left_yaw_crank" pos="-0.1 0.1 -0.03">
        <inertial pos="0 0.009 0" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
        <joint name="left_yaw_motor" type="hinge" axis="0 0 1" range="-0.9 0.9" armature="0.001" />
        <geom name="left_yaw_crank_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0 0.03 0" />
        <geom name="left_yaw_crank_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 0 -0.012 0 0 0.012" />
        <body name="left_yaw_cross" pos="0 0.03 0">
          <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
          <joint name="left_yaw_u1" type="hinge" axis="0 0 1" armature="1e-05" />
          <body name="left_yaw_rod" pos="0 0 0">
            <inertial pos="0.05 0.005 0" mass="0.05" fullinertia="1.035478548e-06 4.167285479e-05 4.208333333e-05 -4.104785479e-06 0 0" />
            <joint name="left_yaw_u2" type="hinge" axis="0 1 0" armature="1e-05" />
            <geom name="left_yaw_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.1 0.01 0" />
            <site name="closure:left_yaw_rod:1" pos="0.1 0.01 0" size="0.004" group="4" />
          </body>
        </body>
      </body>
      <body name="right_yaw_link" pos="0 -0.1 -0.05">
        <inertial pos="0 0 -0.03" mass="2.8" diaginertia="0.007933333333 0.005693333333 0.006906666667" />
        <joint name="right_hip_yaw" type="hinge" axis="0 0 1" range="-0.5 0.5" />
        <geom name="right_yaw_link_geom" type="box" size="0.04 0.06 0.05" rgba="0.2 0.2 0.22 1" pos="0 0 -0.03" />
        <geom name="right_yaw_lever_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0.02 0 -0.04 0.02" />
        <site name="closure:right_yaw_rod:2" pos="0 -0.04 0.02" size="0.004" group="4" />
        <body name="right_hip_cross" pos="0 0 -0.11">
          <inertial pos="0 0 0" mass="0.25" diaginertia="0.0001041666667 0.0001041666667 0.0001041666667" />
          <joint name="right_hip_roll" type="hinge" axis="1 0 0" range="-0.3 0.3" />
          <body name="right_thigh" pos="0 0 0">
            <inertial pos="0 0 -0.04" mass="3.6" diaginertia="0.012 0.01068 0.00732" />
            <joint name="right_hip_pitch" type="hinge" axis="0 1 0" range="-1.3 0.3" />
            <geom name="right_thigh_geom" type="capsule" size="0.03" rgba="0.72 0.74 0.7 1" fromto="0 0 0 0 0 -0.21" />
            <geom name="right_thigh_motors_geom" type="cylinder" size="0.04" rgba="0.2 0.2 0.22 1" fromto="0 -0.06 0 0 0.06 0" />
            <geom name="right_hip_lever_a_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 -0.045 0 0.04696863564 -0.045 -0.01714489037" />
            <geom name="right_hip_lever_b_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0.045 0 0.04696863564 0.045 -0.01714489037" />
            <site name="closure:right_hip_rod_a:2" pos="0.04696863564 -0.045 -0.01714489037" size="0.004" group="4" />
            <site name="closure:right_hip_rod_b:2" pos="0.04696863564 0.045 -0.01714489037" size="0.004" group="4" />
            <body name="right_shin" pos="0 0 -0.21">
              <inertial pos="0 0 -0.1125" mass="0.7" diaginertia="0.003739166667 0.003739166667 0.0001866666667" />
              <joint name="right_knee" type="hinge" axis="0 1 0" range="0.15 1.9" />
              <geom name="right_shin_geom" type="capsule" size="0.022" rgba="0.72 0.74 0.7 1" fromto="0 0 0 0 0 -0.25" />
              <geom name="right_knee_lever_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.02971662682 0 -0.04628090416" />
              <site name="closure:right_knee_rod:2" pos="-0.02971662682 0 -0.04628090416" size="0.004" group="4" />
              <body name="right_ankle" pos="0 0 -0.25">
                <inertial pos="0 0 0" mass="0.05" diaginertia="7.5e-06 7.5e-06 7.5e-06" />
                <joint name="right_ankle_pitch" type="hinge" axis="0 1 0" range="-0.85 0.6" />
                <body name="right_foot" pos="0 0 0">
                  <inertial pos="0.015 0 -0.03" mass="0.4" diaginertia="0.0003 0.0008833333333 0.001123333333" />
                  <joint name="right_ankle_roll" type="hinge" axis="1 0 0" range="-0.35 0.35" />
                  <geom name="right_foot_geom" type="box" size="0.08 0.045 0.01" rgba="0.3 0.35 0.4 1" pos="0.015 0 -0.035" class="collision" />
                  <site name="right_sole" pos="0 0 -0.045" size="0.01" />
                  <site name="closure:right_ankle_rod_a_lower:2" pos="-0.045 -0.035 0" size="0.004" group="4" />
                  <site name="closure:right_ankle_rod_b_lower:2" pos="-0.045 0.035 0" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="right_knee_crank" pos="0 0 0">
              <inertial pos="-0.008104534588 0 -0.01262206477" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
              <joint name="right_knee_motor" type="hinge" axis="0 1 0" range="-0.1 2.5" armature="0.001" />
              <geom name="right_knee_crank_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.02701511529 0 -0.04207354924" />
              <geom name="right_knee_crank_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
              <body name="right_knee_cross" pos="-0.02701511529 0 -0.04207354924">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="right_knee_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="right_knee_rod" pos="0 0 0">
                  <inertial pos="-0.001350755765 0 -0.1071036775" mass="0.05" fullinertia="0.0001911867282 0.0001912170378 6.553096259e-07 0 -2.403300792e-06 0" />
                  <joint name="right_knee_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="right_knee_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.002701511529 0 -0.2142073549" />
                  <site name="closure:right_knee_rod:1" pos="-0.002701511529 0 -0.2142073549" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="right_bellcrank_a" pos="0 -0.03 -0.21">
              <inertial pos="0 0 0" mass="0.06" diaginertia="5e-06 2.25e-05 1.85e-05" />
              <joint name="right_bellcrank_a" type="hinge" axis="0 1 0" armature="1e-05" />
              <geom name="right_bellcrank_a_geom" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0.04144774473 0 0.0175238254 0 0 0" />
              <geom name="right_bellcrank_a_geom2" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.04 0 0" />
              <site name="closure:right_ankle_rod_a_upper:2" pos="0.04144774473 0 0.0175238254" size="0.004" group="4" />
              <body name="right_ankle_a_lower_cross" pos="-0.04 0 0">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="right_ankle_a_lower_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="right_ankle_a_lower_rod" pos="0 0 0">
                  <inertial pos="-0.0025 -0.0025 -0.125" mass="0.05" fullinertia="0.0002605210831 0.0002605210831 8.32833733e-07 -1.039168665e-07 -5.195843325e-06 -5.195843325e-06" />
                  <joint name="right_ankle_a_lower_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="right_ankle_a_lower_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.005 -0.005 -0.25" />
                  <site name="closure:right_ankle_rod_a_lower:1" pos="-0.005 -0.005 -0.25" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="right_ankle_crank_a" pos="0 -0.03 0">
              <inertial pos="0.01243432342 0 0.005257147621" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
              <joint name="right_ankle_motor_a" type="hinge" axis="0 1 0" range="-1 2.9" armature="0.001" />
              <geom name="right_ankle_crank_a_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04144774473 0 0.0175238254" />
              <geom name="right_ankle_crank_a_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
              <body name="right_ankle_a_upper_cross" pos="0.04144774473 0 0.0175238254">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="right_ankle_a_upper_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="right_ankle_a_upper_rod" pos="0 0 0">
                  <inertial pos="0 0 -0.105" mass="0.05" fullinertia="0.00018375 0.00018375 6.25e-07 0 0 0" />
                  <joint name="right_ankle_a_upper_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="right_ankle_a_upper_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0 0 -0.21" />
                  <site name="closure:right_ankle_rod_a_upper:1" pos="0 0 -0.21" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="right_bellcrank_b" pos="0 0.03 -0.21">
              <inertial pos="0 0 0" mass="0.06" diaginertia="5e-06 2.25e-05 1.85e-05" />
              <joint name="right_bellcrank_b" type="hinge" axis="0 1 0" armature="1e-05" />
              <geom name="right_bellcrank_b_geom" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0.04144774473 0 0.0175238254 0 0 0" />
              <geom name="right_bellcrank_b_geom2" type="capsule" size="0.006" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.04 0 0" />
              <site name="closure:right_ankle_rod_b_upper:2" pos="0.04144774473 0 0.0175238254" size="0.004" group="4" />
              <body name="right_ankle_b_lower_cross" pos="-0.04 0 0">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="right_ankle_b_lower_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="right_ankle_b_lower_rod" pos="0 0 0">
                  <inertial pos="-0.0025 0.0025 -0.125" mass="0.05" fullinertia="0.0002605210831 0.0002605210831 8.32833733e-07 1.039168665e-07 -5.195843325e-06 5.195843325e-06" />
                  <joint name="right_ankle_b_lower_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="right_ankle_b_lower_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 -0.005 0.005 -0.25" />
                  <site name="closure:right_ankle_rod_b_lower:1" pos="-0.005 0.005 -0.25" size="0.004" group="4" />
                </body>
              </body>
            </body>
            <body name="right_ankle_crank_b" pos="0 0.03 0">
              <inertial pos="0.01243432342 0 0.005257147621" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
              <joint name="right_ankle_motor_b" type="hinge" axis="0 1 0" range="-1 2.9" armature="0.001" />
              <geom name="right_ankle_crank_b_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04144774473 0 0.0175238254" />
              <geom name="right_ankle_crank_b_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
              <body name="right_ankle_b_upper_cross" pos="0.04144774473 0 0.0175238254">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
                <joint name="right_ankle_b_upper_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="right_ankle_b_upper_rod" pos="0 0 0">
                  <inertial pos="0 0 -0.105" mass="0.05" fullinertia="0.00018375 0.00018375 6.25e-07 0 0 0" />
                  <joint name="right_ankle_b_upper_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="right_ankle_b_upper_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0 0 -0.21" />
                  <site name="closure:right_ankle_rod_b_upper:1" pos="0 0 -0.21" size="0.004" group="4" />
                </body>
              </body>
            </body>
          </body>
        </body>
        <body name="right_hip_crank_a" pos="0 -0.045 -0.02">
          <inertial pos="0.01268153162 0 -0.004629120401" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
          <joint name="right_hip_motor_a" type="hinge" axis="0 1 0" range="-2.3 1" armature="0.001" />
          <geom name="right_hip_crank_a_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04227177208 0 -0.01543040134" />
          <geom name="right_hip_crank_a_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
          <body name="right_hip_a_cross" pos="0.04227177208 0 -0.01543040134">
            <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
            <joint name="right_hip_a_u1" type="hinge" axis="0 1 0" armature="1e-05" />
            <body name="right_hip_a_rod" pos="0 0 0">
              <inertial pos="0.002348431782 0 -0.04585724452" mass="0.05" fullinertia="3.504974945e-05 3.514003344e-05 7.152839967e-07 0 1.762953194e-06 0" />
              <joint name="right_hip_a_u2" type="hinge" axis="1 0 0" armature="1e-05" />
              <geom name="right_hip_a_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.004696863564 0 -0.09171448904" />
              <site name="closure:right_hip_rod_a:1" pos="0.004696863564 0 -0.09171448904" size="0.004" group="4" />
            </body>
          </body>
        </body>
        <body name="right_hip_crank_b" pos="0 0.045 -0.02">
          <inertial pos="0.01268153162 0 -0.004629120401" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
          <joint name="right_hip_motor_b" type="hinge" axis="0 1 0" range="-2.3 1" armature="0.001" />
          <geom name="right_hip_crank_b_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.04227177208 0 -0.01543040134" />
          <geom name="right_hip_crank_b_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 -0.012 0 0 0.012 0" />
          <body name="right_hip_b_cross" pos="0.04227177208 0 -0.01543040134">
            <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
            <joint name="right_hip_b_u1" type="hinge" axis="0 1 0" armature="1e-05" />
            <body name="right_hip_b_rod" pos="0 0 0">
              <inertial pos="0.002348431782 0 -0.04585724452" mass="0.05" fullinertia="3.504974945e-05 3.514003344e-05 7.152839967e-07 0 1.762953194e-06 0" />
              <joint name="right_hip_b_u2" type="hinge" axis="1 0 0" armature="1e-05" />
              <geom name="right_hip_b_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.004696863564 0 -0.09171448904" />
              <site name="closure:right_hip_rod_b:1" pos="0.004696863564 0 -0.09171448904" size="0.004" group="4" />
            </body>
          </body>
        </body>
      </body>
      <body name="right_yaw_crank" pos="-0.1 -0.1 -0.03">
        <inertial pos="0 -0.009 0" mass="0.1" diaginertia="1.5e-05 1.5e-05 1.5e-05" />
        <joint name="right_yaw_motor" type="hinge" axis="0 0 1" range="-0.9 0.9" armature="0.001" />
        <geom name="right_yaw_crank_geom" type="capsule" size="0.007" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0 -0.03 0" />
        <geom name="right_yaw_crank_motor_geom" type="cylinder" size="0.025" rgba="0.2 0.2 0.22 1" fromto="0 0 -0.012 0 0 0.012" />
        <body name="right_yaw_cross" pos="0 -0.03 0">
          <inertial pos="0 0 0" mass="0.005" diaginertia="1.2e-07 1.2e-07 1.2e-07" />
          <joint name="right_yaw_u1" type="hinge" axis="0 0 1" armature="1e-05" />
          <body name="right_yaw_rod" pos="0 0 0">
            <inertial pos="0.05 -0.005 0" mass="0.05" fullinertia="1.035478548e-06 4.167285479e-05 4.208333333e-05 4.104785479e-06 0 0" />
            <joint name="right_yaw_u2" type="hinge" axis="0 1 0" armature="1e-05" />
            <geom name="right_yaw_rod_geom" type="capsule" size="0.005" rgba="0.2 0.55 0.75 1" fromto="0 0 0 0.1 -0.01 0" />
            <site name="closure:right_yaw_rod:1" pos="0.1 -0.01 0" size="0.004" group="4" />
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="left_knee_rod" site1="closure:left_knee_rod:1" site2="closure:left_knee_rod:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_ankle_rod_a_lower" site1="closure:left_ankle_rod_a_lower:1" site2="closure:left_ankle_rod_a_lower:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_ankle_rod_a_upper" site1="closure:left_ankle_rod_a_upper:1" site2="closure:left_ankle_rod_a_upper:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_ankle_rod_b_lower" site1="closure:left_ankle_rod_b_lower:1" site2="closure:left_ankle_rod_b_lower:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_ankle_rod_b_upper" site1="closure:left_ankle_rod_b_upper:1" site2="closure:left_ankle_rod_b_upper:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_hip_rod_a" site1="closure:left_hip_rod_a:1" site2="closure:left_hip_rod_a:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_hip_rod_b" site1="closure:left_hip_rod_b:1" site2="closure:left_hip_rod_b:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="left_yaw_rod" site1="closure:left_yaw_rod:1" site2="closure:left_yaw_rod:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_knee_rod" site1="closure:right_knee_rod:1" site2="closure:right_knee_rod:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_ankle_rod_a_lower" site1="closure:right_ankle_rod_a_lower:1" site2="closure:right_ankle_rod_a_lower:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_ankle_rod_a_upper" site1="closure:right_ankle_rod_a_upper:1" site2="closure:right_ankle_rod_a_upper:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_ankle_rod_b_lower" site1="closure:right_ankle_rod_b_lower:1" site2="closure:right_ankle_rod_b_lower:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_ankle_rod_b_upper" site1="closure:right_ankle_rod_b_upper:1" site2="closure:right_ankle_rod_b_upper:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_hip_rod_a" site1="closure:right_hip_rod_a:1" site2="closure:right_hip_rod_a:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_hip_rod_b" site1="closure:right_hip_rod_b:1" site2="closure:right_hip_rod_b:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <connect name="right_yaw_rod" site1="closure:right_yaw_rod:1" site2="closure:right_yaw_rod:2" solref="0.004 1" solimp="0.99 0.999 0.0001" />
  </equality>
  <actuator>
    <general name="left_yaw_motor" joint="left_yaw_motor" gainprm="150" biastype="affine" biasprm="0 -150 -1.913043478" damping="2.086956522" forcerange="-48 48" />
    <general name="left_hip_motor_a" joint="left_hip_motor_a" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="left_hip_motor_b" joint="left_hip_motor_b" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="left_knee_motor" joint="left_knee_motor" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="left_ankle_motor_a" joint="left_ankle_motor_a" gainprm="60" biastype="affine" biasprm="0 -60 -0" damping="2.086956522" forcerange="-48 48" />
    <general name="left_ankle_motor_b" joint="left_ankle_motor_b" gainprm="60" biastype="affine" biasprm="0 -60 -0" damping="2.086956522" forcerange="-48 48" />
    <general name="right_yaw_motor" joint="right_yaw_motor" gainprm="150" biastype="affine" biasprm="0 -150 -1.913043478" damping="2.086956522" forcerange="-48 48" />
    <general name="right_hip_motor_a" joint="right_hip_motor_a" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="right_hip_motor_b" joint="right_hip_motor_b" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="right_knee_motor" joint="right_knee_motor" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="right_ankle_motor_a" joint="right_ankle_motor_a" gainprm="60" biastype="affine" biasprm="0 -60 -0" damping="2.086956522" forcerange="-48 48" />
    <general name="right_ankle_motor_b" joint="right_ankle_motor_b" gainprm="60" biastype="affine" biasprm="0 -60 -0" damping="2.086956522" forcerange="-48 48" />
  </actuator>
  <custom>
    <numeric name="velocity_limit:left_yaw_motor" data="23" />
    <numeric name="velocity_limit:left_hip_motor_a" data="20" />
    <numeric name="velocity_limit:left_hip_motor_b" data="20" />
    <numeric name="velocity_limit:left_knee_motor" data="20" />
    <numeric name="velocity_limit:left_ankle_motor_a" data="23" />
    <numeric name="velocity_limit:left_ankle_motor_b" data="23" />
    <numeric name="velocity_limit:right_yaw_motor" data="23" />
    <numeric name="velocity_limit:right_hip_motor_a" data="20" />
    <numeric name="velocity_limit:right_hip_motor_b" data="20" />
    <numeric name="velocity_limit:right_knee_motor" data="20" />
    <numeric name="velocity_limit:right_ankle_motor_a" data="23" />
    <numeric name="velocity_limit:right_ankle_motor_b" data="23" />
  </custom>
  <sensor>
    <framepos name="left_sole_pos" objtype="site" objname="left_sole" />
    <framepos name="right_sole_pos" objtype="site" objname="right_sole" />
  </sensor>
  <keyframe>
    <key name="home" qpos="0 0 0.59716128014737269 1 0 0 0 0 0 -0.55000000000000004 1.1000000000000001 -0.55000000000000004 0 1.1940220936177526 -1.1801932688130004 0 0.47068765295150244 0.63341774999583467 -1.0313219990339783e-17 0.47068765295150333 -0.47068765295150344 0 0.47068765295150244 0.63341774999583467 9.1352789643416417e-19 0.47068765295150333 -0.47068765295150344 0 -0.61076334537399524 0.60173573724863616 0 -0.61076334537399524 0.60173573724863616 0 0 0 2.7581556171310453e-17 0 0 -0.55000000000000004 1.1000000000000001 -0.55000000000000004 0 1.1940220936177526 -1.1801932688130004 0 0.47068765295150244 0.63341774999583467 7.1815717061159867e-18 0.47068765295150333 -0.47068765295150344 0 0.47068765295150244 0.63341774999583467 -1.0894964146878839e-17 0.47068765295150333 -0.47068765295150355 0 -0.61076334537399524 0.60173573724863616 0 -0.61076334537399524 0.60173573724863616 0 0 0 1.8760265133004707e-17" />
  </keyframe>
</mujoco>
