<!--
  An H made of three boxes, standing upright in the world y-z plane (facing the robot), for the non-convex
  objects of Stulp et al. 2011, Sec. V-E / Fig. 7. pi2grasp object fragment: same convention as cylinder.xml
  (the scene owns the body "object", its pose and the free joint; this file supplies geoms + site object_centre).

  SIZE: two posts 3 x 3 x 16 cm at y = -6 / +6 cm (outer width 15 cm), a crossbar 3 x 3 cm between them at
  mid-height (inner gap 9 cm: the BarrettHand, 7 cm across its side-by-side fingers at spread 0, fits between
  the posts to wrap the crossbar). Bars 3 cm thick so the fingers (capsules r ~1 cm) can close around them.
  Body frame = centre of the bounding box = centre of mass (the H is symmetric); z up.
  MASS: 0.30 kg in total (0.117 per post, 0.066 for the crossbar: ~800 kg/m^3, hard wood).
  CONTACT: friction 0.4 (wood); condim 3; contype 8 / conaffinity 16 as cylinder.xml (the object stands on the
  invisible support plane, touches the arm and hand, not the table box). Boxes are fine for the object:
  the hand's fingers are capsules (2.2.2's box-box contacts are the fragile ones).
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.015 0.015 0.08" pos="0 -0.06 0" mass="0.117" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <geom name="object_post2" type="box" size="0.015 0.015 0.08" pos="0 0.06 0" mass="0.117" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <geom name="object_bar" type="box" size="0.015 0.045 0.015" pos="0 0 0" mass="0.066" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
