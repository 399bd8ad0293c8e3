<!--
  An H made of three boxes ("objects made of several boxes", Stulp et al. 2011, Sec. V-E / Fig. 7), standing
  on one of its posts: the H turned by 90 deg in the world y-z plane (facing the robot), so that its
  crossbar rises vertically from the middle of the lower post and carries the upper post, like the T's stem
  (t-shape.xml) with a second bar on top. pi2grasp object fragment: same convention as cylinder.xml (the
  scene owns the body "object", its pose and the free joint; this file supplies geoms + site object_centre).

  WHY ON ITS SIDE: two upright H's (posts vertical, 7 x 6 cm bars, 22 and 24 cm tall) were tried; their
  planner grasps started at 0.04-0.30 success on 50 positions of the Fig. 7 distribution (the grasps on
  this one: 0.38-0.46). Upright, a post is wrapped 10 cm off the H's centre (why that fails was not measured
  further), and a horizontal crossbar can only be wrapped (fingers over and under it) 17 cm or more above
  the table, since the open fingers reach 15 cm from the palm centre in the palm plane and must clear it.

  SIZES, each chosen so that a BarrettHand can wrap a bar the way it wraps the 7 cm cylinder:
    - Crossbar 7 (x, along the usual approach) x 6 (y) x 13 (z) cm, from 6 to 19 cm above the table: the
      cylinder's diameter in depth and width, so the fingers, whose opposing flex axes are 10 cm apart, close
      around its back with the palm on its front (a power grasp). 13 cm free between the posts takes the
      palm plate (7.6 cm long) and F1/F2, one above the other 5 cm apart (7 cm with their capsules), with
      3 cm to spare (a 10 cm crossbar left the planner two grasps only).
    - Lower post 10 (x) x 22 (y) x 6 (z) cm on the table: 10 cm deep because a box of depth d pushed
      horizontally at height h slides instead of tipping while h < d / (2 mu) = 0.10 / 0.8 = 12.5 cm
      (mu = 0.4 object-table), which covers a push at the crossbar's middle (12.5 cm); it protrudes 1.5 cm
      in front of the crossbar, below the palm plate.
    - Upper post 7 (x) x 22 (y) x 6 (z) cm, from 19 to 25 cm: 6 cm between the fingers of a hand rolled by
      90 deg (closing over its top and under its bottom), like the cylinder's 7 cm; its ends protrude 8 cm
      beside the crossbar, as do the lower post's.
    Outer size 10 x 22 x 25 cm. Body frame = centre of the bounding box (12.5 cm above the table); the
    centre of mass is 1.35 cm below it (site object_centre).
  MASS: 0.30 kg in total, as the cylinder (lower post 0.1424, crossbar 0.0598, upper post 0.0997:
    ~108 kg/m^3, balsa wood), so the hand's 1.2 N m servos hold it through the lift as they hold the cylinder.
  CONTACT: friction 0.4 (wood); condim 3; contype 8 / conaffinity 16 as cylinder.xml (the object stands on the
    invisible support plane, touches the arm and hand, not the table box). Boxes are fine for the object:
    the hand's fingers are capsules and the support is a plane (2.2.2's box-box contacts are the fragile ones).
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.035 0.03 0.065" pos="0 0 0" mass="0.0598" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <geom name="object_post_low" type="box" size="0.05 0.11 0.03" pos="0 0 -0.095" mass="0.1424" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <geom name="object_post_high" type="box" size="0.035 0.11 0.03" pos="0 0 0.095" mass="0.0997" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <site name="object_centre" pos="0 0 -0.0135" size="0.005" rgba="1 1 0 1"/>
</mujoco>
