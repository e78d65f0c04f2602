<?xml version="1.0"?>
<!--
  Robotiq 3-Finger Adaptive Gripper: kinematics only, hand-written for graspwatch (issue #16).
  Three fingers of three phalanges: finger_1 and finger_2 side by side on one edge of the palm,
  finger_middle (the "thumb") opposite them.

  Source of the numbers: the URDF of a-price/robotiq_3finger_description
  (urdf/robotiq_3finger_description.urdf, generated from its xacro):
    - frame: palm origin at the mounting face, z the approach axis; the palm surface is 0.092075
      in front of it (link palm_surface, the palm key link);
    - knuckles (finger bases) on the palm: finger_middle (source "finger A") at
      (0.0222504, 0, 0.06111875); finger_1 / finger_2 (source B / C) at
      (-0.0223012, +-0.0365125, 0.06111875), turned by pi about z so they face finger_middle;
      finger_1 / finger_2 have the scissor joint (source "knuckle", axis -x / +x of the finger
      base, -0.279..0.175 rad = -16..+10 deg; positive turns the two fingers towards each other);
      finger_middle's base is fixed;
    - every finger: base -> joint_1 at (0.02225, 0, 0.0215138) pitched 35 deg outwards
      (rpy 0 0.6108652 0), axis -y, 0..1.2217 rad (0..70 deg) -> 0.05715 (proximal phalanx) ->
      joint_2, axis -y, 0..1.5708 (the source's soft limits; its hard limits are +-1) -> 0.0381
      (medial phalanx) -> joint_3 pitched 25 deg inwards (rpy 0 -0.4363323 0), axis -y,
      -0.4363..1.2741 (soft limits; -0.4363 = distal in line with the medial phalanx);
    - effort 300, velocity 10 as in the source (graspwatch does not use them).
    NOT in the source (it gives the distal phalanx and the palm as meshes only), so assumed here:
    the fingertip (contact) point 0.030 along the distal phalanx from joint_3, the phalanx
    thickness (capsules of radius 11 mm, a 12 mm fingertip sphere) and the palm housing (two
    r 35 mm capsules across the palm, about 11 x 13 x 7 cm, ending at the palm surface).
    Fully open (joint_1 = 0) the fingertips are about 0.21 m apart, wider than the 155 mm
    largest grasp of Robotiq's spec sheet: the real fingers are driven by an underactuated
    linkage (one motor per finger) that this kinematic model leaves out (three independent
    joints per finger); the simulator opens the fingers to joint_1 = 0.2 (tips ~16 cm apart).

  Collision (the hand's body, used to remove the hand's own points from the depth cloud and
  rendered by the test scene simulator, sim/hand_animator.cpp): per link a cylinder along its
  bone (link origin -> child link origin; the palm carries the bones to the finger bases, not
  the one to palm_surface, which would stick out of the palm), a sphere at each *_tip link, the
  palm housing on the palm. graspwatch models a <cylinder> as a capsule of the same radius and length (round caps
  add the radius at both ends), so each cylinder is the capsule the simulator draws.

  Joint names as the gripper's ROS drivers use them (ros-industrial/robotiq: palm_finger_1_joint,
  finger_1_joint_1..3, palm_finger_2_joint, finger_2_joint_1..3, finger_middle_joint_1..3);
  fingertips are links of their own (finger_middle_tip, finger_1_tip, finger_2_tip) on fixed
  joints. Actuated order (document order): palm_finger_1_joint, finger_1_joint_1..3,
  palm_finger_2_joint, finger_2_joint_1..3, finger_middle_joint_1..3 (11 joints).
-->
<robot name="robotiq_3f_gripper">
  <link name="palm">
    <collision><!-- palm housing, finger_middle side -->
      <origin xyz="0.02 0 0.057" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.035" length="0.06"/></geometry>
    </collision>
    <collision><!-- palm housing, finger_1/2 side -->
      <origin xyz="-0.02 0 0.057" rpy="1.570796327 0 0"/>
      <geometry><cylinder radius="0.035" length="0.06"/></geometry>
    </collision>
    <collision><!-- bone to finger_1_link_0 -->
      <origin xyz="-0.0111506 0.01825625 0.030559375" rpy="0 0.610740131 2.119106515"/>
      <geometry><cylinder radius="0.011" length="0.07460568195"/></geometry>
    </collision>
    <collision><!-- bone to finger_2_link_0 -->
      <origin xyz="-0.0111506 -0.01825625 0.030559375" rpy="0 0.610740131 -2.119106515"/>
      <geometry><cylinder radius="0.011" length="0.07460568195"/></geometry>
    </collision>
    <collision><!-- bone to finger_middle_link_0 -->
      <origin xyz="0.0111252 0 0.030559375" rpy="0 0.3491380036 0"/>
      <geometry><cylinder radius="0.011" length="0.06504292353"/></geometry>
    </collision>
  </link>
  <link name="palm_surface"/>
  <joint name="palm_surface_joint" type="fixed">
    <parent link="palm"/>
    <child link="palm_surface"/>
    <origin xyz="0 0 0.092075"/>
  </joint>

  <!-- finger_1 -->
  <link name="finger_1_link_0">
    <collision><!-- bone to link_1 -->
      <origin xyz="0.011125 0 0.0107569" rpy="0 0.8022186993 0"/>
      <geometry><cylinder radius="0.011" length="0.03095006"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_1">
    <collision><!-- proximal phalanx -->
      <origin xyz="0 0 0.028575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.05715"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_2">
    <collision><!-- medial phalanx -->
      <origin xyz="0 0 0.01905" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.0381"/></geometry>
    </collision>
  </link>
  <link name="finger_1_link_3">
    <collision><!-- distal phalanx -->
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="finger_1_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="palm_finger_1_joint" type="revolute">
    <parent link="palm"/>
    <child link="finger_1_link_0"/>
    <origin xyz="-0.0223012 0.0365125 0.06111875" rpy="0 0 3.1415926536"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-0.2792527" upper="0.1745329" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_1_joint_1" type="revolute">
    <parent link="finger_1_link_0"/>
    <child link="finger_1_link_1"/>
    <origin xyz="0.02225 0 0.0215138" rpy="0 0.6108652 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.2217305" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_1_joint_2" type="revolute">
    <parent link="finger_1_link_1"/>
    <child link="finger_1_link_2"/>
    <origin xyz="0 0 0.05715"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.5707963" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_1_joint_3" type="revolute">
    <parent link="finger_1_link_2"/>
    <child link="finger_1_link_3"/>
    <origin xyz="0 0 0.0381" rpy="0 -0.4363323 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4363323" upper="1.2740904" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_1_tip_joint" type="fixed">
    <parent link="finger_1_link_3"/>
    <child link="finger_1_tip"/>
    <origin xyz="0 0 0.03"/>
  </joint>

  <!-- finger_2 -->
  <link name="finger_2_link_0">
    <collision><!-- bone to link_1 -->
      <origin xyz="0.011125 0 0.0107569" rpy="0 0.8022186993 0"/>
      <geometry><cylinder radius="0.011" length="0.03095006"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_1">
    <collision><!-- proximal phalanx -->
      <origin xyz="0 0 0.028575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.05715"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_2">
    <collision><!-- medial phalanx -->
      <origin xyz="0 0 0.01905" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.0381"/></geometry>
    </collision>
  </link>
  <link name="finger_2_link_3">
    <collision><!-- distal phalanx -->
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="finger_2_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="palm_finger_2_joint" type="revolute">
    <parent link="palm"/>
    <child link="finger_2_link_0"/>
    <origin xyz="-0.0223012 -0.0365125 0.06111875" rpy="0 0 3.1415926536"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.2792527" upper="0.1745329" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_2_joint_1" type="revolute">
    <parent link="finger_2_link_0"/>
    <child link="finger_2_link_1"/>
    <origin xyz="0.02225 0 0.0215138" rpy="0 0.6108652 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.2217305" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_2_joint_2" type="revolute">
    <parent link="finger_2_link_1"/>
    <child link="finger_2_link_2"/>
    <origin xyz="0 0 0.05715"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.5707963" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_2_joint_3" type="revolute">
    <parent link="finger_2_link_2"/>
    <child link="finger_2_link_3"/>
    <origin xyz="0 0 0.0381" rpy="0 -0.4363323 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4363323" upper="1.2740904" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_2_tip_joint" type="fixed">
    <parent link="finger_2_link_3"/>
    <child link="finger_2_tip"/>
    <origin xyz="0 0 0.03"/>
  </joint>

  <!-- finger_middle -->
  <link name="finger_middle_link_0">
    <collision><!-- bone to link_1 -->
      <origin xyz="0.011125 0 0.0107569" rpy="0 0.8022186993 0"/>
      <geometry><cylinder radius="0.011" length="0.03095006"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_1">
    <collision><!-- proximal phalanx -->
      <origin xyz="0 0 0.028575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.05715"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_2">
    <collision><!-- medial phalanx -->
      <origin xyz="0 0 0.01905" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.0381"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_link_3">
    <collision><!-- distal phalanx -->
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.011" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="finger_middle_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="palm_finger_middle_joint" type="fixed">
    <parent link="palm"/>
    <child link="finger_middle_link_0"/>
    <origin xyz="0.0222504 0 0.06111875" rpy="0 0 0"/>
  </joint>
  <joint name="finger_middle_joint_1" type="revolute">
    <parent link="finger_middle_link_0"/>
    <child link="finger_middle_link_1"/>
    <origin xyz="0.02225 0 0.0215138" rpy="0 0.6108652 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.2217305" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_middle_joint_2" type="revolute">
    <parent link="finger_middle_link_1"/>
    <child link="finger_middle_link_2"/>
    <origin xyz="0 0 0.05715"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="1.5707963" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_middle_joint_3" type="revolute">
    <parent link="finger_middle_link_2"/>
    <child link="finger_middle_link_3"/>
    <origin xyz="0 0 0.0381" rpy="0 -0.4363323 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.4363323" upper="1.2740904" effort="300" velocity="10"/>
  </joint>
  <joint name="finger_middle_tip_joint" type="fixed">
    <parent link="finger_middle_link_3"/>
    <child link="finger_middle_tip"/>
    <origin xyz="0 0 0.03"/>
  </joint>
</robot>
