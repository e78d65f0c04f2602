<?xml version="1.0"?>
<!--
  Allegro Hand v4, RIGHT hand: kinematics only, hand-written for graspwatch.

  Source of the numbers: allegro_hand_description in simlabrobotics/allegro_hand_ros_v4
  (allegro_hand_description_right.xacro), as summarised in /work/shared/hand-kinematics.md:
    - each finger: joint 0 (axis z, +-0.47) -> 0.0164 -> joint 1 (axis y, -0.196..1.61) -> 0.054
      -> joint 2 (axis y, -0.174..1.709) -> 0.0384 -> joint 3 (axis y, -0.227..1.618) -> tip 0.0267
      (0.0387 joint-to-tip minus the 0.012 fingertip-sphere radius, as in the original);
    - finger bases on the palm: index (0, +0.0435, -0.001542) rolled -5 deg, middle (0, 0, 0.0007),
      ring (0, -0.0435, -0.001542) rolled +5 deg;
    - thumb: joint 12 at (-0.0182, 0.019333, -0.045987), 0.263..1.396 -> (-0.027, 0.005, 0.0399)
      -> joint 13 -> 0.0177 -> joint 14 -> 0.0514 -> joint 15 -> tip 0.0423 (0.0543 - 0.012).
    Taken from the same xacro because the summary does not list them: the thumb base orientation
    rpy (0, -95 deg, -90 deg), thumb axes (joint 12: -x, joint 13: z, joints 14/15: y) and the
    thumb limits of joints 13-15 (the xacro's limits with its 0.1 rad safety margin applied:
    13: -0.105..1.163, 14: -0.189..1.644, 15: -0.162..1.719). Effort 15, velocity 7 everywhere.

  Collision (the hand's body, used to remove the hand's own points from the depth cloud and
  rendered by the test scene simulator, sim/hand_animator.cpp): NOT the original's meshes
  but the simulator's simple body model, sized to approximate the real hand: per link a cylinder
  of radius 9.5 mm along its bone (link origin -> child link origin; the palm carries the bones
  to the finger bases), a 12 mm sphere at each *_tip link, and on the palm three r 17 mm
  cylinders (palm body, about 4 x 11 x 9.5 cm behind the finger bases) plus an r 28 mm wrist
  stub. graspwatch models a <cylinder> as a capsule of the same radius and length (round caps
  add the radius at both ends), so each cylinder is the capsule the simulator draws.

  Simplified: no meshes, visual or inertia; the root link is named "palm" (palm_link in the
  original). Joint names joint_0.0 ... joint_15.0 as in the original (index 0-3, middle 4-7,
  ring 8-11, thumb 12-15) so CAN position frames map onto them by index. Each fingertip is a
  link of its own, link_<3|7|11|15>.0_tip, on a fixed joint.
