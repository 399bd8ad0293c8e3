<!--
  An H made of three boxes, standing upright in the world y-z plane (facing the robot), for the non-convex
  objects of Stulp et al. 2011, Sec. V-E / Fig. 7 ("objects made of several boxes"). pi2grasp object fragment:
  same convention as cylinder.xml (the scene owns the body "object", its pose and the free joint; this file
  supplies geoms + site object_centre).

  SIZES, each chosen so that a BarrettHand can wrap a bar the way it wraps the 7 cm cylinder:
    - Every bar is 7 cm deep (x, along the usual approach): the cylinder's diameter, so the fingers, whose
      opposing flex axes are 10 cm apart, close around the bar's back with the palm on its front (a power
      grasp), as on the cylinder. Depth also sets stability: a box of depth d pushed horizontally at height h
      slides instead of tipping while h < d / (2 mu) = 0.07 / 0.8 = 8.75 cm (mu = 0.4 object-table), the same
      limit that keeps the cylinder sliding (scene_cylinder.xml); the crossbar's centre is at 8 cm.
    - Posts 6 cm wide (y) x 16 cm tall (z), at y = -9 / +9 cm: 6 cm is the cylinder's width, and 16 cm its
      height, so a grasp of a post at the crossbar's height sits where the cylinder's does, wrist and lower
      finger clear of the table.
    - Crossbar 6 cm tall (z) across the 12 cm gap between the posts, its centre at mid-height (8 cm above the
      table): 6 cm between the fingers when the hand is rolled 90 deg (fingers closing over its top and under
      its bottom, the lower finger 5 - 1 = 4 cm above the table); the 12 cm gap takes the palm plate
      (7.6 cm across) and the side-by-side F1/F2 (7.1 cm across) with 2 cm to spare on each side, so a
      crossbar grasp survives the object being a centimetre off sideways.
    Outer size 7 x 24 x 16 cm. Body frame = centre of the bounding box = centre of mass (symmetric); z up.
  MASS: 0.30 kg in total, as the cylinder (posts 0.109 each, crossbar 0.082: ~160 kg/m^3, balsa wood), so the
    hand's 1.2 N m servos hold it through the lift as they hold the cylinder.
  CONTACT: friction 0.4 (wood); condim 3; contype 8 / conaffinity 16 as cylinder.xml (the object stands on the
    invisible support plane, touches the arm and hand, not the table box). Boxes are fine for the object:
    the hand's fingers are capsules and the support is a plane (2.2.2's box-box contacts are the fragile ones).
-->
<mujoco>
  <geom name="object_geom" type="box" size="0.035 0.03 0.12" pos="0 -0.10 0" mass="0.1161" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <geom name="object_post2" type="box" size="0.035 0.03 0.12" pos="0 0.10 0" mass="0.1161" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <geom name="object_bar" type="box" size="0.035 0.07 0.03" pos="0 0 0.05" mass="0.0677" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"
        rgba="0.2 0.45 0.85 1"/>
  <site name="object_centre" pos="0 0 0.0113" size="0.005" rgba="1 1 0 1"/>
</mujoco>
