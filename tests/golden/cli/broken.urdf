<robot name="broken">
  <link name="base"><visual><geometry><mesh filename="meshes/missing.stl"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="nowhere"/></joint>
</robot>
