<!--
  An everyday shape for `reproduce objects` (one of the five user objects of ../shared/reference/user-objects/, as a new user wrote them): an upright box 6 (x) x 6 (y) x 16 (z) cm, 0.30 kg. Same convention as models/objects/*.xml:
  the scene owns body "object" and its free joint; this file supplies geoms + site object_centre.
  Body frame = box centre (8 cm above the table when resting).
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.03 0.03 0.08" pos="0 0 0" mass="0.3" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.3 0.7 0.3 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
