<!--
  A T made of two boxes, standing upside down (a stem rising from the middle of a bar lying on the table), for
  the non-convex objects of Stulp et al. 2011, Sec. V-E / Fig. 7 ("objects made of several boxes").
  pi2grasp object fragment: same convention as cylinder.xml (the scene owns the body "object", its pose and
  the free joint; this file supplies geoms + site object_centre). Upside down because a T on its stem's end
  (7 x 6 cm) with its bar on top has its centre of mass high over a small footprint; lying on its bar it
  stands, and the bar's ends protrude beside the stem as in the paper's objects.

  SIZES, each chosen so that a BarrettHand can wrap the stem as it wraps the 7 cm cylinder:
    - Stem 7 (x, along the usual approach) x 6 (y) x 15 (z) cm: the cylinder's diameter in depth and width,
      so the fingers, whose opposing flex axes are 10 cm apart, close around its back with the palm on its
      front (a power grasp). It rises from 5 to 20 cm above the table: a grasp at its middle (12.5 cm) keeps
      the palm plate (3.8 cm half-length) clear of the bar and the lower finger 6 cm above the table.
    - Bar 10 (x) x 22 (y) x 5 (z) cm on the table: 10 cm deep because a box of depth d pushed horizontally at
      height h slides instead of tipping while h < d / (2 mu) = 0.10 / 0.8 = 12.5 cm (mu = 0.4 object-table),
      which covers a push at the stem's middle; it protrudes only 1.5 cm in front of the stem, below the palm.
      Its ends stick out 8 cm beside the stem (the T's arms), 5 cm tall, far enough that the fingers wrapping
      the stem pass above them.
    Outer size 10 x 22 x 20 cm. Body frame = centre of the bounding box (bar z -0.10..-0.05, stem z
    -0.05..0.10); the centre of mass is 3.86 cm below it (site object_centre), 6.1 cm above the table.
  MASS: 0.30 kg, as the cylinder (bar 0.191, stem 0.109: ~173 kg/m^3, balsa wood), so the hand's 1.2 N m
    servos hold it through the lift as they hold the cylinder.
  CONTACT: friction 0.4 (wood); condim 3; contype 8 / conaffinity 16 as cylinder.xml.
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.035 0.03 0.075" pos="0 0 0.025" mass="0.1092" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.85 0.6 0.15 1"/>
  <geom name="object_bar" type="box" size="0.05 0.11 0.025" pos="0 0 -0.075" mass="0.1908" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.85 0.6 0.15 1"/>
  <site name="object_centre" pos="0 0 -0.0386" size="0.005" rgba="1 1 0 1"/>
</mujoco>
