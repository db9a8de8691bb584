<!-- Generated from parawalk/robots/battobot/description.py: edit that file, not this one. -->
<mujoco model="battobot">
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
      <inertial pos="-6e-06 0.000161 0.083143" mass="8.162824" fullinertia="0.10446963 0.0507058 0.06394393 1e-07 2.72e-06 0.0001622" />
      <freejoint name="root_joint" />
      <geom name="pelvis_geom" type="box" size="0.08 0.15 0.08" rgba="0.75 0.75 0.78 1" pos="0 0 0.08" />
      <body name="left_hip_yaw_link" pos="0 0.125 -0.05125">
        <inertial pos="-0.091206 6e-05 -0.131236" mass="2.640798" fullinertia="0.00463022 0.00571727 0.00364993 -7.98e-06 -0.00127198 -2.974e-05" />
        <joint name="left_hip_yaw" type="hinge" axis="0 0 1" range="-0.6 0.6" armature="0.001" />
        <geom name="left_hip_yaw_geom" type="box" size="0.04 0.035 0.025" rgba="0.2 0.2 0.22 1" pos="0 0 -0.025" />
        <body name="left_hip_roll_link" pos="-0.048 0 -0.1385">
          <inertial pos="0.074705 0.053389 4.1e-05" mass="2.251209" fullinertia="0.00286994 0.00238824 0.00319869 -0.00033416 5e-07 5.3e-06" />
          <joint name="left_hip_roll" type="hinge" axis="1 0 0" range="-0.5236 0.5236" armature="0.001" />
          <geom name="left_hip_roll_geom" type="box" size="0.045 0.04 0.035" rgba="0.2 0.2 0.22 1" pos="0.04 0 0" />
          <body name="left_thigh" pos="0.0775 0.01 0">
            <inertial pos="-0.000473 -0.060279 -0.015623" mass="1.65953" fullinertia="0.00429054 0.00400607 0.00115859 3.04e-05 -3.997e-05 0.00103469" />
            <joint name="left_hip_pitch" type="hinge" axis="0 1 0" range="-1.6 1.4742" armature="0.001" />
            <geom name="left_thigh_geom" type="capsule" size="0.035" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 0.0065 -0.17" />
            <body name="left_shin" pos="0 0.0065 -0.17">
              <inertial pos="0.002787 -0.016265 -0.089602" mass="1.45034" fullinertia="0.00738657 0.0075066 0.00055592 -9.05e-06 -0.00054652 -7.784e-05" />
              <joint name="left_knee" type="hinge" axis="0 1 0" range="-0.351 2.3" />
              <geom name="left_shin_geom" type="capsule" size="0.03" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 0 -0.25" />
              <geom name="left_knee_lever_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 -0.03 0 0.039998 -0.03 0.06" />
              <body name="left_ankle" pos="0 0 -0.25">
                <inertial pos="-0.001604 -0.018104 -0.01" mass="0.070022" fullinertia="1.559e-05 1.559e-05 1.151e-05 1.8e-07 -1.12e-06 1.12e-06" />
                <joint name="left_ankle_pitch" type="hinge" axis="0 1 0" range="-1.3 0.35" />
                <body name="left_foot" pos="0.0165 -0.0165 -0.02">
                  <inertial pos="-0.035241 0 -0.011915" mass="0.30331" fullinertia="0.00018808 0.00039207 0.0005294 0 -1.181e-05 0" />
                  <joint name="left_ankle_roll" type="hinge" axis="1 0 0" range="-0.4 0.4" />
                  <geom name="left_foot_geom" type="box" size="0.07 0.048 0.01" rgba="0.3 0.35 0.4 1" pos="-0.0211 0 -0.013" class="collision" />
                  <site name="left_sole" pos="-0.015 0 -0.023" size="0.01" />
                  <body name="left_ankle_rod_a_lower" pos="-0.083643 0.036 -0.01" quat="0.9482297012 -0.0106451705 0.3173868593 0.003563099983">
                    <inertial pos="0 0 0.0612475" mass="0.025932" diaginertia="3.265924708e-05 3.265924708e-05 4.66776e-07" />
                    <geom name="left_ankle_rod_a_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.122495" />
                  </body>
                  <body name="left_ankle_rod_b_lower" pos="-0.083643 -0.036 -0.01" quat="0.9440378826 0.01573929211 0.3294155241 -0.005492117695">
                    <inertial pos="0 0 0.0412475" mass="0.01745" diaginertia="1.005327222e-05 1.005327222e-05 3.141e-07" />
                    <geom name="left_ankle_rod_b_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.082495" />
                  </body>
                </body>
              </body>
              <body name="left_knee_rod_cross" pos="0.039998 -0.03 0.06" quat="0.7725421857 0 -0.634963441 0">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                <body name="left_knee_rod_lower" pos="0 0 0" quat="0.9996067129 -0.02804317254 0 0">
                  <inertial pos="0 0 0.05468722" mass="0.051571" diaginertia="5.187513192e-05 5.187513192e-05 9.28278e-07" />
                  <geom name="left_knee_rod_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.10937444" />
                </body>
              </body>
              <body name="left_ankle_crank_a" pos="0 0.001 -0.051" quat="0.9281778579 0 -0.3721368889 0">
                <inertial pos="-0.008851 0.008493 0.001541" mass="0.030021" fullinertia="2.59e-06 7.43e-06 7.28e-06 1.59e-06 8.5e-07 -2.8e-07" />
                <geom name="left_ankle_crank_a_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.029551 0.024 0.00517" />
                <geom name="left_ankle_crank_a_motor_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="left_ankle_rod_a_cross" pos="-0.029551 0.024 0.00517" quat="0.9168979019 0 0.3991218329 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <body name="left_ankle_rod_a_upper" pos="0 0 0" quat="0.9999369903 -0.01122565528 0 0">
                    <inertial pos="0 0 -0.0612475" mass="0.020932" diaginertia="2.636215332e-05 2.636215332e-05 3.76776e-07" />
                    <geom name="left_ankle_rod_a_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.122495" />
                  </body>
                </body>
              </body>
              <body name="left_ankle_crank_b" pos="0 -0.034 -0.131946" quat="0.9984736538 0 -0.05523008898 0">
                <inertial pos="-0.008097 -0.008493 -0.003893" mass="0.030021" fullinertia="3.39e-06 7.43e-06 6.49e-06 -1.46e-06 -1.95e-06 -7e-07" />
                <geom name="left_ankle_crank_b_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.027027 -0.024 -0.013021" />
                <geom name="left_ankle_crank_b_motor_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="left_ankle_rod_b_cross" pos="-0.027027 -0.024 -0.013021" quat="0.9952753159 0 0.09709297343 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <body name="left_ankle_rod_b_upper" pos="0 0 0" quat="0.999861046 0.01666999319 0 0">
                    <inertial pos="0 0 -0.0412475" mass="0.01245" diaginertia="7.172678463e-06 7.172678463e-06 2.241e-07" />
                    <geom name="left_ankle_rod_b_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.082495" />
                  </body>
                </body>
              </body>
            </body>
            <body name="left_knee_crank" pos="0 -0.051 0" quat="0.9475810683 0 0.319515444 0">
              <inertial pos="0.016977 0.010903 0.010351" mass="0.135043" fullinertia="0.00016635 0.00032076 0.00020443 -2.993e-05 -3.721e-05 -1.847e-05" />
              <geom name="left_knee_crank_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0.042409 0.038 0.026485" />
              <geom name="left_knee_crank_motor_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
              <body name="left_knee_rod_upper" pos="0.042409 0.038 0.026485" quat="0.9294186693 -0.02607410272 -0.3679599402 -0.01032282393">
                <inertial pos="0 0 -0.03895528" mass="0.042984" diaginertia="2.21297943e-05 2.21297943e-05 7.73712e-07" />
                <geom name="left_knee_rod_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.07791056" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_yaw_link" pos="0 -0.125 -0.05125">
        <inertial pos="-0.091206 -6e-05 -0.131236" mass="2.640798" fullinertia="0.00463022 0.00571727 0.00364993 7.98e-06 -0.00127198 2.974e-05" />
        <joint name="right_hip_yaw" type="hinge" axis="0 0 1" range="-0.6 0.6" armature="0.001" />
        <geom name="right_hip_yaw_geom" type="box" size="0.04 0.035 0.025" rgba="0.2 0.2 0.22 1" pos="0 0 -0.025" />
        <body name="right_hip_roll_link" pos="-0.048 -0 -0.1385">
          <inertial pos="0.074705 -0.053389 4.1e-05" mass="2.251209" fullinertia="0.00286994 0.00238824 0.00319869 0.00033416 5e-07 -5.3e-06" />
          <joint name="right_hip_roll" type="hinge" axis="1 0 0" range="-0.5236 0.5236" armature="0.001" />
          <geom name="right_hip_roll_geom" type="box" size="0.045 0.04 0.035" rgba="0.2 0.2 0.22 1" pos="0.04 0 0" />
          <body name="right_thigh" pos="0.0775 -0.01 0">
            <inertial pos="-0.000473 0.060279 -0.015623" mass="1.65953" fullinertia="0.00429054 0.00400607 0.00115859 -3.04e-05 -3.997e-05 -0.00103469" />
            <joint name="right_hip_pitch" type="hinge" axis="0 1 0" range="-1.6 1.4742" armature="0.001" />
            <geom name="right_thigh_geom" type="capsule" size="0.035" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 -0.0065 -0.17" />
            <body name="right_shin" pos="0 -0.0065 -0.17">
              <inertial pos="0.002787 0.016265 -0.089602" mass="1.45034" fullinertia="0.00738657 0.0075066 0.00055592 9.05e-06 -0.00054652 7.784e-05" />
              <joint name="right_knee" type="hinge" axis="0 1 0" range="-0.351 2.3" />
              <geom name="right_shin_geom" type="capsule" size="0.03" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 -0 -0.25" />
              <geom name="right_knee_lever_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0.03 0 0.039998 0.03 0.06" />
              <body name="right_ankle" pos="0 -0 -0.25">
                <inertial pos="-0.001604 0.018104 -0.01" mass="0.070022" fullinertia="1.559e-05 1.559e-05 1.151e-05 -1.8e-07 -1.12e-06 -1.12e-06" />
                <joint name="right_ankle_pitch" type="hinge" axis="0 1 0" range="-1.3 0.35" />
                <body name="right_foot" pos="0.0165 0.0165 -0.02">
                  <inertial pos="-0.035241 0 -0.011915" mass="0.30331" fullinertia="0.00018808 0.00039207 0.0005294 0 -1.181e-05 0" />
                  <joint name="right_ankle_roll" type="hinge" axis="1 0 0" range="-0.4 0.4" />
                  <geom name="right_foot_geom" type="box" size="0.07 0.048 0.01" rgba="0.3 0.35 0.4 1" pos="-0.0211 0 -0.013" class="collision" />
                  <site name="right_sole" pos="-0.015 0 -0.023" size="0.01" />
                  <body name="right_ankle_rod_a_lower" pos="-0.083643 -0.036 -0.01" quat="0.9482297012 0.0106451705 0.3173868593 -0.003563099983">
                    <inertial pos="0 0 0.0612475" mass="0.025932" diaginertia="3.265924708e-05 3.265924708e-05 4.66776e-07" />
                    <geom name="right_ankle_rod_a_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.122495" />
                  </body>
                  <body name="right_ankle_rod_b_lower" pos="-0.083643 0.036 -0.01" quat="0.9440378826 -0.01573929211 0.3294155241 0.005492117695">
                    <inertial pos="0 0 0.0412475" mass="0.01745" diaginertia="1.005327222e-05 1.005327222e-05 3.141e-07" />
                    <geom name="right_ankle_rod_b_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.082495" />
                  </body>
                </body>
              </body>
              <body name="right_knee_rod_cross" pos="0.039998 0.03 0.06" quat="0.7725421857 0 -0.634963441 0">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                <body name="right_knee_rod_lower" pos="0 0 0" quat="0.9996067129 0.02804317254 0 0">
                  <inertial pos="0 0 0.05468722" mass="0.051571" diaginertia="5.187513192e-05 5.187513192e-05 9.28278e-07" />
                  <geom name="right_knee_rod_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.10937444" />
                </body>
              </body>
              <body name="right_ankle_crank_a" pos="0 -0.001 -0.051" quat="0.9281778579 0 -0.3721368889 0">
                <inertial pos="-0.008851 -0.008493 0.001541" mass="0.030021" fullinertia="2.59e-06 7.43e-06 7.28e-06 -1.59e-06 8.5e-07 2.8e-07" />
                <geom name="right_ankle_crank_a_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.029551 -0.024 0.00517" />
                <geom name="right_ankle_crank_a_motor_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="right_ankle_rod_a_cross" pos="-0.029551 -0.024 0.00517" quat="0.9168979019 0 0.3991218329 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <body name="right_ankle_rod_a_upper" pos="0 0 0" quat="0.9999369903 0.01122565528 0 0">
                    <inertial pos="0 0 -0.0612475" mass="0.020932" diaginertia="2.636215332e-05 2.636215332e-05 3.76776e-07" />
                    <geom name="right_ankle_rod_a_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.122495" />
                  </body>
                </body>
              </body>
              <body name="right_ankle_crank_b" pos="0 0.034 -0.131946" quat="0.9984736538 0 -0.05523008898 0">
                <inertial pos="-0.008097 0.008493 -0.003893" mass="0.030021" fullinertia="3.39e-06 7.43e-06 6.49e-06 1.46e-06 -1.95e-06 7e-07" />
                <geom name="right_ankle_crank_b_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.027027 0.024 -0.013021" />
                <geom name="right_ankle_crank_b_motor_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="right_ankle_rod_b_cross" pos="-0.027027 0.024 -0.013021" quat="0.9952753159 0 0.09709297343 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <body name="right_ankle_rod_b_upper" pos="0 0 0" quat="0.999861046 -0.01666999319 0 0">
                    <inertial pos="0 0 -0.0412475" mass="0.01245" diaginertia="7.172678463e-06 7.172678463e-06 2.241e-07" />
                    <geom name="right_ankle_rod_b_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.082495" />
                  </body>
                </body>
              </body>
            </body>
            <body name="right_knee_crank" pos="0 0.051 0" quat="0.9475810683 0 0.319515444 0">
              <inertial pos="0.016977 -0.010903 0.010351" mass="0.135043" fullinertia="0.00016635 0.00032076 0.00020443 2.993e-05 -3.721e-05 1.847e-05" />
              <geom name="right_knee_crank_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0.042409 -0.038 0.026485" />
              <geom name="right_knee_crank_motor_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
              <body name="right_knee_rod_upper" pos="0.042409 -0.038 0.026485" quat="0.9294186693 0.02607410272 -0.3679599402 0.01032282393">
                <inertial pos="0 0 -0.03895528" mass="0.042984" diaginertia="2.21297943e-05 2.21297943e-05 7.73712e-07" />
                <geom name="right_knee_rod_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.07791056" />
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="left_hip_yaw" joint="left_hip_yaw" gainprm="150" biastype="affine" biasprm="0 -150 -1.913043478" damping="2.086956522" forcerange="-48 48" />
    <general name="left_hip_roll" joint="left_hip_roll" gainprm="150" biastype="affine" biasprm="0 -150 -1.913043478" damping="2.086956522" forcerange="-48 48" />
    <general name="left_hip_pitch" joint="left_hip_pitch" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="left_knee" joint="left_knee" gainprm="276.7" biastype="affine" biasprm="0 -276.7 -0" damping="8.129251701" forcerange="-119.5 119.5" />
    <general name="left_ankle_pitch" joint="left_ankle_pitch" gainprm="252.3" biastype="affine" biasprm="0 -252.3 -2.340232558" damping="6.069767442" forcerange="-104.4 104.4" />
    <general name="left_ankle_roll" joint="left_ankle_roll" gainprm="172.7" biastype="affine" biasprm="0 -172.7 -1.606153846" damping="4.153846154" forcerange="-86.4 86.4" />
    <general name="right_hip_yaw" joint="right_hip_yaw" gainprm="150" biastype="affine" biasprm="0 -150 -1.913043478" damping="2.086956522" forcerange="-48 48" />
    <general name="right_hip_roll" joint="right_hip_roll" gainprm="150" biastype="affine" biasprm="0 -150 -1.913043478" damping="2.086956522" forcerange="-48 48" />
    <general name="right_hip_pitch" joint="right_hip_pitch" gainprm="150" biastype="affine" biasprm="0 -150 -0" damping="4.4" forcerange="-88 88" />
    <general name="right_knee" joint="right_knee" gainprm="276.7" biastype="affine" biasprm="0 -276.7 -0" damping="8.129251701" forcerange="-119.5 119.5" />
    <general name="right_ankle_pitch" joint="right_ankle_pitch" gainprm="252.3" biastype="affine" biasprm="0 -252.3 -2.340232558" damping="6.069767442" forcerange="-104.4 104.4" />
    <general name="right_ankle_roll" joint="right_ankle_roll" gainprm="172.7" biastype="affine" biasprm="0 -172.7 -1.606153846" damping="4.153846154" forcerange="-86.4 86.4" />
  </actuator>
  <custom>
    <numeric name="velocity_limit:left_hip_yaw" data="23" />
    <numeric name="velocity_limit:left_hip_roll" data="23" />
    <numeric name="velocity_limit:left_hip_pitch" data="20" />
    <numeric name="velocity_limit:left_knee" data="14.7" />
    <numeric name="velocity_limit:left_ankle_pitch" data="17.2" />
    <numeric name="velocity_limit:left_ankle_roll" data="20.8" />
    <numeric name="velocity_limit:right_hip_yaw" data="23" />
    <numeric name="velocity_limit:right_hip_roll" data="23" />
    <numeric name="velocity_limit:right_hip_pitch" data="20" />
    <numeric name="velocity_limit:right_knee" data="14.7" />
    <numeric name="velocity_limit:right_ankle_pitch" data="17.2" />
    <numeric name="velocity_limit:right_ankle_roll" data="20.8" />
  </custom>
  <sensor>
    <framepos name="left_sole_pos" objtype="site" objname="left_sole" />
    <framepos name="right_sole_pos" objtype="site" objname="right_sole" />
  </sensor>
  <keyframe>
    <key name="home" qpos="0 0 0.57249250561155784 1 0 0 0 0 0 -0.68492900000000001 1.272419 -0.58748999999999996 0 0 0 -0.68492900000000001 1.272419 -0.58748999999999996 0" />
  </keyframe>
</mujoco>
