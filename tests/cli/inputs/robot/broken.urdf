<robot name="broken_arm">
  <link name="base">
  <joint name="j0" type="revolute">
</robot>
