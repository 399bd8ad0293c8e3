<!--
  An everyday shape for `reproduce objects` (one of the five user objects of ../shared/reference/user-objects/, as a new user wrote them): a flat wide box 12 (y, facing the robot) x 5 (x, along the usual approach) x 14 (z) cm,
  standing on its 12 x 5 face. 0.30 kg. Body frame = box centre (7 cm above the table).
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.025 0.06 0.07" pos="0 0 0" mass="0.3" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.6 0.4 0.8 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
