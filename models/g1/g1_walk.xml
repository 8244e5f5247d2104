<mujoco model="g1_walk">
  <compiler angle="radian" meshdir="EXAMPLE_ROBOT_DATA_ROBOTS"/>

  <option integrator="implicitfast" cone="elliptic"/>

  <size nkey="1"/>

  <asset>
    <mesh name="pelvis" content_type="model/stl" file="g1_description/meshes/pelvis.STL"/>
    <mesh name="pelvis_contour_link" content_type="model/stl" file="g1_description/meshes/pelvis_contour_link.STL"/>
    <mesh name="left_hip_pitch_link" content_type="model/stl" file="g1_description/meshes/left_hip_pitch_link.STL"/>
    <mesh name="left_hip_roll_link" content_type="model/stl" file="g1_description/meshes/left_hip_roll_link.STL"/>
    <mesh name="left_hip_yaw_link" content_type="model/stl" file="g1_description/meshes/left_hip_yaw_link.STL"/>
    <mesh name="left_knee_link" content_type="model/stl" file="g1_description/meshes/left_knee_link.STL"/>
    <mesh name="left_ankle_pitch_link" content_type="model/stl" file="g1_description/meshes/left_ankle_pitch_link.STL"/>
    <mesh name="left_ankle_roll_link" content_type="model/stl" file="g1_description/meshes/left_ankle_roll_link.STL"/>
    <mesh name="right_hip_pitch_link" content_type="model/stl" file="g1_description/meshes/right_hip_pitch_link.STL"/>
    <mesh name="right_hip_roll_link" content_type="model/stl" file="g1_description/meshes/right_hip_roll_link.STL"/>
    <mesh name="right_hip_yaw_link" content_type="model/stl" file="g1_description/meshes/right_hip_yaw_link.STL"/>
    <mesh name="right_knee_link" content_type="model/stl" file="g1_description/meshes/right_knee_link.STL"/>
    <mesh name="right_ankle_pitch_link" content_type="model/stl" file="g1_description/meshes/right_ankle_pitch_link.STL"/>
    <mesh name="right_ankle_roll_link" content_type="model/stl" file="g1_description/meshes/right_ankle_roll_link.STL"/>
    <mesh name="waist_yaw_link_rev_1_0" content_type="model/stl" file="g1_description/meshes/waist_yaw_link_rev_1_0.STL"/>
    <mesh name="waist_roll_link_rev_1_0" content_type="model/stl" file="g1_description/meshes/waist_roll_link_rev_1_0.STL"/>
    <mesh name="torso_link_rev_1_0" content_type="model/stl" file="g1_description/meshes/torso_link_rev_1_0.STL"/>
    <mesh name="logo_link" content_type="model/stl" file="g1_description/meshes/logo_link.STL"/>
    <mesh name="head_link" content_type="model/stl" file="g1_description/meshes/head_link.STL"/>
    <mesh name="left_shoulder_pitch_link" content_type="model/stl" file="g1_description/meshes/left_shoulder_pitch_link.STL"/>
    <mesh name="left_shoulder_roll_link" content_type="model/stl" file="g1_description/meshes/left_shoulder_roll_link.STL"/>
    <mesh name="left_shoulder_yaw_link" content_type="model/stl" file="g1_description/meshes/left_shoulder_yaw_link.STL"/>
    <mesh name="left_elbow_link" content_type="model/stl" file="g1_description/meshes/left_elbow_link.STL"/>
    <mesh name="left_wrist_roll_link" content_type="model/stl" file="g1_description/meshes/left_wrist_roll_link.STL"/>
    <mesh name="left_wrist_pitch_link" content_type="model/stl" file="g1_description/meshes/left_wrist_pitch_link.STL"/>
    <mesh name="left_wrist_yaw_link" content_type="model/stl" file="g1_description/meshes/left_wrist_yaw_link.STL"/>
    <mesh name="left_rubber_hand" content_type="model/stl" file="g1_description/meshes/left_rubber_hand.STL"/>
    <mesh name="right_shoulder_pitch_link" content_type="model/stl" file="g1_description/meshes/right_shoulder_pitch_link.STL"/>
    <mesh name="right_shoulder_roll_link" content_type="model/stl" file="g1_description/meshes/right_shoulder_roll_link.STL"/>
    <mesh name="right_shoulder_yaw_link" content_type="model/stl" file="g1_description/meshes/right_shoulder_yaw_link.STL"/>
    <mesh name="right_elbow_link" content_type="model/stl" file="g1_description/meshes/right_elbow_link.STL"/>
    <mesh name="right_wrist_roll_link" content_type="model/stl" file="g1_description/meshes/right_wrist_roll_link.STL"/>
    <mesh name="right_wrist_pitch_link" content_type="model/stl" file="g1_description/meshes/right_wrist_pitch_link.STL"/>
    <mesh name="right_wrist_yaw_link" content_type="model/stl" file="g1_description/meshes/right_wrist_yaw_link.STL"/>
    <mesh name="right_rubber_hand" content_type="model/stl" file="g1_description/meshes/right_rubber_hand.STL"/>
  </asset>

  <worldbody>
    <geom name="floor" size="0 0 0.05" type="plane" contype="0" rgba="0.6 0.65 0.7 1"/>
    <light name="sun" pos="0 0 4" dir="0.282216 0.188144 -0.940721" diffuse="0.8 0.8 0.8" type="directional"/>
    <body name="pelvis">
      <inertial pos="0 0 -0.07605" quat="1 0 -0.000399148 0" mass="3.813" diaginertia="0.010549 0.0093089 0.0079184"/>
      <joint name="root_joint" type="free"/>
      <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="pelvis"/>
      <body name="pelvis_contour_link">
        <inertial pos="0 0 0" mass="0.001" diaginertia="1e-07 1e-07 1e-07"/>
        <geom pos="-4.22839e-18 -6.43745e-20 4.85723e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="pelvis_contour_link"/>
      </body>
      <body name="left_hip_pitch_link" pos="0 0.064452 -0.1027">
        <inertial pos="0.002741 0.047791 -0.02606" quat="0.954862 0.293964 0.0302556 0.0301222" mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="left_hip_pitch_joint" range="-2.5307 2.8798" actuatorfrcrange="-88 88" armature="0.02" damping="1" axis="0 1 0"/>
        <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="left_hip_pitch_link"/>
        <body name="left_hip_roll_link" pos="0 0.052 -0.030465" quat="0.996179 0 -0.0873386 0">
          <inertial pos="0.029812 -0.001045 -0.087934" quat="0.977808 -1.97102e-05 0.205576 -0.0403793" mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="left_hip_roll_joint" range="-0.5236 2.9671" actuatorfrcrange="-139 139" armature="0.02" damping="1" axis="1 0 0"/>
          <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_hip_roll_link"/>
          <body name="left_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 -0.010981 -0.15078" quat="0.600598 0.15832 0.223482 0.751181" mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="left_hip_yaw_joint" range="-2.7576 2.7576" actuatorfrcrange="-88 88" armature="0.02" damping="1"/>
            <geom pos="8.32667e-17 8.23994e-18 2.498e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_hip_yaw_link"/>
            <body name="left_knee_link" pos="-0.078273 0.0021489 -0.17734" quat="0.996179 0 0.0873386 0">
              <inertial pos="0.005457 0.003964 -0.12074" quat="0.923418 -0.0327699 0.0158246 0.382067" mass="1.932" diaginertia="0.0113804 0.0112778 0.00146458"/>
              <joint name="left_knee_joint" range="-0.087267 2.8798" actuatorfrcrange="-139 139" armature="0.02" damping="1" axis="0 1 0"/>
              <geom pos="-3.29597e-17 -7.37257e-18 3.33067e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_knee_link"/>
              <body name="left_ankle_pitch_link" pos="0 -9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" quat="0.603053 0.369225 0.369225 0.603053" mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="left_ankle_pitch_joint" range="-0.87267 0.5236" actuatorfrcrange="-35 35" armature="0.02" damping="1" axis="0 1 0"/>
                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_ankle_pitch_link"/>
                <body name="left_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425" quat="-0.000481092 0.728482 -0.000618967 0.685065" mass="0.608" diaginertia="0.00167218 0.0016161 0.000217621"/>
                  <joint name="left_ankle_roll_joint" range="-0.2618 0.2618" actuatorfrcrange="-35 35" armature="0.02" damping="1" axis="1 0 0"/>
                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="left_ankle_roll_link"/>
                  <geom name="left_sole_box" size="0.09 0.03 0.005" pos="0.03 0 -0.0304" type="box" conaffinity="0" group="3" rgba="0.8 0.3 0.2 0.5" density="0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="right_hip_pitch_link" pos="0 -0.064452 -0.1027">
        <inertial pos="0.002741 -0.047791 -0.02606" quat="0.954862 -0.293964 0.0302556 -0.0301222" mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="right_hip_pitch_joint" range="-2.5307 2.8798" actuatorfrcrange="-88 88" armature="0.02" damping="1" axis="0 1 0"/>
        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="right_hip_pitch_link"/>
        <body name="right_hip_roll_link" pos="0 -0.052 -0.030465" quat="0.996179 0 -0.0873386 0">
          <inertial pos="0.029812 0.001045 -0.087934" quat="0.977808 1.97102e-05 0.205576 0.0403793" mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="right_hip_roll_joint" range="-2.9671 0.5236" actuatorfrcrange="-139 139" armature="0.02" damping="1" axis="1 0 0"/>
          <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_hip_roll_link"/>
          <body name="right_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 0.010981 -0.15078" quat="0.751181 0.223482 0.15832 0.600598" mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="right_hip_yaw_joint" range="-2.7576 2.7576" actuatorfrcrange="-88 88" armature="0.02" damping="1"/>
            <geom pos="9.71445e-17 -9.97466e-18 2.91434e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_hip_yaw_link"/>
            <body name="right_knee_link" pos="-0.078273 -0.0021489 -0.17734" quat="0.996179 0 0.0873386 0">
              <inertial pos="0.005457 -0.003964 -0.12074" quat="0.923439 0.0345276 0.0116333 -0.382012" mass="1.932" diaginertia="0.011374 0.0112843 0.00146452"/>
              <joint name="right_knee_joint" range="-0.087267 2.8798" actuatorfrcrange="-139 139" armature="0.02" damping="1" axis="0 1 0"/>
              <geom pos="-4.33681e-17 9.54098e-18 4.30211e-16" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_knee_link"/>
              <body name="right_ankle_pitch_link" pos="0 9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" quat="0.603053 0.369225 0.369225 0.603053" mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="right_ankle_pitch_joint" range="-0.87267 0.5236" actuatorfrcrange="-35 35" armature="0.02" damping="1" axis="0 1 0"/>
                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_ankle_pitch_link"/>
                <body name="right_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425" quat="0.000481092 0.728482 0.000618967 0.685065" mass="0.608" diaginertia="0.00167218 0.0016161 0.000217621"/>
                  <joint name="right_ankle_roll_joint" range="-0.2618 0.2618" actuatorfrcrange="-35 35" armature="0.02" damping="1" axis="1 0 0"/>
                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="right_ankle_roll_link"/>
                  <geom name="right_sole_box" size="0.09 0.03 0.005" pos="0.03 0 -0.0304" type="box" conaffinity="0" group="3" rgba="0.8 0.3 0.2 0.5" density="0"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
      <body name="waist_yaw_link">
        <inertial pos="0.003494 0.000233 0.018034" quat="0.289697 0.591001 -0.337795 0.672821" mass="0.214" diaginertia="0.000163531 0.000107714 0.000102205"/>
        <joint name="waist_yaw_joint" range="-2.618 2.618" actuatorfrcrange="-88 88" armature="0.02" damping="1"/>
        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="waist_yaw_link_rev_1_0"/>
        <body name="waist_roll_link" pos="-0.0039635 0 0.044">
          <inertial pos="0 2.3e-05 0" quat="0.5 0.5 -0.5 0.5" mass="0.086" diaginertia="8.245e-06 7.079e-06 6.339e-06"/>
          <joint name="waist_roll_joint" range="-0.52 0.52" actuatorfrcrange="-35 35" armature="0.02" damping="1" axis="1 0 0"/>
          <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="waist_roll_link_rev_1_0"/>
          <body name="torso_link">
            <inertial pos="0.000931 0.000346 0.15082" quat="0.99965 -0.000442591 0.0264193 0.00143178" mass="6.78" diaginertia="0.0591438 0.0470139 0.0255583"/>
            <joint name="waist_pitch_joint" range="-0.52 0.52" actuatorfrcrange="-35 35" armature="0.02" damping="1" axis="0 1 0"/>
            <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="torso_link_rev_1_0"/>
            <body name="logo_link" pos="0.0039635 0 -0.044">
              <inertial pos="0 0 0" mass="0.001" diaginertia="1e-07 1e-07 1e-07"/>
              <geom pos="8.34836e-18 -9.97466e-18 -2.38698e-15" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="logo_link"/>
            </body>
            <body name="head_link" pos="0.0039635 0 -0.044">
              <inertial pos="0.005267 0.000299 0.449869" quat="0.698214 0.0103452 0.0112082 0.715727" mass="1.036" diaginertia="0.00418528 0.00408711 0.00180579"/>
              <geom type="mesh" contype="0" conaffinity="0" group="1" rgba="0.2 0.2 0.2 1" density="0" mesh="head_link"/>
            </body>
            <body name="imu_in_torso" pos="-0.03959 -0.00224 0.14792"/>
            <body name="d435_link" pos="0.0576235 0.01753 0.42987" quat="0.91496 0 0.403545 0"/>
            <body name="mid360_link" pos="0.0002835 3e-05 0.41618" quat="0.999799 0 0.0200699 0"/>
            <body name="left_shoulder_pitch_link" pos="0.0039563 0.10022 0.24778" quat="0.990264 0.139201 1.38722e-05 -9.86868e-05">
              <inertial pos="0 0.035892 -0.011628" quat="0.654152 0.0130458 -0.326267 0.68225" mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="left_shoulder_pitch_joint" range="-3.0892 2.6704" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="0 1 0"/>
              <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_shoulder_pitch_link"/>
              <body name="left_shoulder_roll_link" pos="0 0.038 -0.013831" quat="0.990268 -0.139172 0 0">
                <inertial pos="-0.000227 0.00727 -0.063243" quat="0.701256 -0.0196219 -0.00710356 0.712604" mass="0.643" diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="left_shoulder_roll_joint" range="-1.5882 2.2515" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="1 0 0"/>
                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_shoulder_roll_link"/>
                <body name="left_shoulder_yaw_link" pos="0 0.00624 -0.1032">
                  <inertial pos="0.010773 -0.002949 -0.072009" quat="0.716879 -0.0964829 -0.0679942 0.687134" mass="0.734" diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="left_shoulder_yaw_joint" range="-2.618 2.618" actuatorfrcrange="-25 25" armature="0.02" damping="1"/>
                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_shoulder_yaw_link"/>
                  <body name="left_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 0.004454 -0.010062" quat="0.541765 0.636132 0.388821 0.388129" mass="0.6" diaginertia="0.000443035 0.000421612 0.000259353"/>
                    <joint name="left_elbow_joint" range="-1.0472 2.0944" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="0 1 0"/>
                    <geom pos="-3.33067e-16 -5.37764e-17 5.37764e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_elbow_link"/>
                    <body name="left_wrist_roll_link" pos="0.1 0.00188791 -0.01">
                      <inertial pos="0.0171394 0.000537591 4.8864e-07" quat="0.575338 0.411667 -0.574906 0.411094" mass="0.085445" diaginertia="5.48211e-05 4.96646e-05 3.57798e-05"/>
                      <joint name="left_wrist_roll_joint" range="-1.97222 1.97222" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="1 0 0"/>
                      <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_wrist_roll_link"/>
                      <body name="left_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 -0.00111685 -0.00111658" quat="0.249997 0.661363 0.293035 0.643608" mass="0.48405" diaginertia="0.000430353 0.000429873 0.000164648"/>
                        <joint name="left_wrist_pitch_joint" range="-1.61443 1.61443" actuatorfrcrange="-5 5" armature="0.02" damping="1" axis="0 1 0"/>
                        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_wrist_pitch_link"/>
                        <body name="left_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0220038 0.000494851 0.000538611" quat="0.682761 -0.121337 -0.135119 0.707713" mass="0.0845765" diaginertia="5.97564e-05 5.09807e-05 3.75684e-05"/>
                          <joint name="left_wrist_yaw_joint" range="-1.61443 1.61443" actuatorfrcrange="-5 5" armature="0.02" damping="1"/>
                          <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_wrist_yaw_link"/>
                          <body name="left_rubber_hand" pos="0.0415 0.003 0">
                            <inertial pos="0.0536131 -0.00295905 0.00215413" quat="0.538123 0.552264 0.435405 0.464597" mass="0.17" diaginertia="0.000288486 0.000218824 9.39911e-05"/>
                            <geom pos="-3.747e-16 3.90313e-17 -1.77809e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="left_rubber_hand"/>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
            <body name="right_shoulder_pitch_link" pos="0.0039563 -0.10021 0.24778" quat="0.990264 -0.139201 1.38722e-05 9.86868e-05">
              <inertial pos="0 -0.035892 -0.011628" quat="0.68225 -0.326267 0.0130458 0.654152" mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="right_shoulder_pitch_joint" range="-3.0892 2.6704" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="0 1 0"/>
              <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_shoulder_pitch_link"/>
              <body name="right_shoulder_roll_link" pos="0 -0.038 -0.013831" quat="0.990268 0.139172 0 0">
                <inertial pos="-0.000227 -0.00727 -0.063243" quat="0.712604 -0.00710356 -0.0196219 0.701256" mass="0.643" diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="right_shoulder_roll_joint" range="-2.2515 1.5882" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="1 0 0"/>
                <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_shoulder_roll_link"/>
                <body name="right_shoulder_yaw_link" pos="0 -0.00624 -0.1032">
                  <inertial pos="0.010773 0.002949 -0.072009" quat="0.687134 -0.0679942 -0.0964829 0.716879" mass="0.734" diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="right_shoulder_yaw_joint" range="-2.618 2.618" actuatorfrcrange="-25 25" armature="0.02" damping="1"/>
                  <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_shoulder_yaw_link"/>
                  <body name="right_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 -0.004454 -0.010062" quat="0.388129 0.388821 0.636132 0.541765" mass="0.6" diaginertia="0.000443035 0.000421612 0.000259353"/>
                    <joint name="right_elbow_joint" range="-1.0472 2.0944" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="0 1 0"/>
                    <geom pos="-3.33067e-16 5.0307e-17 5.37764e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_elbow_link"/>
                    <body name="right_wrist_roll_link" pos="0.1 -0.00188791 -0.01">
                      <inertial pos="0.0171394 -0.000537591 4.8864e-07" quat="0.411667 0.575338 -0.411094 0.574906" mass="0.085445" diaginertia="5.48211e-05 4.96646e-05 3.57798e-05"/>
                      <joint name="right_wrist_roll_joint" range="-1.97222 1.97222" actuatorfrcrange="-25 25" armature="0.02" damping="1" axis="1 0 0"/>
                      <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_wrist_roll_link"/>
                      <body name="right_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 0.00111685 -0.00111658" quat="0.643608 0.293035 0.661363 0.249997" mass="0.48405" diaginertia="0.000430353 0.000429873 0.000164648"/>
                        <joint name="right_wrist_pitch_joint" range="-1.61443 1.61443" actuatorfrcrange="-5 5" armature="0.02" damping="1" axis="0 1 0"/>
                        <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_wrist_pitch_link"/>
                        <body name="right_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0220038 -0.000494851 0.000538611" quat="0.707713 -0.135119 -0.121337 0.682761" mass="0.0845765" diaginertia="5.97564e-05 5.09807e-05 3.75684e-05"/>
                          <joint name="right_wrist_yaw_joint" range="-1.61443 1.61443" actuatorfrcrange="-5 5" armature="0.02" damping="1"/>
                          <geom quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_wrist_yaw_link"/>
                          <body name="right_rubber_hand" pos="0.0415 -0.003 0">
                            <inertial pos="0.0536131 0.00295905 0.00215413" quat="0.464597 0.435405 0.552264 0.538123" mass="0.17" diaginertia="0.000288486 0.000218824 9.39911e-05"/>
                            <geom pos="-3.46945e-16 -3.20924e-17 -1.64799e-17" quat="1 0 0 0" type="mesh" contype="0" conaffinity="0" group="1" rgba="0.7 0.7 0.7 1" density="0" mesh="right_rubber_hand"/>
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
      <body name="imu_in_pelvis" pos="0.04525 0 -0.08339"/>
    </body>
  </worldbody>

  <actuator>
    <general name="left_hip_pitch" joint="left_hip_pitch_joint" ctrlrange="-2.5307 2.8798" ctrllimited="true" forcelimited="true" forcerange="-88 88" input="pos" biastype="affine" gainprm="4400" biasprm="0 -4400 -96.8"/>
    <general name="left_hip_roll" joint="left_hip_roll_joint" ctrlrange="-0.5236 2.9671" ctrllimited="true" forcelimited="true" forcerange="-139 139" input="pos" biastype="affine" gainprm="6950" biasprm="0 -6950 -152.9"/>
    <general name="left_hip_yaw" joint="left_hip_yaw_joint" ctrlrange="-2.7576 2.7576" ctrllimited="true" forcelimited="true" forcerange="-88 88" input="pos" biastype="affine" gainprm="4400" biasprm="0 -4400 -96.8"/>
    <general name="left_knee" joint="left_knee_joint" ctrlrange="-0.087267 2.8798" ctrllimited="true" forcelimited="true" forcerange="-139 139" input="pos" biastype="affine" gainprm="6950" biasprm="0 -6950 -152.9"/>
    <general name="left_ankle_pitch" joint="left_ankle_pitch_joint" ctrlrange="-0.87267 0.5236" ctrllimited="true" forcelimited="true" forcerange="-35 35" input="pos" biastype="affine" gainprm="1750" biasprm="0 -1750 -38.5"/>
    <general name="left_ankle_roll" joint="left_ankle_roll_joint" ctrlrange="-0.2618 0.2618" ctrllimited="true" forcelimited="true" forcerange="-35 35" input="pos" biastype="affine" gainprm="1750" biasprm="0 -1750 -38.5"/>
    <general name="right_hip_pitch" joint="right_hip_pitch_joint" ctrlrange="-2.5307 2.8798" ctrllimited="true" forcelimited="true" forcerange="-88 88" input="pos" biastype="affine" gainprm="4400" biasprm="0 -4400 -96.8"/>
    <general name="right_hip_roll" joint="right_hip_roll_joint" ctrlrange="-2.9671 0.5236" ctrllimited="true" forcelimited="true" forcerange="-139 139" input="pos" biastype="affine" gainprm="6950" biasprm="0 -6950 -152.9"/>
    <general name="right_hip_yaw" joint="right_hip_yaw_joint" ctrlrange="-2.7576 2.7576" ctrllimited="true" forcelimited="true" forcerange="-88 88" input="pos" biastype="affine" gainprm="4400" biasprm="0 -4400 -96.8"/>
    <general name="right_knee" joint="right_knee_joint" ctrlrange="-0.087267 2.8798" ctrllimited="true" forcelimited="true" forcerange="-139 139" input="pos" biastype="affine" gainprm="6950" biasprm="0 -6950 -152.9"/>
    <general name="right_ankle_pitch" joint="right_ankle_pitch_joint" ctrlrange="-0.87267 0.5236" ctrllimited="true" forcelimited="true" forcerange="-35 35" input="pos" biastype="affine" gainprm="1750" biasprm="0 -1750 -38.5"/>
    <general name="right_ankle_roll" joint="right_ankle_roll_joint" ctrlrange="-0.2618 0.2618" ctrllimited="true" forcelimited="true" forcerange="-35 35" input="pos" biastype="affine" gainprm="1750" biasprm="0 -1750 -38.5"/>
    <general name="waist_yaw" joint="waist_yaw_joint" ctrlrange="-2.618 2.618" ctrllimited="true" forcelimited="true" forcerange="-88 88" input="pos" biastype="affine" gainprm="2200" biasprm="0 -2200 -48.4"/>
    <general name="waist_roll" joint="waist_roll_joint" ctrlrange="-0.52 0.52" ctrllimited="true" forcelimited="true" forcerange="-35 35" input="pos" biastype="affine" gainprm="875" biasprm="0 -875 -19.25"/>
    <general name="waist_pitch" joint="waist_pitch_joint" ctrlrange="-0.52 0.52" ctrllimited="true" forcelimited="true" forcerange="-35 35" input="pos" biastype="affine" gainprm="875" biasprm="0 -875 -19.25"/>
    <general name="left_shoulder_pitch" joint="left_shoulder_pitch_joint" ctrlrange="-3.0892 2.6704" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="left_shoulder_roll" joint="left_shoulder_roll_joint" ctrlrange="-1.5882 2.2515" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="left_shoulder_yaw" joint="left_shoulder_yaw_joint" ctrlrange="-2.618 2.618" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="left_elbow" joint="left_elbow_joint" ctrlrange="-1.0472 2.0944" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="left_wrist_roll" joint="left_wrist_roll_joint" ctrlrange="-1.97222 1.97222" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="left_wrist_pitch" joint="left_wrist_pitch_joint" ctrlrange="-1.61443 1.61443" ctrllimited="true" forcelimited="true" forcerange="-5 5" input="pos" biastype="affine" gainprm="125" biasprm="0 -125 -2.75"/>
    <general name="left_wrist_yaw" joint="left_wrist_yaw_joint" ctrlrange="-1.61443 1.61443" ctrllimited="true" forcelimited="true" forcerange="-5 5" input="pos" biastype="affine" gainprm="125" biasprm="0 -125 -2.75"/>
    <general name="right_shoulder_pitch" joint="right_shoulder_pitch_joint" ctrlrange="-3.0892 2.6704" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="right_shoulder_roll" joint="right_shoulder_roll_joint" ctrlrange="-2.2515 1.5882" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="right_shoulder_yaw" joint="right_shoulder_yaw_joint" ctrlrange="-2.618 2.618" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="right_elbow" joint="right_elbow_joint" ctrlrange="-1.0472 2.0944" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="right_wrist_roll" joint="right_wrist_roll_joint" ctrlrange="-1.97222 1.97222" ctrllimited="true" forcelimited="true" forcerange="-25 25" input="pos" biastype="affine" gainprm="625" biasprm="0 -625 -13.75"/>
    <general name="right_wrist_pitch" joint="right_wrist_pitch_joint" ctrlrange="-1.61443 1.61443" ctrllimited="true" forcelimited="true" forcerange="-5 5" input="pos" biastype="affine" gainprm="125" biasprm="0 -125 -2.75"/>
    <general name="right_wrist_yaw" joint="right_wrist_yaw_joint" ctrlrange="-1.61443 1.61443" ctrllimited="true" forcelimited="true" forcerange="-5 5" input="pos" biastype="affine" gainprm="125" biasprm="0 -125 -2.75"/>
  </actuator>

  <keyframe>
    <key name="reference" qpos="0 0 0.742012 1 0 0 0 -0.4 0 0 0.8 -0.4 0 -0.4 0 0 0.8 -0.4 0 0 0 0 0 0.2 0 0.6 0 0 0 0 -0.2 0 0.6 0 0 0" ctrl="-0.4 0 0 0.8 -0.4 0 -0.4 0 0 0.8 -0.4 0 0 0 0 0 0.2 0 0.6 0 0 0 0 -0.2 0 0.6 0 0 0"/>
  </keyframe>
</mujoco>
