<!--
  A benchmark object for `reproduce objects` (issue 36): a banana lying on the table, a gentle arc of three
  capsules of radius 1.8 cm in the table plane. The middle capsule runs along y from -3 to +3 cm; each end
  capsule continues 6.5 cm from the middle one's end, turned 30 degrees toward the robot (-x), so the ends lie
  at x -3.25 cm, y +-8.63 cm and the tips 20.4 cm apart. Given by fromto (no angles to get wrong). Body frame =
  the middle capsule's centre (1.8 cm above the table). Mass 0.24 kg, 0.08 kg per capsule; centre of mass at
  x -1.083 cm (the mass-weighted capsule centres, as MuJoCo compiles it; site object_centre).
-->
<mujoco>
  <geom name="object_geom" type="capsule" size="0.018" fromto="0 -0.03 0 0 0.03 0" mass="0.08" condim="3" friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.95 0.85 0.25 1"/>
  <geom name="object_end_left" type="capsule" size="0.018" fromto="0 0.03 0 -0.0325 0.08629 0" mass="0.08"
        condim="3" friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16" rgba="0.95 0.85 0.25 1"/>
  <geom name="object_end_right" type="capsule" size="0.018" fromto="0 -0.03 0 -0.0325 -0.08629 0" mass="0.08"
        condim="3" friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16" rgba="0.95 0.85 0.25 1"/>
  <site name="object_centre" pos="-0.01083 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
