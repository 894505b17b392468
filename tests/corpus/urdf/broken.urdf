<!-- defect: not a valid URDF (truncated XML) -->
<robot name="broken">
  <link name="base"