-->
<robot name="allegro_hand_v4_right">
  <link name="palm">
    <collision><!-- palm body, ring side -->
      <origin xyz="-0.012 -0.04 -0.0465" rpy="0 0 0"/>
      <geometry><cylinder radius="0.017" length="0.077"/></geometry>
    </collision>
    <collision><!-- palm body, middle -->
      <origin xyz="-0.012 0 -0.0465" rpy="0 0 0"/>
      <geometry><cylinder radius="0.017" length="0.077"/></geometry>
    </collision>
    <collision><!-- palm body, index side -->
      <origin xyz="-0.012 0.04 -0.0465" rpy="0 0 0"/>
      <geometry><cylinder radius="0.017" length="0.077"/></geometry>
    </collision>
    <collision><!-- wrist stub -->
      <origin xyz="-0.012 0 -0.135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.028" length="0.07"/></geometry>
    </collision>
    <collision><!-- bone to link_0.0 -->
      <origin xyz="0 0.02175 -0.000771" rpy="0 1.606229766 1.570796327"/>
      <geometry><cylinder radius="0.0095" length="0.04352732204"/></geometry>
    </collision>
    <collision><!-- bone to link_4.0 -->
      <origin xyz="0 0 0.00035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0007"/></geometry>
    </collision>
    <collision><!-- bone to link_8.0 -->
      <origin xyz="0 -0.02175 -0.000771" rpy="0 1.606229766 -1.570796327"/>
      <geometry><cylinder radius="0.0095" length="0.04352732204"/></geometry>
    </collision>
    <collision><!-- bone to link_12.0 -->
      <origin xyz="-0.0091 0.0096665 -0.0229935" rpy="0 2.617972329 2.326016885"/>
      <geometry><cylinder radius="0.0095" length="0.05310187434"/></geometry>
    </collision>
  </link>

  <!-- index finger: joints 0.0 .. 3.0 -->
  <link name="link_0.0">
    <collision><!-- bone to link_1.0 -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0164"/></geometry>
    </collision>
  </link>
  <link name="link_1.0">
    <collision><!-- bone to link_2.0 -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.054"/></geometry>
    </collision>
  </link>
  <link name="link_2.0">
    <collision><!-- bone to link_3.0 -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0384"/></geometry>
    </collision>
  </link>
  <link name="link_3.0">
    <collision><!-- bone to link_3.0_tip -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0267"/></geometry>
    </collision>
  </link>
  <link name="link_3.0_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_0.0" type="revolute">
    <parent link="palm"/>
    <child link="link_0.0"/>
    <origin xyz="0 0.0435 -0.001542" rpy="-0.0872664626 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_1.0" type="revolute">
    <parent link="link_0.0"/>
    <child link="link_1.0"/>
    <origin xyz="0 0 0.0164"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_2.0" type="revolute">
    <parent link="link_1.0"/>
    <child link="link_2.0"/>
    <origin xyz="0 0 0.054"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_3.0" type="revolute">
    <parent link="link_2.0"/>
    <child link="link_3.0"/>
    <origin xyz="0 0 0.0384"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_3.0_tip" type="fixed">
    <parent link="link_3.0"/>
    <child link="link_3.0_tip"/>
    <origin xyz="0 0 0.0267"/>
  </joint>

  <!-- middle finger: joints 4.0 .. 7.0 -->
  <link name="link_4.0">
    <collision><!-- bone to link_5.0 -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0164"/></geometry>
    </collision>
  </link>
  <link name="link_5.0">
    <collision><!-- bone to link_6.0 -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.054"/></geometry>
    </collision>
  </link>
  <link name="link_6.0">
    <collision><!-- bone to link_7.0 -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0384"/></geometry>
    </collision>
  </link>
  <link name="link_7.0">
    <collision><!-- bone to link_7.0_tip -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0267"/></geometry>
    </collision>
  </link>
  <link name="link_7.0_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_4.0" type="revolute">
    <parent link="palm"/>
    <child link="link_4.0"/>
    <origin xyz="0 0 0.0007"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_5.0" type="revolute">
    <parent link="link_4.0"/>
    <child link="link_5.0"/>
    <origin xyz="0 0 0.0164"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_6.0" type="revolute">
    <parent link="link_5.0"/>
    <child link="link_6.0"/>
    <origin xyz="0 0 0.054"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_7.0" type="revolute">
    <parent link="link_6.0"/>
    <child link="link_7.0"/>
    <origin xyz="0 0 0.0384"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_7.0_tip" type="fixed">
    <parent link="link_7.0"/>
    <child link="link_7.0_tip"/>
    <origin xyz="0 0 0.0267"/>
  </joint>

  <!-- ring finger: joints 8.0 .. 11.0 -->
  <link name="link_8.0">
    <collision><!-- bone to link_9.0 -->
      <origin xyz="0 0 0.0082" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0164"/></geometry>
    </collision>
  </link>
  <link name="link_9.0">
    <collision><!-- bone to link_10.0 -->
      <origin xyz="0 0 0.027" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.054"/></geometry>
    </collision>
  </link>
  <link name="link_10.0">
    <collision><!-- bone to link_11.0 -->
      <origin xyz="0 0 0.0192" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0384"/></geometry>
    </collision>
  </link>
  <link name="link_11.0">
    <collision><!-- bone to link_11.0_tip -->
      <origin xyz="0 0 0.01335" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0267"/></geometry>
    </collision>
  </link>
  <link name="link_11.0_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_8.0" type="revolute">
    <parent link="palm"/>
    <child link="link_8.0"/>
    <origin xyz="0 -0.0435 -0.001542" rpy="0.0872664626 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.47" upper="0.47" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_9.0" type="revolute">
    <parent link="link_8.0"/>
    <child link="link_9.0"/>
    <origin xyz="0 0 0.0164"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.196" upper="1.61" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_10.0" type="revolute">
    <parent link="link_9.0"/>
    <child link="link_10.0"/>
    <origin xyz="0 0 0.054"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.174" upper="1.709" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_11.0" type="revolute">
    <parent link="link_10.0"/>
    <child link="link_11.0"/>
    <origin xyz="0 0 0.0384"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.227" upper="1.618" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_11.0_tip" type="fixed">
    <parent link="link_11.0"/>
    <child link="link_11.0_tip"/>
    <origin xyz="0 0 0.0267"/>
  </joint>

  <!-- thumb: joints 12.0 .. 15.0 -->
  <link name="link_12.0">
    <collision><!-- bone to link_13.0 -->
      <origin xyz="-0.0135 0.0025 0.01995" rpy="0 0.6027604889 2.958481836"/>
      <geometry><cylinder radius="0.0095" length="0.04843562738"/></geometry>
    </collision>
  </link>
  <link name="link_13.0">
    <collision><!-- bone to link_14.0 -->
      <origin xyz="0 0 0.00885" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0177"/></geometry>
    </collision>
  </link>
  <link name="link_14.0">
    <collision><!-- bone to link_15.0 -->
      <origin xyz="0 0 0.0257" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0514"/></geometry>
    </collision>
  </link>
  <link name="link_15.0">
    <collision><!-- bone to link_15.0_tip -->
      <origin xyz="0 0 0.02115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0095" length="0.0423"/></geometry>
    </collision>
  </link>
  <link name="link_15.0_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>
  <joint name="joint_12.0" type="revolute">
    <parent link="palm"/>
    <child link="link_12.0"/>
    <origin xyz="-0.0182 0.019333 -0.045987" rpy="0 -1.6580627894 -1.5707963268"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.263" upper="1.396" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_13.0" type="revolute">
    <parent link="link_12.0"/>
    <child link="link_13.0"/>
    <origin xyz="-0.027 0.005 0.0399"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.105" upper="1.163" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_14.0" type="revolute">
    <parent link="link_13.0"/>
    <child link="link_14.0"/>
    <origin xyz="0 0 0.0177"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.189" upper="1.644" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_15.0" type="revolute">
    <parent link="link_14.0"/>
    <child link="link_15.0"/>
    <origin xyz="0 0 0.0514"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.162" upper="1.719" effort="15" velocity="7"/>
  </joint>
  <joint name="joint_15.0_tip" type="fixed">
    <parent link="link_15.0"/>
    <child link="link_15.0_tip"/>
    <origin xyz="0 0 0.0423"/>
  </joint>
</robot>
