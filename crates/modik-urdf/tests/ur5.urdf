<?xml version="1.0"?>
<!-- The UR5 written from its published standard DH parameters (Universal Robots:
     d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465,
     d6 = 0.0823 m, alpha1 = alpha4 = pi/2, alpha5 = -pi/2): joint i turns about z
     after the fixed part Tz(d) Tx(a) Rx(alpha) of link i - 1. No visuals or
     masses. crates/modik-urdf/tests/urdf.rs checks it against the DH product. -->
<robot name="ur5">
  <link name="base_link"/>
  <link name="link1"/>
  <joint name="joint1" type="revolute">
    <origin xyz="0.0 0 0.0" rpy="0.0 0 0"/>
    <parent link="base_link"/><child link="link1"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="link2"/>
  <joint name="joint2" type="revolute">
    <origin xyz="0.0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <parent link="link1"/><child link="link2"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="link3"/>
  <joint name="joint3" type="revolute">
    <origin xyz="-0.425 0 0.0" rpy="0.0 0 0"/>
    <parent link="link2"/><child link="link3"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="link4"/>
  <joint name="joint4" type="revolute">
    <origin xyz="-0.39225 0 0.0" rpy="0.0 0 0"/>
    <parent link="link3"/><child link="link4"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="link5"/>
  <joint name="joint5" type="revolute">
    <origin xyz="0.0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <parent link="link4"/><child link="link5"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="link6"/>
  <joint name="joint6" type="revolute">
    <origin xyz="0.0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <parent link="link5"/><child link="link6"/><axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="tool0"/>
  <joint name="tool" type="fixed">
    <origin xyz="0.0 0 0.0823" rpy="0.0 0 0"/>
    <parent link="link6"/><child link="tool0"/>
  </joint>
</robot>
