<!--
  An everyday shape for `reproduce objects` (one of the five user objects of ../shared/reference/user-objects/, as a new user wrote them): a bottle. Body: cylinder r 3.5 cm, 14 cm tall; neck: cylinder r 1.5 cm, 6 cm tall on top.
  Outer height 20 cm. Body frame = centre of the bounding box (10 cm above the table); body z -0.10..0.04,
  neck z 0.04..0.10. Mass 0.30 kg at uniform density (body 0.278, neck 0.022); centre of mass 2.27 cm below
  the frame origin (site object_centre).
-->
<mujoco>
  <geom name="object_geom" type="cylinder" size="0.035 0.07" pos="0 0 -0.03" mass="0.278" condim="3"
        friction="0.3 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.6 0.3 1"/>
  <geom name="object_neck" type="cylinder" size="0.015 0.03" pos="0 0 0.07" mass="0.022" condim="3"
        friction="0.3 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.6 0.3 1"/>
  <site name="object_centre" pos="0 0 -0.0227" size="0.005" rgba="1 1 0 1"/>
</mujoco>
