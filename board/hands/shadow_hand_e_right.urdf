<?xml version="1.0"?>
<!--
  Shadow Dexterous Hand E, RIGHT hand: kinematics only, hand-written for graspwatch.

  Source of the numbers: sr_description in shadow-robot/sr_common (hand E xacros), as summarised in
  /work/shared/hand-kinematics.md:
    - wrist: forearm -> WRJ2 at (0, -0.010, 0.21301), axis y, -30..+10 deg -> WRJ1 at (0, 0, 0.034),
      axis x, -40..+28 deg -> palm;
    - finger bases (J4, abduction, +-20 deg): FF (0.033, 0, 0.095), MF (0.011, 0, 0.099),
      RF (-0.011, 0, 0.095);
    - little finger: LFJ5 at (-0.033, 0, 0.02071), frame pitched -0.9599 rad, 0..45 deg; LFJ4 at
      (0.05397275, 0, 0.03779463) on the metacarpal;
    - each finger: J4 -> J3 no offset (-15..90 deg) -> 0.045 -> J2 (0..90) -> 0.025 -> J1 (0..90)
      -> tip 0.026;
    - thumb: THJ5 at (0.034, -0.00858, 0.029), rpy (-pi/4, 0, -pi/2), +-60 deg -> THJ4 no offset
      (0..70) -> 0.038 -> THJ3 (+-12) -> THJ2 no offset (+-40) -> 0.032 -> THJ1 (-15..90)
      -> tip 0.0275.
    Axes not in the summary, taken from the same sr_description generation (the one with the
    thumb base rpy above): FFJ4/MFJ4 (0,-1,0), RFJ4/LFJ4 (0,1,0), all J3/J2/J1 (1,0,0); LFJ5 (1,0,0)
    in the pitched metacarpal frame (= (0.5736, 0, 0.8192) in the palm), and LFJ4's origin pitched
    back by +0.9599 so the little finger is straight at zero; THJ5 (0,0,-1), THJ4/THJ3 (0,1,0),
    THJ2/THJ1 (1,0,0).

  Collision (the hand's body, used to remove the hand's own points from the depth cloud and
  rendered by the test scene simulator, sim/hand_animator.cpp): NOT the original's meshes
  but the simulator's simple body model, sized to approximate the real hand: per link a cylinder
  of radius 9 mm along its bone (link origin -> child link origin, zero-length bones omitted;
  forearm and wrist included, the palm carries the bones to the finger bases), a 10 mm sphere at
  each *_tip link, and on the palm three r 15 mm cylinders (palm body) plus an r 35 mm wrist /
  forearm stub below it. graspwatch models a <cylinder> as a capsule of the same radius and
  length (round caps add the radius at both ends), so each cylinder is the capsule the
  simulator draws.

  Simplified: no meshes, visual, inertia or transmissions; no rh_ prefix on link names; the
  root link is "forearm"; fingertips are links of their own (ff_tip, mf_tip, rf_tip, lf_tip,
  th_tip) on fixed joints. J1 and J2 of FF/MF/RF/LF are INDEPENDENT revolute joints (no <mimic>):
  the hand's controllers couple them (J0 = J1 + J2) but its joint sensors report J1 and J2
  separately, and graspwatch only needs where the fingers are. Effort and velocity are not in the
  summary: written as 0 (graspwatch ignores them). Angles in radians (deg * pi / 180).
