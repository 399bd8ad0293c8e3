<!--
  A T made of two boxes, standing upside down (a stem rising from the middle of a bar lying on the table), for
  the non-convex objects of Stulp et al. 2011, Sec. V-E / Fig. 7. pi2grasp object fragment: same convention as
  cylinder.xml (the scene owns the body "object", its pose and the free joint; this file supplies geoms + site
  object_centre). Upside down because a T standing on its 3 x 3 cm stem topples at the first touch; lying on
  its 15 cm bar it stands, and the bar's ends protrude beside the stem as in the paper's objects.

  SIZE: bar 3 (x) x 15 (y) x 3 (z) cm on the table; stem 3 x 3 x 12 cm on its middle; 15 cm tall in all.
  Body frame = centre of the bounding box (bar z -0.075..-0.045, stem z -0.045..0.075); the centre of mass is
  2.7 cm below it (site object_centre).
  MASS: 0.30 kg (bar 0.167, stem 0.133: ~1000 kg/m^3).
  CONTACT: friction 0.4 (wood); condim 3; contype 8 / conaffinity 16 as cylinder.xml.
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.015 0.015 0.06" pos="0 0 0.015" mass="0.133" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.85 0.6 0.15 1"/>
  <geom name="object_bar" type="box" size="0.015 0.075 0.015" pos="0 0 -0.06" mass="0.167" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.85 0.6 0.15 1"/>
  <site name="object_centre" pos="0 0 -0.0267" size="0.005" rgba="1 1 0 1"/>
</mujoco>
