<!--
  A benchmark object for `reproduce objects` (issue 36): a tall thin bottle. One cylinder, radius 1.8 cm,
  20 cm tall, standing. Body frame = its centre (10 cm above the table). Mass 0.25 kg; centre of mass at the
  frame origin (site object_centre). The BarrettHand's opposing fingers are 10 cm apart at the palm, so a 3.6 cm
  diameter is closed on by the finger tips rather than wrapped (docs/objects.md).
-->
<mujoco>
  <geom name="object_geom" type="cylinder" size="0.018 0.1" pos="0 0 0" mass="0.25" condim="3" friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.3 0.5 0.8 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
