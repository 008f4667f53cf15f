<?xml version="1.0"?>
<robot name="tree">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="ja" type="continuous"><parent link="base"/><child link="a"/><axis xyz="0 1 0"/></joint>
  <joint name="jb" type="revolute"><parent link="base"/><child link="b"/><axis xyz="1 0 0"/>
    <limit lower="1" upper="-1" velocity="nan" effort="1"/></joint>
</robot>