-->
<robot name="shadow_hand_e_right">
  <link name="forearm">
    <collision><!-- bone to wrist -->
      <origin xyz="0 -0.005 0.106505" rpy="0 0.04691170944 -1.570796327"/>
      <geometry><cylinder radius="0.009" length="0.2132446016"/></geometry>
    </collision>
  </link>
  <link name="wrist">
    <collision><!-- bone to palm -->
      <origin xyz="0 0 0.017" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.034"/></geometry>
    </collision>
  </link>
  <link name="palm">
    <collision><!-- palm body, little/ring side -->
      <origin xyz="-0.024 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.07"/></geometry>
    </collision>
    <collision><!-- palm body, middle -->
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.07"/></geometry>
    </collision>
    <collision><!-- palm body, first finger side -->
      <origin xyz="0.024 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.015" length="0.07"/></geometry>
    </collision>
    <collision><!-- wrist stub -->
      <origin xyz="0 0 -0.115" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.17"/></geometry>
    </collision>
    <collision><!-- bone to ffknuckle -->
      <origin xyz="0.0165 0 0.0475" rpy="0 0.3343285074 0"/>
      <geometry><cylinder radius="0.009" length="0.1005683847"/></geometry>
    </collision>
    <collision><!-- bone to mfknuckle -->
      <origin xyz="0.0055 0 0.0495" rpy="0 0.1106572212 0"/>
      <geometry><cylinder radius="0.009" length="0.09960923652"/></geometry>
    </collision>
    <collision><!-- bone to rfknuckle -->
      <origin xyz="-0.0055 0 0.0475" rpy="0 0.115276126 3.141592654"/>
      <geometry><cylinder radius="0.009" length="0.09563472173"/></geometry>
    </collision>
    <collision><!-- bone to lfmetacarpal -->
      <origin xyz="-0.0165 0 0.010355" rpy="0 1.010346925 3.141592654"/>
      <geometry><cylinder radius="0.009" length="0.03896028876"/></geometry>
    </collision>
    <collision><!-- bone to thbase -->
      <origin xyz="0.017 -0.00429 0.0145" rpy="0 0.8797987487 -0.247191967"/>
      <geometry><cylinder radius="0.009" length="0.0455040262"/></geometry>
    </collision>
  </link>
  <joint name="rh_WRJ2" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0 -0.010 0.21301"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.523599" upper="0.174533" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_WRJ1" type="revolute">
    <parent link="wrist"/>
    <child link="palm"/>
    <origin xyz="0 0 0.034"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.698132" upper="0.488692" effort="0" velocity="0"/>
  </joint>

  <!-- first finger -->
  <link name="ffknuckle"/>
  <link name="ffproximal">
    <collision><!-- bone to ffmiddle -->
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <link name="ffmiddle">
    <collision><!-- bone to ffdistal -->
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.025"/></geometry>
    </collision>
  </link>
  <link name="ffdistal">
    <collision><!-- bone to ff_tip -->
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <link name="ff_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rh_FFJ4" type="revolute">
    <parent link="palm"/>
    <child link="ffknuckle"/>
    <origin xyz="0.033 0 0.095"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349066" upper="0.349066" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_FFJ3" type="revolute">
    <parent link="ffknuckle"/>
    <child link="ffproximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_FFJ2" type="revolute">
    <parent link="ffproximal"/>
    <child link="ffmiddle"/>
    <origin xyz="0 0 0.045"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_FFJ1" type="revolute">
    <parent link="ffmiddle"/>
    <child link="ffdistal"/>
    <origin xyz="0 0 0.025"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_FFtip" type="fixed">
    <parent link="ffdistal"/>
    <child link="ff_tip"/>
    <origin xyz="0 0 0.026"/>
  </joint>

  <!-- middle finger -->
  <link name="mfknuckle"/>
  <link name="mfproximal">
    <collision><!-- bone to mfmiddle -->
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <link name="mfmiddle">
    <collision><!-- bone to mfdistal -->
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.025"/></geometry>
    </collision>
  </link>
  <link name="mfdistal">
    <collision><!-- bone to mf_tip -->
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <link name="mf_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rh_MFJ4" type="revolute">
    <parent link="palm"/>
    <child link="mfknuckle"/>
    <origin xyz="0.011 0 0.099"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.349066" upper="0.349066" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_MFJ3" type="revolute">
    <parent link="mfknuckle"/>
    <child link="mfproximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_MFJ2" type="revolute">
    <parent link="mfproximal"/>
    <child link="mfmiddle"/>
    <origin xyz="0 0 0.045"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_MFJ1" type="revolute">
    <parent link="mfmiddle"/>
    <child link="mfdistal"/>
    <origin xyz="0 0 0.025"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_MFtip" type="fixed">
    <parent link="mfdistal"/>
    <child link="mf_tip"/>
    <origin xyz="0 0 0.026"/>
  </joint>

  <!-- ring finger -->
  <link name="rfknuckle"/>
  <link name="rfproximal">
    <collision><!-- bone to rfmiddle -->
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <link name="rfmiddle">
    <collision><!-- bone to rfdistal -->
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.025"/></geometry>
    </collision>
  </link>
  <link name="rfdistal">
    <collision><!-- bone to rf_tip -->
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <link name="rf_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rh_RFJ4" type="revolute">
    <parent link="palm"/>
    <child link="rfknuckle"/>
    <origin xyz="-0.011 0 0.095"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349066" upper="0.349066" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_RFJ3" type="revolute">
    <parent link="rfknuckle"/>
    <child link="rfproximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_RFJ2" type="revolute">
    <parent link="rfproximal"/>
    <child link="rfmiddle"/>
    <origin xyz="0 0 0.045"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_RFJ1" type="revolute">
    <parent link="rfmiddle"/>
    <child link="rfdistal"/>
    <origin xyz="0 0 0.025"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_RFtip" type="fixed">
    <parent link="rfdistal"/>
    <child link="rf_tip"/>
    <origin xyz="0 0 0.026"/>
  </joint>

  <!-- little finger: metacarpal (LFJ5) then a standard finger -->
  <link name="lfmetacarpal">
    <collision><!-- bone to lfknuckle -->
      <origin xyz="0.026986375 0 0.018897315" rpy="0 0.9598999637 0"/>
      <geometry><cylinder radius="0.009" length="0.06588999772"/></geometry>
    </collision>
  </link>
  <joint name="rh_LFJ5" type="revolute">
    <parent link="palm"/>
    <child link="lfmetacarpal"/>
    <origin xyz="-0.033 0 0.02071" rpy="0 -0.9599 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="0.785398" effort="0" velocity="0"/>
  </joint>
  <link name="lfknuckle"/>
  <link name="lfproximal">
    <collision><!-- bone to lfmiddle -->
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.045"/></geometry>
    </collision>
  </link>
  <link name="lfmiddle">
    <collision><!-- bone to lfdistal -->
      <origin xyz="0 0 0.0125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.025"/></geometry>
    </collision>
  </link>
  <link name="lfdistal">
    <collision><!-- bone to lf_tip -->
      <origin xyz="0 0 0.013" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.026"/></geometry>
    </collision>
  </link>
  <link name="lf_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rh_LFJ4" type="revolute">
    <parent link="lfmetacarpal"/>
    <child link="lfknuckle"/>
    <origin xyz="0.05397275 0 0.03779463" rpy="0 0.9599 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.349066" upper="0.349066" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_LFJ3" type="revolute">
    <parent link="lfknuckle"/>
    <child link="lfproximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_LFJ2" type="revolute">
    <parent link="lfproximal"/>
    <child link="lfmiddle"/>
    <origin xyz="0 0 0.045"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_LFJ1" type="revolute">
    <parent link="lfmiddle"/>
    <child link="lfdistal"/>
    <origin xyz="0 0 0.025"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.000000" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_LFtip" type="fixed">
    <parent link="lfdistal"/>
    <child link="lf_tip"/>
    <origin xyz="0 0 0.026"/>
  </joint>

  <!-- thumb -->
  <link name="thbase"/>
  <link name="thproximal">
    <collision><!-- bone to thhub -->
      <origin xyz="0 0 0.019" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.038"/></geometry>
    </collision>
  </link>
  <link name="thhub"/>
  <link name="thmiddle">
    <collision><!-- bone to thdistal -->
      <origin xyz="0 0 0.016" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.032"/></geometry>
    </collision>
  </link>
  <link name="thdistal">
    <collision><!-- bone to th_tip -->
      <origin xyz="0 0 0.01375" rpy="0 0 0"/>
      <geometry><cylinder radius="0.009" length="0.0275"/></geometry>
    </collision>
  </link>
  <link name="th_tip">
    <collision><!-- fingertip sphere -->
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="rh_THJ5" type="revolute">
    <parent link="palm"/>
    <child link="thbase"/>
    <origin xyz="0.034 -0.00858 0.029" rpy="-0.785398163 0 -1.570796327"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-1.047198" upper="1.047198" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_THJ4" type="revolute">
    <parent link="thbase"/>
    <child link="thproximal"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.000000" upper="1.221730" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_THJ3" type="revolute">
    <parent link="thproximal"/>
    <child link="thhub"/>
    <origin xyz="0 0 0.038"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.209440" upper="0.209440" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_THJ2" type="revolute">
    <parent link="thhub"/>
    <child link="thmiddle"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.698132" upper="0.698132" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_THJ1" type="revolute">
    <parent link="thmiddle"/>
    <child link="thdistal"/>
    <origin xyz="0 0 0.032"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="1.570796" effort="0" velocity="0"/>
  </joint>
  <joint name="rh_THtip" type="fixed">
    <parent link="thdistal"/>
    <child link="th_tip"/>
    <origin xyz="0 0 0.0275"/>
  </joint>
</robot>
