<?xml version="1.0"?>
<!--
  KUKA LWR 4 (7 DOF) with one pushing finger at its flange, for the oms robot layer (docs/robot.md).

  Written from the arm's published geometry, not copied from any other description:
    d1 = 0.31 m (base to the shoulder, joints 1/2), d3 = 0.40 m (shoulder to elbow, joints 3/4),
    d5 = 0.39 m (elbow to wrist, joints 5/6), flange 0.078 m after the wrist (joint 7 at the wrist).
    Joint axes at q = 0 (arm straight up along the base z): 1, 3, 5, 7 about z; 2, 4, 6 about y.
    Limits: ±170° on joints 1, 3, 5, 7 and ±120° on joints 2, 4, 6; velocity 1.9 rad/s.
  Frames: lwr_base_link is the arm base B (z along the first joint axis); the mount X_WB lives in code
  (oms::robot::kRosieRightArmMount), so this file stays a plain arm description.

  The finger (after one finger of the DLR/HIT hand, sec. A.2.3.1): its base sits 0.06 m out along the flange
  z (the palm), then
    finger_abduction  about x, at the finger base
    finger_proximal   about y, at the finger base        proximal phalanx 67.8 mm along z
    finger_distal_1   about y                            middle phalanx 30 mm
    finger_distal_2   about y, coupled 1:1 to distal_1  distal phalanx 29.5 mm
    finger_tip        fixed, 13.5 mm further: the tool point T (centre of the round fingertip)
  The coupling distal_2 = distal_1 is not expressible in URDF; oms::robot::FingerKinematics applies it with a
  coupling matrix. Inertias are nominal (only kinematics is used).
-->
<robot name="kuka_lwr4_finger">
  <link name="lwr_base_link"/>
  <link name="lwr_link_1">
    <inertial><origin xyz="0 0 0.2"/><mass value="2.7"/><inertia ixx="0.02" iyy="0.02" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_link_2">
    <inertial><origin xyz="0 0 0.1"/><mass value="2.7"/><inertia ixx="0.02" iyy="0.02" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_link_3">
    <inertial><origin xyz="0 0 0.3"/><mass value="2.7"/><inertia ixx="0.02" iyy="0.02" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_link_4">
    <inertial><origin xyz="0 0 0.1"/><mass value="2.7"/><inertia ixx="0.02" iyy="0.02" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_link_5">
    <inertial><origin xyz="0 0 0.29"/><mass value="1.7"/><inertia ixx="0.01" iyy="0.01" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_link_6">
    <inertial><origin xyz="0 0 0.0"/><mass value="1.6"/><inertia ixx="0.005" iyy="0.005" izz="0.003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_link_7">
    <inertial><origin xyz="0 0 0.05"/><mass value="0.3"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lwr_flange"/>

  <joint name="lwr_joint_1" type="revolute">
    <parent link="lwr_base_link"/><child link="lwr_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="176" velocity="1.9"/>
  </joint>
  <joint name="lwr_joint_2" type="revolute">
    <parent link="lwr_link_1"/><child link="lwr_link_2"/>
    <origin xyz="0 0 0.31" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="176" velocity="1.9"/>
  </joint>
  <joint name="lwr_joint_3" type="revolute">
    <parent link="lwr_link_2"/><child link="lwr_link_3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="100" velocity="1.9"/>
  </joint>
  <joint name="lwr_joint_4" type="revolute">
    <parent link="lwr_link_3"/><child link="lwr_link_4"/>
    <origin xyz="0 0 0.40" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="100" velocity="1.9"/>
  </joint>
  <joint name="lwr_joint_5" type="revolute">
    <parent link="lwr_link_4"/><child link="lwr_link_5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="100" velocity="1.9"/>
  </joint>
  <joint name="lwr_joint_6" type="revolute">
    <parent link="lwr_link_5"/><child link="lwr_link_6"/>
    <origin xyz="0 0 0.39" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="30" velocity="1.9"/>
  </joint>
  <joint name="lwr_joint_7" type="revolute">
    <parent link="lwr_link_6"/><child link="lwr_link_7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9670597" upper="2.9670597" effort="30" velocity="1.9"/>
  </joint>
  <joint name="lwr_flange_joint" type="fixed">
    <parent link="lwr_link_7"/><child link="lwr_flange"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
  </joint>

  <link name="finger_base">
    <inertial><origin xyz="0 0 -0.03"/><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="finger_abduction_link"/>
  <link name="finger_proximal_link">
    <inertial><origin xyz="0 0 0.034"/><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="finger_middle_link">
    <inertial><origin xyz="0 0 0.015"/><mass value="0.03"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="finger_distal_link">
    <inertial><origin xyz="0 0 0.015"/><mass value="0.03"/><inertia ixx="1e-6" iyy="1e-6" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="finger_tip"/>

  <joint name="finger_mount" type="fixed">
    <parent link="lwr_flange"/><child link="finger_base"/>
    <origin xyz="0 0 0.06" rpy="0 0 0"/>
  </joint>
  <joint name="finger_abduction" type="revolute">
    <parent link="finger_base"/><child link="finger_abduction_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2617994" upper="0.2617994" effort="2" velocity="3"/>
  </joint>
  <joint name="finger_proximal" type="revolute">
    <parent link="finger_abduction_link"/><child link="finger_proximal_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963" effort="2" velocity="3"/>
  </joint>
  <joint name="finger_distal_1" type="revolute">
    <parent link="finger_proximal_link"/><child link="finger_middle_link"/>
    <origin xyz="0 0 0.0678" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963" effort="2" velocity="3"/>
  </joint>
  <joint name="finger_distal_2" type="revolute">
    <parent link="finger_middle_link"/><child link="finger_distal_link"/>
    <origin xyz="0 0 0.030" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1.5707963" effort="2" velocity="3"/>
  </joint>
  <joint name="finger_tip_joint" type="fixed">
    <parent link="finger_distal_link"/><child link="finger_tip"/>
    <origin xyz="0 0 0.0430" rpy="0 0 0"/>
  </joint>
</robot>
