<!--
  A benchmark object for `reproduce objects` (issue 36): a can lying on its side. One cylinder, radius 3.3 cm,
  12 cm long, its axis along the object frame's y (across the robot's reach): the geom is turned 90 degrees
  about x by quat="0.7071068 0.7071068 0 0" (a quaternion needs no unit; euler would be read in RADIANS, the
  scene's angle="radian"). Body frame = the can's centre (3.3 cm above the table). Mass 0.25 kg; centre of mass
  at the frame origin (site object_centre).
-->
<mujoco>
  <geom name="object_geom" type="cylinder" size="0.033 0.06" pos="0 0 0" quat="0.7071068 0.7071068 0 0"
        mass="0.25" condim="3" friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.8 0.3 0.3 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
