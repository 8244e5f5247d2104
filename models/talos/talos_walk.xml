<mujoco model="talos_walk">
  <compiler angle="radian" meshdir="EXAMPLE_ROBOT_DATA_ROBOTS"/>

  <option integrator="implicitfast" cone="elliptic"/>

  <size nkey="1"/>

  <asset>
    <mesh name="torso_2" content_type="model/stl" file="talos_data/meshes/torso/torso_2.STL"/>
    <mesh name="torso_1" content_type="model/stl" file="talos_data/meshes/torso/torso_1.STL"/>
    <mesh name="base_link" content_type="model/stl" file="talos_data/meshes/torso/base_link.STL"/>
    <mesh name="head_1" content_type="model/stl" file="talos_data/meshes/head/head_1.stl"/>
    <mesh name="head_2" content_type="model/stl" file="talos_data/meshes/head/head_2.stl"/>
    <mesh name="arm_1_collision" content_type="model/stl" file="talos_data/meshes/arm/arm_1_collision.STL"/>
    <mesh name="arm_2_collision" content_type="model/stl" file="talos_data/meshes/arm/arm_2_collision.STL"/>
    <mesh name="arm_3_collision" content_type="model/stl" file="talos_data/meshes/arm/arm_3_collision.STL"/>
    <mesh name="arm_4_collision" content_type="model/stl" file="talos_data/meshes/arm/arm_4_collision.STL"/>
    <mesh name="arm_5_collision" content_type="model/stl" file="talos_data/meshes/arm/arm_5_collision.STL"/>
    <mesh name="arm_6_collision" content_type="model/stl" file="talos_data/meshes/arm/arm_6_collision.STL"/>
    <mesh name="arm_7" content_type="model/stl" file="talos_data/meshes/arm/arm_7.STL"/>
    <mesh name="arm_1_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_1_collision.STL" scale="1 -1 1"/>
    <mesh name="arm_2_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_2_collision.STL" scale="1 -1 1"/>
    <mesh name="arm_3_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_3_collision.STL" scale="1 -1 1"/>
    <mesh name="arm_4_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_4_collision.STL" scale="1 -1 1"/>
    <mesh name="arm_5_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_5_collision.STL" scale="1 -1 1"/>
    <mesh name="arm_6_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_6_collision.STL" scale="1 -1 1"/>
    <mesh name="arm_7_collision1" content_type="model/stl" file="talos_data/meshes/arm/arm_7_collision.STL" scale="1 -1 1"/>
    <mesh name="base_link1" content_type="model/stl" file="talos_data/meshes/gripper/base_link.STL"/>
    <mesh name="gripper_motor_double" content_type="model/stl" file="talos_data/meshes/gripper/gripper_motor_double.STL"/>
    <mesh name="inner_double" content_type="model/stl" file="talos_data/meshes/gripper/inner_double.STL"/>
    <mesh name="fingertip" content_type="model/stl" file="talos_data/meshes/gripper/fingertip.STL"/>
    <mesh name="gripper_motor_single" content_type="model/stl" file="talos_data/meshes/gripper/gripper_motor_single.STL"/>
    <mesh name="inner_single" content_type="model/stl" file="talos_data/meshes/gripper/inner_single.STL"/>
    <mesh name="hip_z_lo_res" content_type="model/stl" file="talos_data/meshes/v2/hip_z_lo_res.stl"/>
    <mesh name="hip_x_lo_res" content_type="model/stl" file="talos_data/meshes/v2/hip_x_lo_res.stl"/>
    <mesh name="hip_y_lo_res" content_type="model/stl" file="talos_data/meshes/v2/hip_y_lo_res.stl"/>
    <mesh name="knee_lo_res" content_type="model/stl" file="talos_data/meshes/v2/knee_lo_res.stl"/>
    <mesh name="ankle_Y_lo_res" content_type="model/stl" file="talos_data/meshes/v2/ankle_Y_lo_res.stl"/>
    <mesh name="ankle_X_lo_res" content_type="model/stl" file="talos_data/meshes/v2/ankle_X_lo_res.stl"/>
    <mesh name="hip_z_lo_res1" content_type="model/stl" file="talos_data/meshes/v2/hip_z_lo_res.stl" scale="1 -1 1"/>
    <mesh name="hip_x_lo_res1" content_type="model/stl" file="talos_data/meshes/v2/hip_x_lo_res.stl" scale="1 -1 1"/>
    <mesh name="hip_y_lo_res1" content_type="model/stl" file="talos_data/meshes/v2/hip_y_lo_res.stl" scale="1 -1 1"/>
    <mesh name="knee_lo_res1" content_type="model/stl" file="talos_data/meshes/v2/knee_lo_res.stl" scale="1 -1 1"/>
    <mesh name="ankle_Y_lo_res1" content_type="model/stl" file="talos_data/meshes/v2/ankle_Y_lo_res.stl" scale="1 -1 1"/>
    <mesh name="ankle_X_lo_res1" content_type="model/stl" file="talos_data/meshes/v2/ankle_X_lo_res.stl" scale="1 -1 1"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0 0 0.05" type="plane" contype="0" rgba="0.6 0.65 0.7 1"/>
    <light name="sun" pos="0 0 4" dir="0.282216 0.188144 -0.940721" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="base_link">
      <inertial pos="-0.08222 0.00838 -0.07261" quat="0.497631 0.511569 -0.503888 0.486577" mass="13.5381" diaginertia="0.0823908 0.069886 0.0399402"/>
      <joint name="root_joint" type="free"/>
      <geom pos="2.70617e-16 6.26804e-20 3.33067e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="base_link"/>
      <body name="torso_1_link" pos="0 0 0.0722">
        <inertial pos="0.00013 -1e-05 -0.01306" quat="0.693612 0.693784 0.137176 -0.136927" mass="3.02433" diaginertia="0.00761374 0.00747726 0.004292"/>
        <joint name="torso_1_joint" range="-1.309 1.309" actuatorfrcrange="-78 78" armature="0.1" damping="1" frictionloss="1"/>
        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="torso_1"/>
        <body name="torso_2_link">
          <inertial pos="-0.04551 -0.00053 0.16386" quat="0.704913 0.706351 -0.0437959 0.0474168" mass="17.5501" diaginertia="0.375355 0.279821 0.247899"/>
          <joint name="torso_2_joint" range="-0.261799 0.785398" actuatorfrcrange="-78 78" armature="0.1" damping="1" frictionloss="1" axis="0 1 0"/>
          <geom pos="2.15106e-16 7.6233e-21 -6.10623e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="torso_2"/>
          <body name="imu_link" pos="0.04925 0 0.078" quat="0 0.707107 0.707107 0">
            <inertial pos="0 0 0" mass="0.01" diaginertia="1e-06 1e-06 1e-06"/>
            <geom size="0.005 0.005 0.005" type="box" contype="0" conaffinity="0" group="1" density="0"/>
          </body>
          <body name="head_1_link" pos="0 0 0.316">
            <inertial pos="0.0012 0.00145 0.02165" quat="0.558897 0.812546 -0.114678 0.119384" mass="0.65988" diaginertia="0.00124509 0.00102383 0.000909086"/>
            <joint name="head_1_joint" range="-0.261799 0.785398" actuatorfrcrange="-8 8" armature="0.1" damping="1" frictionloss="1" axis="0 1 0"/>
            <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="head_1"/>
            <body name="head_2_link">
              <inertial pos="-0.01036 -0.00037 0.13778" quat="0.998038 0.0105943 -0.0564648 -0.0248988" mass="1.40353" diaginertia="0.00726347 0.00687284 0.00433469"/>
              <joint name="head_2_joint" range="-1.309 1.309" actuatorfrcrange="-4 4" armature="0.1" damping="1" frictionloss="1"/>
              <geom pos="-6.50521e-17 2.50722e-19 -1.72085e-15" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="head_2"/>
              <body name="rgbd_link" pos="0.066 0 0.1982">
                <inertial pos="0 0 0" mass="0.01" diaginertia="3e-05 3e-05 2e-06"/>
                <body name="rgbd_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                  <inertial pos="0 0 0" mass="0.01" diaginertia="0 0 0"/>
                </body>
                <body name="rgbd_depth_frame" pos="0 0.03751 0">
                  <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                  <body name="rgbd_depth_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                  </body>
                </body>
                <body name="rgbd_rgb_frame" pos="0 0.01251 0">
                  <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                  <body name="rgbd_rgb_optical_frame" quat="0.5 -0.5 0.5 -0.5">
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="arm_left_1_link" pos="0 0.1575 0.232">
            <inertial pos="-0.01346 0.0913 0.04812" quat="0.567657 0.490899 -0.515501 0.413572" mass="1.42896" diaginertia="0.00582523 0.00568176 0.00153901"/>
            <joint name="arm_left_1_joint" range="-1.5708 0.523599" actuatorfrcrange="-44.64 44.64" armature="0.1" damping="1" frictionloss="1"/>
            <geom pos="1.00614e-16 -4.30211e-16 -2.70617e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_1_collision"/>
            <body name="arm_left_2_link" pos="0.00493 0.1365 0.04673">
              <inertial pos="0.02607 0.00049 -0.05209" quat="0.973968 0.00271998 -0.226659 0.00234703" mass="1.67729" diaginertia="0.00814102 0.00793621 0.00273377"/>
              <joint name="arm_left_2_joint" range="0 2.87979" actuatorfrcrange="-22.32 22.32" armature="0.1" damping="1" frictionloss="1" axis="1 0 0"/>
              <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_2_collision"/>
              <body name="arm_left_3_link">
                <inertial pos="0.00841 0.01428 -0.22291" quat="0.89909 -0.0780072 0.150092 0.403762" mass="1.47029" diaginertia="0.00476548 0.00418428 0.00226525"/>
                <joint name="arm_left_3_joint" range="-2.44346 2.44346" actuatorfrcrange="-17.86 17.86" armature="0.1" damping="1" frictionloss="1"/>
                <geom pos="-3.29597e-17 -6.245e-17 7.49401e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_3_collision"/>
                <body name="arm_left_4_link" pos="0.02 0 -0.273">
                  <inertial pos="-0.00655 -0.02107 -0.02612" quat="0.508596 -0.148737 0.0533527 0.846381" mass="1.10216" diaginertia="0.00261273 0.00218209 0.000955186"/>
                  <joint name="arm_left_4_joint" range="-2.35619 0" actuatorfrcrange="-17.86 17.86" armature="0.1" damping="1" frictionloss="1" axis="0 1 0"/>
                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_4_collision"/>
                  <body name="arm_left_5_link" pos="-0.02 0 -0.2643">
                    <inertial pos="-6e-05 0.00326 0.07963" quat="0.701411 0.019004 -0.0138007 0.71237" mass="1.77792" diaginertia="0.00437271 0.00349487 0.00227842"/>
                    <joint name="arm_left_5_joint" range="-2.53073 2.53073" actuatorfrcrange="-3 3" armature="0.1" damping="1" frictionloss="1"/>
                    <geom pos="9.48677e-20 -1.73472e-17 -2.63678e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="arm_5_collision"/>
                    <body name="arm_left_6_link">
                      <inertial pos="2e-05 -0.00197 -0.00059" quat="0 0.707107 0 0.707107" mass="0.30931" diaginertia="0.000154 0.000141 0.000107"/>
                      <joint name="arm_left_6_joint" range="-1.39626 1.39626" actuatorfrcrange="-6.6 6.6" armature="0.1" damping="1" frictionloss="1" axis="1 0 0"/>
                      <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="arm_6_collision"/>
                      <body name="arm_left_7_link">
                        <inertial pos="0.007525 0.001378 -0.02463" quat="0.991797 0.127246 0.00783873 0.00930023" mass="0.308441" diaginertia="0.000309067 0.000222099 0.000172834"/>
                        <joint name="arm_left_7_joint" range="-0.698132 0.698132" actuatorfrcrange="-6.6 6.6" armature="0.1" damping="1" frictionloss="1" axis="0 1 0"/>
                        <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_7"/>
                        <body name="wrist_left_ft_link" pos="0 0 -0.051" quat="-0.707107 0 0 -0.707107">
                          <inertial pos="0 0 0" mass="0.1" diaginertia="0 0 0"/>
                          <geom size="0.0225 0.00785" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0"/>
                          <body name="wrist_left_ft_tool_link" pos="0 0 -0.012725" quat="-0.707107 0 0 0.707107">
                            <inertial pos="0 0 0" mass="0.1" diaginertia="0 0 0"/>
                            <geom size="0.025 0.004875" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.1 0.1 0.1 1" density="0"/>
                            <body name="gripper_left_base_link" pos="0 0 -0.02875">
                              <inertial pos="-0.00534 0.00362 -0.02357" quat="-0.0559143 0.757863 0.0431641 0.648579" mass="0.61585" diaginertia="0.00069549 0.000522115 0.000465395"/>
                              <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="base_link1"/>
                              <body name="gripper_left_motor_double_link" pos="0 0.02025 -0.03">
                                <inertial pos="0.0227 0.01781 -0.00977" quat="-0.435792 0.711216 -0.0758109 0.546361" mass="0.16889" diaginertia="0.00133245 0.00120217 0.00111337"/>
                                <joint name="gripper_left_joint" range="-1.0472 0" actuatorfrcrange="-1 1" armature="0.1" damping="1" frictionloss="1" axis="1 0 0"/>
                                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="gripper_motor_double"/>
                              </body>
                              <body name="gripper_left_inner_double_link" pos="0 0.00525 -0.05598">
                                <inertial pos="-0.00056 0.03358 -0.01741" quat="0.628328 0.336584 0.611183 0.34405" mass="0.11922" diaginertia="0.000176364 0.000105665 9.09712e-05"/>
                                <geom pos="3.1984e-18 -2.28983e-16 1.52656e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="inner_double"/>
                                <body name="gripper_left_fingertip_1_link" pos="0.032 0.04589 -0.06553">
                                  <inertial pos="0 0.0046 -0.00254" quat="0.705396 0.0491572 -0.0491572 0.705396" mass="0.0263" diaginertia="9.14005e-06 8e-06 1.85995e-06"/>
                                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="fingertip"/>
                                </body>
                                <body name="gripper_left_fingertip_2_link" pos="-0.032 0.04589 -0.06553">
                                  <inertial pos="0 0.0046 -0.00254" quat="0.705396 0.0491572 -0.0491572 0.705396" mass="0.0263" diaginertia="9.14005e-06 8e-06 1.85995e-06"/>
                                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="fingertip"/>
                                </body>
                              </body>
                              <body name="gripper_left_motor_single_link" pos="0 -0.02025 -0.03">
                                <inertial pos="0.02589 -0.01284 -0.0064" quat="0.322443 0.741911 0.0926317 0.580532" mass="0.14765" diaginertia="0.000221337 0.000134932 0.000101731"/>
                                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="gripper_motor_single"/>
                              </body>
                              <body name="gripper_left_inner_single_link" pos="0 -0.00525 -0.05598">
                                <inertial pos="0 -0.03253 -0.01883" quat="0.67243 0.21872 -0.21872 0.67243" mass="0.05356" diaginertia="4.73676e-05 4.7e-05 1.16324e-05"/>
                                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="inner_single"/>
                                <body name="gripper_left_fingertip_3_link" pos="0 -0.04589 -0.06553" quat="0 0 0 1">
                                  <inertial pos="0 0.0046 -0.00254" quat="0.705396 0.0491572 -0.0491572 0.705396" mass="0.0263" diaginertia="9.14005e-06 8e-06 1.85995e-06"/>
                                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="fingertip"/>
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
            </body>
          </body>
          <body name="arm_right_1_link" pos="0 -0.1575 0.232">
            <inertial pos="-0.01346 -0.0913 0.04812" quat="0.567657 0.490899 -0.515501 0.413572" mass="1.42896" diaginertia="0.00582523 0.00568176 0.00153901"/>
            <joint name="arm_right_1_joint" range="-0.523599 1.5708" actuatorfrcrange="-44.64 44.64" armature="0.1" damping="1" frictionloss="1"/>
            <geom pos="8.67362e-17 4.02456e-16 -2.498e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_1_collision1"/>
            <body name="arm_right_2_link" pos="0.00493 -0.1365 0.04673">
              <inertial pos="0.02607 0.00049 -0.05209" quat="0.973968 0.00271998 -0.226659 0.00234703" mass="1.67729" diaginertia="0.00814102 0.00793621 0.00273377"/>
              <joint name="arm_right_2_joint" range="-2.87979 0" actuatorfrcrange="-22.32 22.32" armature="0.1" damping="1" frictionloss="1" axis="1 0 0"/>
              <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_2_collision1"/>
              <body name="arm_right_3_link">
                <inertial pos="0.00841 0.01428 -0.22291" quat="0.89909 -0.0780072 0.150092 0.403762" mass="1.47029" diaginertia="0.00476548 0.00418428 0.00226525"/>
                <joint name="arm_right_3_joint" range="-2.44346 2.44346" actuatorfrcrange="-17.86 17.86" armature="0.1" damping="1" frictionloss="1"/>
                <geom pos="-2.42861e-17 4.51028e-17 5.27356e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_3_collision1"/>
                <body name="arm_right_4_link" pos="0.02 0 -0.273">
                  <inertial pos="-0.00655 -0.02107 -0.02612" quat="0.508596 -0.148737 0.0533527 0.846381" mass="1.10216" diaginertia="0.00261273 0.00218209 0.000955186"/>
                  <joint name="arm_right_4_joint" range="-2.35619 0" actuatorfrcrange="-17.86 17.86" armature="0.1" damping="1" frictionloss="1" axis="0 1 0"/>
                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_4_collision1"/>
                  <body name="arm_right_5_link" pos="-0.02 0 -0.2643">
                    <inertial pos="-6e-05 0.00326 0.07963" quat="0.701411 0.019004 -0.0138007 0.71237" mass="1.77792" diaginertia="0.00437271 0.00349487 0.00227842"/>
                    <joint name="arm_right_5_joint" range="-2.53073 2.53073" actuatorfrcrange="-3 3" armature="0.1" damping="1" frictionloss="1"/>
                    <geom pos="9.48677e-20 1.73472e-17 -2.63678e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="arm_5_collision1"/>
                    <body name="arm_right_6_link">
                      <inertial pos="2e-05 -0.00197 -0.00059" quat="0 0.707107 0 0.707107" mass="0.30931" diaginertia="0.000154 0.000141 0.000107"/>
                      <joint name="arm_right_6_joint" range="-1.39626 1.39626" actuatorfrcrange="-6.6 6.6" armature="0.1" damping="1" frictionloss="1" axis="1 0 0"/>
                      <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0" mesh="arm_6_collision1"/>
                      <body name="arm_right_7_link">
                        <inertial pos="0.007525 0.001378 -0.02463" quat="0.991797 0.127246 0.00783873 0.00930023" mass="0.308441" diaginertia="0.000309067 0.000222099 0.000172834"/>
                        <joint name="arm_right_7_joint" range="-0.698132 0.698132" actuatorfrcrange="-6.6 6.6" armature="0.1" damping="1" frictionloss="1" axis="0 1 0"/>
                        <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="arm_7_collision1"/>
                        <body name="wrist_right_ft_link" pos="0 0 -0.051" quat="0.707107 0 0 -0.707107">
                          <inertial pos="0 0 0" mass="0.1" diaginertia="0 0 0"/>
                          <geom size="0.0225 0.00785" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.9 0.9 0.9 1" density="0"/>
                          <body name="wrist_right_ft_tool_link" pos="0 0 -0.012725" quat="0.707107 0 0 -0.707107">
                            <inertial pos="0 0 0" mass="0.1" diaginertia="0 0 0"/>
                            <geom size="0.025 0.004875" type="cylinder" contype="0" conaffinity="0" group="1" rgba="0.1 0.1 0.1 1" density="0"/>
                            <body name="gripper_right_base_link" pos="0 0 -0.02875">
                              <inertial pos="-0.00534 0.00362 -0.02357" quat="-0.0559143 0.757863 0.0431641 0.648579" mass="0.61585" diaginertia="0.00069549 0.000522115 0.000465395"/>
                              <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="base_link1"/>
                              <body name="gripper_right_motor_double_link" pos="0 0.02025 -0.03">
                                <inertial pos="0.0227 0.01781 -0.00977" quat="-0.435792 0.711216 -0.0758109 0.546361" mass="0.16889" diaginertia="0.00133245 0.00120217 0.00111337"/>
                                <joint name="gripper_right_joint" range="-1.0472 0" actuatorfrcrange="-1 1" armature="0.1" damping="1" frictionloss="1" axis="1 0 0"/>
                                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="gripper_motor_double"/>
                              </body>
                              <body name="gripper_right_inner_double_link" pos="0 0.00525 -0.05598">
                                <inertial pos="-0.00056 0.03358 -0.01741" quat="0.628328 0.336584 0.611183 0.34405" mass="0.11922" diaginertia="0.000176364 0.000105665 9.09712e-05"/>
                                <geom pos="3.1984e-18 -2.28983e-16 1.52656e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="inner_double"/>
                                <body name="gripper_right_fingertip_1_link" pos="0.032 0.04589 -0.06553">
                                  <inertial pos="0 0.0046 -0.00254" quat="0.705396 0.0491572 -0.0491572 0.705396" mass="0.0263" diaginertia="9.14005e-06 8e-06 1.85995e-06"/>
                                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="fingertip"/>
                                </body>
                                <body name="gripper_right_fingertip_2_link" pos="-0.032 0.04589 -0.06553">
                                  <inertial pos="0 0.0046 -0.00254" quat="0.705396 0.0491572 -0.0491572 0.705396" mass="0.0263" diaginertia="9.14005e-06 8e-06 1.85995e-06"/>
                                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="fingertip"/>
                                </body>
                              </body>
                              <body name="gripper_right_motor_single_link" pos="0 -0.02025 -0.03">
                                <inertial pos="0.02589 -0.01284 -0.0064" quat="0.322443 0.741911 0.0926317 0.580532" mass="0.14765" diaginertia="0.000221337 0.000134932 0.000101731"/>
                                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="gripper_motor_single"/>
                              </body>
                              <body name="gripper_right_inner_single_link" pos="0 -0.00525 -0.05598">
                                <inertial pos="0 -0.03253 -0.01883" quat="0.67243 0.21872 -0.21872 0.67243" mass="0.05356" diaginertia="4.73676e-05 4.7e-05 1.16324e-05"/>
                                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="1 0.5 0 1" density="0" mesh="inner_single"/>
                                <body name="gripper_right_fingertip_3_link" pos="0 -0.04589 -0.06553" quat="0 0 0 1">
                                  <inertial pos="0 0.0046 -0.00254" quat="0.705396 0.0491572 -0.0491572 0.705396" mass="0.0263" diaginertia="9.14005e-06 8e-06 1.85995e-06"/>
                                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="fingertip"/>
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
            </body>
          </body>
        </body>
      </body>
      <body name="leg_left_1_link" pos="-0.02 0.085 -0.27105">
        <inertial pos="0.0232 -9e-05 0.04949" quat="0.6738 0.219771 0.200752 0.676308" mass="1.88569" diaginertia="0.00599623 0.00441811 0.00264966"/>
        <joint name="leg_left_1_joint" range="-0.349066 1.5708" actuatorfrcrange="-100 100" armature="0.1" damping="1"/>
        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="hip_z_lo_res"/>
        <body name="leg_left_2_link">
          <inertial pos="0.01583 -0.00021 0.00619" quat="-0.0499515 0.602375 0.0681769 0.793726" mass="2.37607" diaginertia="0.00422683 0.00404402 0.00333816"/>
          <joint name="leg_left_2_joint" range="-0.5236 0.5236" actuatorfrcrange="-160 160" armature="0.1" damping="1" axis="1 0 0"/>
          <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="hip_x_lo_res"/>
          <body name="leg_left_3_link">
            <inertial pos="0.00658 0.06563 -0.17278" quat="0.994625 0.0976817 0.0129228 -0.0318171" mass="6.82734" diaginertia="0.123997 0.111725 0.0244428"/>
            <joint name="leg_left_3_joint" range="-2.095 0.7" actuatorfrcrange="-160 160" armature="0.1" damping="1" axis="0 1 0"/>
            <geom pos="-1.56125e-17 -1.249e-16 3.05311e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="hip_y_lo_res"/>
            <body name="leg_left_4_link" pos="0 0 -0.38">
              <inertial pos="0.0152 0.02331 -0.12063" quat="0.999311 -0.0367851 0.00357784 0.0033656" mass="3.63668" diaginertia="0.0353164 0.029432 0.0116426"/>
              <joint name="leg_left_4_joint" range="0 2.618" actuatorfrcrange="-300 300" armature="0.1" damping="1" axis="0 1 0"/>
              <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="knee_lo_res"/>
              <body name="leg_left_5_link" pos="0 0 -0.325">
                <inertial pos="-0.01106 0.04708 0.05271" quat="0.948754 0.175584 0.0618777 -0.255357" mass="1.24433" diaginertia="0.0119817 0.0100789 0.00286034"/>
                <joint name="leg_left_5_joint" range="-1.309 0.768" actuatorfrcrange="-160 160" armature="0.1" damping="1" axis="0 1 0"/>
                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="ankle_Y_lo_res"/>
                <body name="leg_left_6_link">
                  <inertial pos="-0.02087 -0.00019 -0.06059" quat="0.619968 0.349922 0.357589 0.604421" mass="1.59457" diaginertia="0.00657256 0.00564348 0.00323796"/>
                  <joint name="leg_left_6_joint" range="-0.5236 0.5236" actuatorfrcrange="-100 100" armature="0.1" damping="1" axis="1 0 0"/>
                  <geom pos="1.14492e-16 7.58942e-18 2.498e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="ankle_X_lo_res"/>
                  <body name="left_sole_link" pos="0 0 -0.107">
                    <inertial pos="0 0 0" mass="0.01" diaginertia="0.0001 0.0001 0.0001"/>
                    <geom name="left_sole_box" size="0.1104 0.0672 0.005" pos="-0.0059 0 0.005" type="box" conaffinity="0" group="3" rgba="0.8 0.3 0.2 0.5" density="0"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="leg_right_1_link" pos="-0.02 -0.085 -0.27105">
        <inertial pos="0.0232 -9e-05 0.04949" quat="0.6738 0.219771 0.200752 0.676308" mass="1.88569" diaginertia="0.00599623 0.00441811 0.00264966"/>
        <joint name="leg_right_1_joint" range="-1.5708 0.349066" actuatorfrcrange="-100 100" armature="0.1" damping="1"/>
        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="hip_z_lo_res1"/>
        <body name="leg_right_2_link">
          <inertial pos="0.01583 -0.00021 0.00619" quat="-0.0499515 0.602375 0.0681769 0.793726" mass="2.37607" diaginertia="0.00422683 0.00404402 0.00333816"/>
          <joint name="leg_right_2_joint" range="-0.5236 0.5236" actuatorfrcrange="-160 160" armature="0.1" damping="1" axis="1 0 0"/>
          <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="hip_x_lo_res1"/>
          <body name="leg_right_3_link">
            <inertial pos="0.00658 -0.06563 -0.17278" quat="0.994625 -0.0976817 0.0129228 0.0318171" mass="6.82734" diaginertia="0.123997 0.111725 0.0244428"/>
            <joint name="leg_right_3_joint" range="-2.095 0.7" actuatorfrcrange="-160 160" armature="0.1" damping="1" axis="0 1 0"/>
            <geom pos="-1.56125e-17 1.249e-16 3.05311e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="hip_y_lo_res1"/>
            <body name="leg_right_4_link" pos="0 0 -0.38">
              <inertial pos="0.0152 -0.02331 -0.12063" quat="0.999311 0.0367851 0.00357784 -0.0033656" mass="3.63668" diaginertia="0.0353164 0.029432 0.0116426"/>
              <joint name="leg_right_4_joint" range="0 2.618" actuatorfrcrange="-300 300" armature="0.1" damping="1" axis="0 1 0"/>
              <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="knee_lo_res1"/>
              <body name="leg_right_5_link" pos="0 0 -0.325">
                <inertial pos="-0.01106 -0.04708 0.05271" quat="0.948754 -0.175584 0.0618777 0.255357" mass="1.24433" diaginertia="0.0119817 0.0100789 0.00286034"/>
                <joint name="leg_right_5_joint" range="-1.309 0.768" actuatorfrcrange="-160 160" armature="0.1" damping="1" axis="0 1 0"/>
                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="ankle_Y_lo_res1"/>
                <body name="leg_right_6_link">
                  <inertial pos="-0.02087 -0.00019 -0.06059" quat="0.619968 0.349922 0.357589 0.604421" mass="1.59457" diaginertia="0.00657256 0.00564348 0.00323796"/>
                  <joint name="leg_right_6_joint" range="-0.5236 0.5236" actuatorfrcrange="-100 100" armature="0.1" damping="1" axis="1 0 0"/>
                  <geom pos="1.14492e-16 -1.01915e-17 2.498e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="ankle_X_lo_res1"/>
                  <body name="right_sole_link" pos="0 0 -0.107">
                    <inertial pos="0 0 0" mass="0.01" diaginertia="0.0001 0.0001 0.0001"/>
                    <geom name="right_sole_box" size="0.1104 0.0672 0.005" pos="-0.0059 0 0.005" type="box" conaffinity="0" group="3" rgba="0.8 0.3 0.2 0.5" density="0"/>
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
    <general name="torso_1" joint="torso_1_joint" ctrlrange="-1.309 1.309" ctrllimited="true" forcelimited="true" forcerange="-78 78" input="pos" biastype="affine" gainprm="3900" biasprm="0 -3900 -85.8"/>
    <general name="torso_2" joint="torso_2_joint" ctrlrange="-0.261799 0.785398" ctrllimited="true" forcelimited="true" forcerange="-78 78" input="pos" biastype="affine" gainprm="3900" biasprm="0 -3900 -85.8"/>
    <general name="head_1" joint="head_1_joint" ctrlrange="-0.261799 0.785398" ctrllimited="true" forcelimited="true" forcerange="-8 8" input="pos" biastype="affine" gainprm="400" biasprm="0 -400 -8.8"/>
    <general name="head_2" joint="head_2_joint" ctrlrange="-1.309 1.309" ctrllimited="true" forcelimited="true" forcerange="-4 4" input="pos" biastype="affine" gainprm="200" biasprm="0 -200 -4.4"/>
    <general name="arm_left_1" joint="arm_left_1_joint" ctrlrange="-1.5708 0.523599" ctrllimited="true" forcelimited="true" forcerange="-44.64 44.64" input="pos" biastype="affine" gainprm="2232" biasprm="0 -2232 -49.104"/>
    <general name="arm_left_2" joint="arm_left_2_joint" ctrlrange="0 2.87979" ctrllimited="true" forcelimited="true" forcerange="-22.32 22.32" input="pos" biastype="affine" gainprm="1116" biasprm="0 -1116 -24.552"/>
    <general name="arm_left_3" joint="arm_left_3_joint" ctrlrange="-2.44346 2.44346" ctrllimited="true" forcelimited="true" forcerange="-17.86 17.86" input="pos" biastype="affine" gainprm="893" biasprm="0 -893 -19.646"/>
    <general name="arm_left_4" joint="arm_left_4_joint" ctrlrange="-2.35619 0" ctrllimited="true" forcelimited="true" forcerange="-17.86 17.86" input="pos" biastype="affine" gainprm="893" biasprm="0 -893 -19.646"/>
    <general name="arm_left_5" joint="arm_left_5_joint" ctrlrange="-2.53073 2.53073" ctrllimited="true" forcelimited="true" forcerange="-3 3" input="pos" biastype="affine" gainprm="150" biasprm="0 -150 -3.3"/>
    <general name="arm_left_6" joint="arm_left_6_joint" ctrlrange="-1.39626 1.39626" ctrllimited="true" forcelimited="true" forcerange="-6.6 6.6" input="pos" biastype="affine" gainprm="330" biasprm="0 -330 -7.26"/>
    <general name="arm_left_7" joint="arm_left_7_joint" ctrlrange="-0.698132 0.698132" ctrllimited="true" forcelimited="true" forcerange="-6.6 6.6" input="pos" biastype="affine" gainprm="330" biasprm="0 -330 -7.26"/>
    <general name="gripper_left" joint="gripper_left_joint" ctrlrange="-1.0472 0" ctrllimited="true" forcelimited="true" forcerange="-1 1" input="pos" biastype="affine" gainprm="50" biasprm="0 -50 -1.1"/>
    <general name="arm_right_1" joint="arm_right_1_joint" ctrlrange="-0.523599 1.5708" ctrllimited="true" forcelimited="true" forcerange="-44.64 44.64" input="pos" biastype="affine" gainprm="2232" biasprm="0 -2232 -49.104"/>
    <general name="arm_right_2" joint="arm_right_2_joint" ctrlrange="-2.87979 0" ctrllimited="true" forcelimited="true" forcerange="-22.32 22.32" input="pos" biastype="affine" gainprm="1116" biasprm="0 -1116 -24.552"/>
    <general name="arm_right_3" joint="arm_right_3_joint" ctrlrange="-2.44346 2.44346" ctrllimited="true" forcelimited="true" forcerange="-17.86 17.86" input="pos" biastype="affine" gainprm="893" biasprm="0 -893 -19.646"/>
    <general name="arm_right_4" joint="arm_right_4_joint" ctrlrange="-2.35619 0" ctrllimited="true" forcelimited="true" forcerange="-17.86 17.86" input="pos" biastype="affine" gainprm="893" biasprm="0 -893 -19.646"/>
    <general name="arm_right_5" joint="arm_right_5_joint" ctrlrange="-2.53073 2.53073" ctrllimited="true" forcelimited="true" forcerange="-3 3" input="pos" biastype="affine" gainprm="150" biasprm="0 -150 -3.3"/>
    <general name="arm_right_6" joint="arm_right_6_joint" ctrlrange="-1.39626 1.39626" ctrllimited="true" forcelimited="true" forcerange="-6.6 6.6" input="pos" biastype="affine" gainprm="330" biasprm="0 -330 -7.26"/>
    <general name="arm_right_7" joint="arm_right_7_joint" ctrlrange="-0.698132 0.698132" ctrllimited="true" forcelimited="true" forcerange="-6.6 6.6" input="pos" biastype="affine" gainprm="330" biasprm="0 -330 -7.26"/>
    <general name="gripper_right" joint="gripper_right_joint" ctrlrange="-1.0472 0" ctrllimited="true" forcelimited="true" forcerange="-1 1" input="pos" biastype="affine" gainprm="50" biasprm="0 -50 -1.1"/>
    <general name="leg_left_1" joint="leg_left_1_joint" ctrlrange="-0.349066 1.5708" ctrllimited="true" forcelimited="true" forcerange="-100 100" input="pos" biastype="affine" gainprm="10000" biasprm="0 -10000 -220"/>
    <general name="leg_left_2" joint="leg_left_2_joint" ctrlrange="-0.5236 0.5236" ctrllimited="true" forcelimited="true" forcerange="-160 160" input="pos" biastype="affine" gainprm="16000" biasprm="0 -16000 -352"/>
    <general name="leg_left_3" joint="leg_left_3_joint" ctrlrange="-2.095 0.7" ctrllimited="true" forcelimited="true" forcerange="-160 160" input="pos" biastype="affine" gainprm="16000" biasprm="0 -16000 -352"/>
    <general name="leg_left_4" joint="leg_left_4_joint" ctrlrange="0 2.618" ctrllimited="true" forcelimited="true" forcerange="-300 300" input="pos" biastype="affine" gainprm="30000" biasprm="0 -30000 -660"/>
    <general name="leg_left_5" joint="leg_left_5_joint" ctrlrange="-1.309 0.768" ctrllimited="true" forcelimited="true" forcerange="-160 160" input="pos" biastype="affine" gainprm="16000" biasprm="0 -16000 -352"/>
    <general name="leg_left_6" joint="leg_left_6_joint" ctrlrange="-0.5236 0.5236" ctrllimited="true" forcelimited="true" forcerange="-100 100" input="pos" biastype="affine" gainprm="10000" biasprm="0 -10000 -220"/>
    <general name="leg_right_1" joint="leg_right_1_joint" ctrlrange="-1.5708 0.349066" ctrllimited="true" forcelimited="true" forcerange="-100 100" input="pos" biastype="affine" gainprm="10000" biasprm="0 -10000 -220"/>
    <general name="leg_right_2" joint="leg_right_2_joint" ctrlrange="-0.5236 0.5236" ctrllimited="true" forcelimited="true" forcerange="-160 160" input="pos" biastype="affine" gainprm="16000" biasprm="0 -16000 -352"/>
    <general name="leg_right_3" joint="leg_right_3_joint" ctrlrange="-2.095 0.7" ctrllimited="true" forcelimited="true" forcerange="-160 160" input="pos" biastype="affine" gainprm="16000" biasprm="0 -16000 -352"/>
    <general name="leg_right_4" joint="leg_right_4_joint" ctrlrange="0 2.618" ctrllimited="true" forcelimited="true" forcerange="-300 300" input="pos" biastype="affine" gainprm="30000" biasprm="0 -30000 -660"/>
    <general name="leg_right_5" joint="leg_right_5_joint" ctrlrange="-1.309 0.768" ctrllimited="true" forcelimited="true" forcerange="-160 160" input="pos" biastype="affine" gainprm="16000" biasprm="0 -16000 -352"/>
    <general name="leg_right_6" joint="leg_right_6_joint" ctrlrange="-0.5236 0.5236" ctrllimited="true" forcelimited="true" forcerange="-100 100" input="pos" biastype="affine" gainprm="10000" biasprm="0 -10000 -220"/>
  </actuator>

  <keyframe>
    <key name="half_sitting" qpos="0 0 1.01927 1 0 0 0 0 0.006761 0 0 0.25847 0.173046 -0.0002 -0.525366 0 0 0.1 0 -0.25847 -0.173046 0.0002 -0.525366 0 0 0.1 0 0 0 -0.411354 0.859395 -0.448041 -0.001708 0 0 -0.411354 0.859395 -0.448041 -0.001708" ctrl="0 0.006761 0 0 0.25847 0.173046 -0.0002 -0.525366 0 0 0.1 0 -0.25847 -0.173046 0.0002 -0.525366 0 0 0.1 0 0 0 -0.411354 0.859395 -0.448041 -0.001708 0 0 -0.411354 0.859395 -0.448041 -0.001708"/>
  </keyframe>
</mujoco>
