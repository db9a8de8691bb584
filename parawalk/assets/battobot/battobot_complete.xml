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
      <inertial pos="0 0 0.05" mass="8.163" diaginertia="0.0745554 0.0307473 0.0786369" />
      <freejoint name="root_joint" />
      <geom name="pelvis_geom" type="box" size="0.07 0.16 0.06" rgba="0.75 0.75 0.78 1" pos="0 0 0.04" />
      <body name="left_hip_yaw_link" pos="0 0.125 -0.051">
        <inertial pos="0 0 -0.03" mass="2.641" diaginertia="0.002200833333 0.002200833333 0.002817066667" />
        <joint name="left_hip_yaw" type="hinge" axis="0 0 1" range="-0.6 0.6" armature="0.001" />
        <geom name="left_hip_yaw_geom" type="box" size="0.04 0.035 0.025" rgba="0.2 0.2 0.22 1" pos="0 0 -0.025" />
        <body name="left_hip_roll_link" pos="0 0 -0.052">
          <inertial pos="0 0 -0.02" mass="2.251" diaginertia="0.002401066667 0.002719958333 0.002719958333" />
          <joint name="left_hip_roll" type="hinge" axis="1 0 0" range="-0.4 0.5" armature="0.001" />
          <geom name="left_hip_roll_geom" type="box" size="0.045 0.04 0.035" rgba="0.2 0.2 0.22 1" pos="0 0 -0.015" />
          <body name="left_thigh" pos="0 0 -0.03">
            <inertial pos="0 0 -0.06" mass="1.66" diaginertia="0.004883166667 0.004675666667 0.001563166667" />
            <joint name="left_hip_pitch" type="hinge" axis="0 1 0" range="-1.6 0.8" armature="0.001" />
            <geom name="left_thigh_geom" type="capsule" size="0.035" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 0 -0.17" />
            <geom name="left_knee_motor_geom" type="cylinder" size="0.035" rgba="0.2 0.2 0.22 1" fromto="-0.02 0.025 -0.02 -0.02 0.065 -0.02" />
            <body name="left_shin" pos="0 0 -0.17">
              <inertial pos="0 0 -0.08" mass="1.45" diaginertia="0.008325416667 0.007987083333 0.001208333333" />
              <joint name="left_knee" type="hinge" axis="0 1 0" range="0 1.8" />
              <geom name="left_shin_geom" type="capsule" size="0.03" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 0 -0.25" />
              <geom name="left_knee_lever_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0.045 0 0.0624 0.045 0.036" />
              <body name="left_ankle" pos="0 0 -0.25">
                <inertial pos="0 0 0" mass="0.07" diaginertia="7.583333333e-06 7.583333333e-06 1.05e-05" />
                <joint name="left_ankle_pitch" type="hinge" axis="0 1 0" range="-0.7 0.4" />
                <body name="left_foot" pos="0 0 -0.02">
                  <inertial pos="0.02 0 -0.0075" mass="0.303" diaginertia="0.00025818125 0.00101568125 0.0012625" />
                  <joint name="left_ankle_roll" type="hinge" axis="1 0 0" range="-0.3 0.3" />
                  <geom name="left_foot_geom" type="box" size="0.1 0.05 0.0075" rgba="0.3 0.35 0.4 1" pos="0.02 0 -0.0075" class="collision" />
                  <site name="left_sole" pos="0.02 0 -0.015" size="0.01" />
                  <body name="left_ankle_rod_a_lower" pos="-0.04 0.036 -0.01">
                    <inertial pos="0 0 0.06125" mass="0.025" diaginertia="3.148802083e-05 3.148802083e-05 4.5e-07" />
                    <joint name="left_ankle_rod_a_ball" type="ball" armature="1e-05" />
                    <geom name="left_ankle_rod_a_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.1225" />
                  </body>
                  <body name="left_ankle_rod_b_lower" pos="-0.04 -0.036 -0.01">
                    <inertial pos="0 0 0.04125" mass="0.02" diaginertia="1.152375e-05 1.152375e-05 3.6e-07" />
                    <joint name="left_ankle_rod_b_ball" type="ball" armature="1e-05" />
                    <geom name="left_ankle_rod_b_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.0825" />
                  </body>
                </body>
              </body>
              <body name="left_knee_rod_cross" pos="0.0624 0.045 0.036">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                <joint name="left_knee_rod_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="left_knee_rod_lower" pos="0 0 0">
                  <inertial pos="0 0 0.0455" mass="0.035" diaginertia="2.446791667e-05 2.446791667e-05 6.3e-07" />
                  <joint name="left_knee_rod_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="left_knee_rod_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.091" />
                </body>
              </body>
              <body name="left_ankle_crank_a" pos="-0.01 0.036 -0.035">
                <inertial pos="-0.015 0 0" mass="0.03" diaginertia="5e-07 2.5e-06 2.5e-06" />
                <joint name="left_ankle_motor_a" type="hinge" axis="0 1 0" range="-1.35 1.2" armature="0.001" />
                <geom name="left_ankle_crank_a_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.03 0 0" />
                <geom name="left_ankle_motor_a_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="left_ankle_rod_a_cross" pos="-0.03 0 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <joint name="left_ankle_rod_a_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                  <body name="left_ankle_rod_a_upper" pos="0 0 0">
                    <inertial pos="0 0 -0.06125" mass="0.025" diaginertia="3.148802083e-05 3.148802083e-05 4.5e-07" />
                    <joint name="left_ankle_rod_a_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                    <geom name="left_ankle_rod_a_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.1225" />
                  </body>
                </body>
              </body>
              <body name="left_ankle_crank_b" pos="-0.01 -0.036 -0.115">
                <inertial pos="-0.015 0 0" mass="0.03" diaginertia="5e-07 2.5e-06 2.5e-06" />
                <joint name="left_ankle_motor_b" type="hinge" axis="0 1 0" range="-1.35 1.2" armature="0.001" />
                <geom name="left_ankle_crank_b_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.03 0 0" />
                <geom name="left_ankle_motor_b_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="left_ankle_rod_b_cross" pos="-0.03 0 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <joint name="left_ankle_rod_b_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                  <body name="left_ankle_rod_b_upper" pos="0 0 0">
                    <inertial pos="0 0 -0.04125" mass="0.02" diaginertia="1.152375e-05 1.152375e-05 3.6e-07" />
                    <joint name="left_ankle_rod_b_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                    <geom name="left_ankle_rod_b_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.0825" />
                  </body>
                </body>
              </body>
            </body>
            <body name="left_knee_crank" pos="-0.02 0.045 -0.02">
              <inertial pos="0.025 0 0" mass="0.135" diaginertia="5.0625e-06 3.065625e-05 3.065625e-05" />
              <joint name="left_knee_motor" type="hinge" axis="0 1 0" range="-1.55 0.9" armature="0.001" />
              <geom name="left_knee_crank_geom" type="capsule" size="0.01" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0.05 0 0" />
              <body name="left_knee_rod_upper" pos="0.05 0 0">
                <inertial pos="0 0 -0.0455" mass="0.035" diaginertia="2.446791667e-05 2.446791667e-05 6.3e-07" />
                <joint name="left_knee_rod_ball" type="ball" armature="1e-05" />
                <geom name="left_knee_rod_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.091" />
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_yaw_link" pos="0 -0.125 -0.051">
        <inertial pos="0 0 -0.03" mass="2.641" diaginertia="0.002200833333 0.002200833333 0.002817066667" />
        <joint name="right_hip_yaw" type="hinge" axis="0 0 1" range="-0.6 0.6" armature="0.001" />
        <geom name="right_hip_yaw_geom" type="box" size="0.04 0.035 0.025" rgba="0.2 0.2 0.22 1" pos="0 0 -0.025" />
        <body name="right_hip_roll_link" pos="0 0 -0.052">
          <inertial pos="0 0 -0.02" mass="2.251" diaginertia="0.002401066667 0.002719958333 0.002719958333" />
          <joint name="right_hip_roll" type="hinge" axis="1 0 0" range="-0.4 0.5" armature="0.001" />
          <geom name="right_hip_roll_geom" type="box" size="0.045 0.04 0.035" rgba="0.2 0.2 0.22 1" pos="0 0 -0.015" />
          <body name="right_thigh" pos="0 0 -0.03">
            <inertial pos="0 0 -0.06" mass="1.66" diaginertia="0.004883166667 0.004675666667 0.001563166667" />
            <joint name="right_hip_pitch" type="hinge" axis="0 1 0" range="-1.6 0.8" armature="0.001" />
            <geom name="right_thigh_geom" type="capsule" size="0.035" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 0 -0.17" />
            <geom name="right_knee_motor_geom" type="cylinder" size="0.035" rgba="0.2 0.2 0.22 1" fromto="-0.02 -0.065 -0.02 -0.02 -0.025 -0.02" />
            <body name="right_shin" pos="0 0 -0.17">
              <inertial pos="0 0 -0.08" mass="1.45" diaginertia="0.008325416667 0.007987083333 0.001208333333" />
              <joint name="right_knee" type="hinge" axis="0 1 0" range="0 1.8" />
              <geom name="right_shin_geom" type="capsule" size="0.03" rgba="0.75 0.75 0.78 1" fromto="0 0 0 0 0 -0.25" />
              <geom name="right_knee_lever_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 -0.045 0 0.0624 -0.045 0.036" />
              <body name="right_ankle" pos="0 0 -0.25">
                <inertial pos="0 0 0" mass="0.07" diaginertia="7.583333333e-06 7.583333333e-06 1.05e-05" />
                <joint name="right_ankle_pitch" type="hinge" axis="0 1 0" range="-0.7 0.4" />
                <body name="right_foot" pos="0 0 -0.02">
                  <inertial pos="0.02 0 -0.0075" mass="0.303" diaginertia="0.00025818125 0.00101568125 0.0012625" />
                  <joint name="right_ankle_roll" type="hinge" axis="1 0 0" range="-0.3 0.3" />
                  <geom name="right_foot_geom" type="box" size="0.1 0.05 0.0075" rgba="0.3 0.35 0.4 1" pos="0.02 0 -0.0075" class="collision" />
                  <site name="right_sole" pos="0.02 0 -0.015" size="0.01" />
                  <body name="right_ankle_rod_a_lower" pos="-0.04 -0.036 -0.01">
                    <inertial pos="0 0 0.06125" mass="0.025" diaginertia="3.148802083e-05 3.148802083e-05 4.5e-07" />
                    <joint name="right_ankle_rod_a_ball" type="ball" armature="1e-05" />
                    <geom name="right_ankle_rod_a_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.1225" />
                  </body>
                  <body name="right_ankle_rod_b_lower" pos="-0.04 0.036 -0.01">
                    <inertial pos="0 0 0.04125" mass="0.02" diaginertia="1.152375e-05 1.152375e-05 3.6e-07" />
                    <joint name="right_ankle_rod_b_ball" type="ball" armature="1e-05" />
                    <geom name="right_ankle_rod_b_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.0825" />
                  </body>
                </body>
              </body>
              <body name="right_knee_rod_cross" pos="0.0624 -0.045 0.036">
                <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                <joint name="right_knee_rod_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                <body name="right_knee_rod_lower" pos="0 0 0">
                  <inertial pos="0 0 0.0455" mass="0.035" diaginertia="2.446791667e-05 2.446791667e-05 6.3e-07" />
                  <joint name="right_knee_rod_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                  <geom name="right_knee_rod_lower_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 0.091" />
                </body>
              </body>
              <body name="right_ankle_crank_a" pos="-0.01 -0.036 -0.035">
                <inertial pos="-0.015 0 0" mass="0.03" diaginertia="5e-07 2.5e-06 2.5e-06" />
                <joint name="right_ankle_motor_a" type="hinge" axis="0 1 0" range="-1.35 1.2" armature="0.001" />
                <geom name="right_ankle_crank_a_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.03 0 0" />
                <geom name="right_ankle_motor_a_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="right_ankle_rod_a_cross" pos="-0.03 0 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <joint name="right_ankle_rod_a_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                  <body name="right_ankle_rod_a_upper" pos="0 0 0">
                    <inertial pos="0 0 -0.06125" mass="0.025" diaginertia="3.148802083e-05 3.148802083e-05 4.5e-07" />
                    <joint name="right_ankle_rod_a_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                    <geom name="right_ankle_rod_a_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.1225" />
                  </body>
                </body>
              </body>
              <body name="right_ankle_crank_b" pos="-0.01 0.036 -0.115">
                <inertial pos="-0.015 0 0" mass="0.03" diaginertia="5e-07 2.5e-06 2.5e-06" />
                <joint name="right_ankle_motor_b" type="hinge" axis="0 1 0" range="-1.35 1.2" armature="0.001" />
                <geom name="right_ankle_crank_b_geom" type="capsule" size="0.008" rgba="0.85 0.45 0.15 1" fromto="0 0 0 -0.03 0 0" />
                <geom name="right_ankle_motor_b_geom" type="cylinder" size="0.022" rgba="0.2 0.2 0.22 1" fromto="0 -0.015 0 0 0.015 0" />
                <body name="right_ankle_rod_b_cross" pos="-0.03 0 0">
                  <inertial pos="0 0 0" mass="0.005" diaginertia="1.875e-07 1.875e-07 1.875e-07" />
                  <joint name="right_ankle_rod_b_u1" type="hinge" axis="0 1 0" armature="1e-05" />
                  <body name="right_ankle_rod_b_upper" pos="0 0 0">
                    <inertial pos="0 0 -0.04125" mass="0.02" diaginertia="1.152375e-05 1.152375e-05 3.6e-07" />
                    <joint name="right_ankle_rod_b_u2" type="hinge" axis="1 0 0" armature="1e-05" />
                    <geom name="right_ankle_rod_b_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.0825" />
                  </body>
                </body>
              </body>
            </body>
            <body name="right_knee_crank" pos="-0.02 -0.045 -0.02">
              <inertial pos="0.025 0 0" mass="0.135" diaginertia="5.0625e-06 3.065625e-05 3.065625e-05" />
              <joint name="right_knee_motor" type="hinge" axis="0 1 0" range="-1.55 0.9" armature="0.001" />
              <geom name="right_knee_crank_geom" type="capsule" size="0.01" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0.05 0 0" />
              <body name="right_knee_rod_upper" pos="0.05 0 0">
                <inertial pos="0 0 -0.0455" mass="0.035" diaginertia="2.446791667e-05 2.446791667e-05 6.3e-07" />
                <joint name="right_knee_rod_ball" type="ball" armature="1e-05" />
                <geom name="right_knee_rod_upper_geom" type="capsule" size="0.006" rgba="0.85 0.45 0.15 1" fromto="0 0 0 0 0 -0.091" />
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <weld name="left_knee_rod_lock" body1="left_knee_rod_upper" body2="left_knee_rod_lower" anchor="0 0 0.091" relpose="0 0 -0.091 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <weld name="left_ankle_rod_a_lock" body1="left_ankle_rod_a_upper" body2="left_ankle_rod_a_lower" anchor="0 0 0.1225" relpose="0 0 -0.1225 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <weld name="left_ankle_rod_b_lock" body1="left_ankle_rod_b_upper" body2="left_ankle_rod_b_lower" anchor="0 0 0.0825" relpose="0 0 -0.0825 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <weld name="right_knee_rod_lock" body1="right_knee_rod_upper" body2="right_knee_rod_lower" anchor="0 0 0.091" relpose="0 0 -0.091 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <weld name="right_ankle_rod_a_lock" body1="right_ankle_rod_a_upper" body2="right_ankle_rod_a_lower" anchor="0 0 0.1225" relpose="0 0 -0.1225 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.0001" />
    <weld name="right_ankle_rod_b_lock" body1="right_ankle_rod_b_upper" body2="right_ankle_rod_b_lower" anchor="0 0 0.0825" relpose="0 0 -0.0825 1 0 0 0" solref="0.004 1" solimp="0.99 0.999 0.0001" />
  </equality>
  <actuator>
    <position name="left_hip_yaw" joint="left_hip_yaw" kp="150" kv="4" forcerange="-48 48" inheritrange="1" />
    <position name="left_hip_roll" joint="left_hip_roll" kp="150" kv="4" forcerange="-48 48" inheritrange="1" />
    <position name="left_hip_pitch" joint="left_hip_pitch" kp="150" kv="4" forcerange="-88 88" inheritrange="1" />
    <position name="left_knee_motor" joint="left_knee_motor" kp="150" kv="4" forcerange="-88 88" inheritrange="1" />
    <position name="left_ankle_motor_a" joint="left_ankle_motor_a" kp="60" kv="2" forcerange="-36 36" inheritrange="1" />
    <position name="left_ankle_motor_b" joint="left_ankle_motor_b" kp="60" kv="2" forcerange="-36 36" inheritrange="1" />
    <position name="right_hip_yaw" joint="right_hip_yaw" kp="150" kv="4" forcerange="-48 48" inheritrange="1" />
    <position name="right_hip_roll" joint="right_hip_roll" kp="150" kv="4" forcerange="-48 48" inheritrange="1" />
    <position name="right_hip_pitch" joint="right_hip_pitch" kp="150" kv="4" forcerange="-88 88" inheritrange="1" />
    <position name="right_knee_motor" joint="right_knee_motor" kp="150" kv="4" forcerange="-88 88" inheritrange="1" />
    <position name="right_ankle_motor_a" joint="right_ankle_motor_a" kp="60" kv="2" forcerange="-36 36" inheritrange="1" />
    <position name="right_ankle_motor_b" joint="right_ankle_motor_b" kp="60" kv="2" forcerange="-36 36" inheritrange="1" />
  </actuator>
  <custom>
    <numeric name="velocity_limit:left_hip_yaw" data="23" />
    <numeric name="velocity_limit:left_hip_roll" data="23" />
    <numeric name="velocity_limit:left_hip_pitch" data="20" />
    <numeric name="velocity_limit:left_knee_motor" data="20" />
    <numeric name="velocity_limit:left_ankle_motor_a" data="25" />
    <numeric name="velocity_limit:left_ankle_motor_b" data="25" />
    <numeric name="velocity_limit:right_hip_yaw" data="23" />
    <numeric name="velocity_limit:right_hip_roll" data="23" />
    <numeric name="velocity_limit:right_hip_pitch" data="20" />
    <numeric name="velocity_limit:right_knee_motor" data="20" />
    <numeric name="velocity_limit:right_ankle_motor_a" data="25" />
    <numeric name="velocity_limit:right_ankle_motor_b" data="25" />
  </custom>
  <sensor>
    <framepos name="left_sole_pos" objtype="site" objname="left_sole" />
    <framepos name="right_sole_pos" objtype="site" objname="right_sole" />
  </sensor>
  <keyframe>
    <key name="home" qpos="0 0 0.5753555611525063 1 0 0 0 0 0 -0.23999999999999999 0.48999999999999999 -0.25 0 0.99393645309128564 3.7776317941961668e-17 0.10995602401103124 -4.179075986449699e-18 0.99469621850758549 -7.1793962872769499e-18 0.10285637018050851 7.4239979708363259e-19 -0.76913340318253731 1.2410716236729578e-17 -0.30718017390280811 0.27753778512940935 7.601355487211537e-17 -0.30898183815421071 0.26505903697747463 -1.4435370356206963e-17 -0.57883701301036439 0.98879321307527956 6.135833757646174e-18 0.14929159981815709 -9.2641194416356371e-19 0 0 -0.23999999999999999 0.48999999999999999 -0.25 0 0.99393645309128564 3.7776317941961668e-17 0.10995602401103124 -4.179075986449699e-18 0.99469621850758549 -7.1793962872769499e-18 0.10285637018050851 7.4239979708363259e-19 -0.76913340318253731 1.2410716236729578e-17 -0.30718017390280811 0.27753778512940935 7.601355487211537e-17 -0.30898183815421071 0.26505903697747463 -1.4435370356206963e-17 -0.57883701301036439 0.98879321307527956 6.135833757646174e-18 0.14929159981815709 -9.2641194416356371e-19" />
  </keyframe>
</mujoco>
