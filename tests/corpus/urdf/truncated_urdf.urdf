<!-- expect: truncated_urdf.urdf:4:1 | unexpected end of file -->
<robot name="t">
  <link name="base"/>
