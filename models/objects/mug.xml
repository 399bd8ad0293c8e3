<!--
  An everyday shape for `reproduce objects` (one of the five user objects of ../shared/reference/user-objects/, as a new user wrote them): a mug. Cylinder r 4 cm, 10 cm tall, with a solid box handle on its +y side
  (1 cm along x, 3 cm out along y, 7 cm tall, centred at mid-height). Body frame = cylinder centre
  (5 cm above the table). Mass 0.30 kg (cup 0.28, handle 0.02); centre of mass 3.7 mm toward the handle.
-->
<mujoco>
  <geom name="object_geom" type="cylinder" size="0.04 0.05" pos="0 0 0" mass="0.28" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.9 0.9 0.85 1"/>
  <geom name="object_handle" type="box" size="0.005 0.015 0.035" pos="0 0.055 0" mass="0.02" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.9 0.9 0.85 1"/>
  <site name="object_centre" pos="0 0.0037 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
