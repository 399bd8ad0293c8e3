<!--
  pi2grasp scene: Barrett WAM 7-DOF + BarrettHand BH8-280 power-grasping a cylinder standing on a table
  (Stulp et al., "Learning to Grasp under Uncertainty", ICRA 2011, Sec. V-A). MuJoCo 2.2.2.

  FILES: wam7.xml (arm body tree; includes bhand_body.xml at its J7 body), bhand.xml (hand defaults, couplings,
  actuators; top level), objects/cylinder.xml (object geom + site, inside the object body defined here).
  Include paths are relative to THIS file's directory (2.2.2 resolves every include, nested ones too, against
  the main model's directory), so the scene loads from any working directory.

  WORLD FRAME: origin on the floor at the centre of the WAM base, z up, +x = towards the table (the arm's
  "forward" at q1 = 0), +y to the left seen from the robot.
    wam_base       at the world origin, identity orientation: the WAM stands on the floor; its DH base frame
                   (shoulder centre, intersection of J1/J2) is at (0, 0, 0.346).
    table          top surface z = 0.70, spanning x 0.40 .. 1.10, y -0.60 .. 0.60.
    object         cylinder r 0.035, h 0.16, 0.30 kg; nominal centre (0.70, 0, 0.78) = site object_nominal.
  The grasp: palm approaching horizontally along +x, palm frame bh_palm with z = +x (approach), x = -z_world
  (F1 is the upper and F2 the lower of the two side-by-side fingers), y = +y_world (F3 on the +y side).
  The whole 0.3 m x 0.3 m square of object positions around the nominal one is reachable in that orientation
  at 10 cm pre-grasp distance; at the grasp itself the far (+0.15 m in x) row is at the edge of the workspace.

  COLLISION BITS (contype / conaffinity):
    1  static world: floor, table box            contype 1,  conaffinity 0
    2  arm links                                 contype 2,  conaffinity 9  (world + object)
    4  hand                                      contype 4,  conaffinity 9  (world + object)
    8  object                                    contype 8,  conaffinity 16 (support plane; arm/hand via theirs)
    16 table support plane (objects only)        contype 16, conaffinity 0
    robot base: contype 0, conaffinity 8 (object only).
  EXCLUDED PAIRS (<contact> below): the world body (floor, table top) with wam_link1-3, the shoulder housings
  and the upper arm. Link 1 only turns about the vertical axis at the base (its housing ends 0.16 m above the
  floor), link 2 is the 7 cm housing at the shoulder (0.346 m, 0.4 m behind the table edge), and the upper
  arm would have to lean > 45 deg forward from vertical to reach the table's front edge (the task's postures
  keep it within ~10 deg, J2 ~ 0.17): none of them can touch the floor or the table in this task, but the
  table box's 0.7 m bounding sphere sent each of them to the narrow phase every step. Measured (issue 17,
  instructions of 4 full roll-outs under callgrind): 1.5 % fewer (excluding the forearm link 4 as well: 2.7 %,
  but the forearm reaches the wrist, close to the table); verdicts bit-identical (tests/verdicts.rs: 400
  roll-outs, no error changed). The table box against all arm links and the hand costs 8 % of a roll-out
  (the same measurement with it not colliding at all), mostly for the hand, which can touch the table.
  An object resting on a box is a single MPR contact in 2.2.2 and keeps rocking (measured: 0.13 rad/s residual,
  0.7 mm sink after 5 s); on a plane it gets 3 contacts and comes to rest (0.14 mm sink, no motion). Hence the
  invisible plane table_support at the table-top height carries the object, while the box table_top is what
  the arm and hand hit. (The plane is infinite: an object pushed past the table edge would not fall.)

  SOLVER: elliptic cones, impratio 10 (grasp slip 0.38 mm vs 4.9 mm at impratio 1, barrett.md).
  TIMESTEP / INTEGRATOR: measured with `mujoco-testspeed scene_cylinder.xml 20000 1 0 0` (one thread; it starts
  from qpos0 = arm straight up, unactuated, so the arm falls onto the table; 2 cores shared with a cargo build,
  so two load levels are given: load ~2.6 / load ~4-6):
      Euler    dt 0.002: 30.0-31.8k / 20.4-23.4k steps/s    Euler    dt 0.001: 29.8-30.5k / 21.1-23.2k steps/s
      implicit dt 0.002: 14.3-15.6k / 11.3-12.0k steps/s    implicit dt 0.001: 14.7-15.0k / 11.4-11.8k steps/s
  A scripted approach-close-lift grasp (PD + gravity compensation outside, 7 contacts) with mj_step1 / PD /
  mj_step2 ran 34k steps/s (CPU time) with Euler at 0.002; results at 0.001 (Euler or implicit) and 0.002
  agree (object drawn 5.5 mm into the palm by the closing fingers, slip in the hand 0.28-0.34 mm), and 0.004 still works
  (slip 0.63 mm). Euler at 0.003 s is used: joint damping is integrated implicitly even with Euler; the arm
  PD (explicit, [LB] gains) and the hand servos stay inside the explicit stability limit at this step. With
  the smooth palm (friction 0.3) contact solving dominates a roll-out, so the step sets the speed: the initial
  policy's outcomes on 120 sampled object positions (alpha 0/45/90, 5 x 0.5 cm) were identical at 0.002 and
  0.003 s (success 0.62/0.70/0.78), at 0.004 s three of them changed; 0.003 s runs a roll-out ~1.4x faster.
  SIZE: worst case ~75 contacts (cylinder on plane 3, six finger capsules + three palm geoms on the object,
  fingers/palm on the table box incl. box-box up to 8 per pair, arm links on the table and object), each up to
  4 rows (condim 4, elliptic) plus 4 equalities and joint limits: nconmax 150, njmax 800.
-->
<mujoco model="pi2grasp_scene_cylinder">
  <compiler autolimits="true" angle="radian"/>
  <option timestep="0.003" integrator="Euler" cone="elliptic" impratio="10"/>
  <size nconmax="150" njmax="800"/>

  <visual>
    <global offwidth="1280" offheight="960" azimuth="150" elevation="-20"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <quality shadowsize="4096"/>
  </visual>

  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" rgb1="0.55 0.57 0.6" rgb2="0.45 0.47 0.5"
             width="512" height="512" mark="edge" markrgb="0.35 0.35 0.38"/>
    <material name="floor_mat" texture="floor_grid" texrepeat="6 6" reflectance="0.05"/>
    <material name="table_mat" rgba="0.62 0.45 0.3 1"/>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.8 0.85 0.9" rgb2="0.35 0.4 0.45"
             width="256" height="256"/>
  </asset>

  <worldbody>
    <light name="key_light" pos="1.0 -1.0 2.5" dir="-0.3 0.35 -1" directional="false" diffuse="0.7 0.7 0.7"
           castshadow="true"/>
    <light name="fill_light" pos="-1.0 1.5 2.0" dir="0.4 -0.5 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <!-- overview from the front-right; side view of the arm and the approach; close-up of the grasp; top view -->
    <camera name="overview" pos="1.5 -1.5 1.5" xyaxes="0.806 0.591 0 -0.258 0.351 0.9"/>
    <camera name="side" pos="0.4 -1.9 0.85" xyaxes="1 0 0 0 0.13 0.991"/>
    <camera name="grasp_closeup" pos="0.95 -0.4 0.98" xyaxes="0.8 0.6 0 -0.203 0.271 0.941"/>
    <camera name="top" pos="0.6 0 2.2" xyaxes="0 -1 0 1 0 0"/>

    <geom name="floor" type="plane" size="3 3 0.1" material="floor_mat" contype="1" conaffinity="0"/>

    <!-- the WAM stands on the floor: wam_base at the world origin -->
    <include file="wam7.xml"/>

    <!-- table: top at z = 0.70; the box is what the robot hits, the plane is what objects stand on -->
    <geom name="table_top" type="box" size="0.35 0.6 0.02" pos="0.75 0 0.68" material="table_mat"
          contype="1" conaffinity="0" friction="0.5 0.005 0.0001"/>
    <!-- object-table friction 0.4 (MuJoCo 2.2.2 takes the max of the pair, the object's is 0.3): a cylinder
         pushed at its centre height h/2 = 0.08 m slides when mu h/2 < r = 0.035, i.e. mu < 0.44, and tips over
         above it. The learned policies push near objects into the hand (the paper's strategy). Measured on 100
         fresh positions per alpha 0/45/90/135 (seeds 1-3): the 12 policies learned here succeed 0.90 on average
         at 0.4 and 0.83 at 0.5; the 12 learned with 0.5 succeed 0.88 at 0.4 and 0.86 at 0.5. -->
    <geom name="table_support" type="plane" size="0.35 0.6 0.01" pos="0.75 0 0.70" contype="16" conaffinity="0"
          friction="0.4 0.005 0.0001" group="3" rgba="0 0 0 0"/>
    <geom name="table_leg1" type="box" size="0.025 0.025 0.33" pos="0.43 0.57 0.33" material="table_mat"
          contype="0" conaffinity="0"/>
    <geom name="table_leg2" type="box" size="0.025 0.025 0.33" pos="0.43 -0.57 0.33" material="table_mat"
          contype="0" conaffinity="0"/>
    <geom name="table_leg3" type="box" size="0.025 0.025 0.33" pos="1.07 0.57 0.33" material="table_mat"
          contype="0" conaffinity="0"/>
    <geom name="table_leg4" type="box" size="0.025 0.025 0.33" pos="1.07 -0.57 0.33" material="table_mat"
          contype="0" conaffinity="0"/>

    <!-- nominal object centre (mode of the object-position distribution) -->
    <site name="object_nominal" pos="0.70 0 0.78" size="0.006" rgba="0 0.4 1 0.6"/>

    <!-- the object: body frame = object centre; contents from the object file (see objects/cylinder.xml) -->
    <body name="object" pos="0.70 0 0.78">
      <freejoint name="object_free"/>
      <include file="objects/cylinder.xml"/>
    </body>
  </worldbody>

  <!-- pairs that cannot touch in this task (see EXCLUDED PAIRS above) -->
  <contact>
    <exclude body1="world" body2="wam_link1"/>
    <exclude body1="world" body2="wam_link2"/>
    <exclude body1="world" body2="wam_link3"/>
  </contact>

  <!-- arm: torque motors, gear 1; the controller (PD + gravity compensation) is computed outside.
       ctrlrange = [JHU] efforts 60/60/45/20/5/5/5 N m. [LB]'s 25/20/15/15/5/5/5 are libbarrett's
       control_signal_limit for the PID part only (gravity compensation is added on top of it): holding the arm
       at the grasp pose already needs ~22 N m of gravity torque on J2, so they cannot be the motor limits. -->
  <actuator>
    <motor name="wam_m1" joint="wam_j1" gear="1" ctrlrange="-60 60"/>
    <motor name="wam_m2" joint="wam_j2" gear="1" ctrlrange="-60 60"/>
    <motor name="wam_m3" joint="wam_j3" gear="1" ctrlrange="-45 45"/>
    <motor name="wam_m4" joint="wam_j4" gear="1" ctrlrange="-20 20"/>
    <motor name="wam_m5" joint="wam_j5" gear="1" ctrlrange="-5 5"/>
    <motor name="wam_m6" joint="wam_j6" gear="1" ctrlrange="-5 5"/>
    <motor name="wam_m7" joint="wam_j7" gear="1" ctrlrange="-5 5"/>
  </actuator>

  <!-- BarrettHand defaults, couplings and actuators bh_spread, bh_f1, bh_f2, bh_f3 (after the arm motors, so
       actuator ids are wam_m1..7 = 0..6, bh_spread = 7, bh_f1..3 = 8..10) -->
  <include file="bhand.xml"/>

  <!-- qpos layout (nq 22): wam_j1..7 [0..6]; bh_spread_f1, bh_f1_inner, bh_f1_distal [7..9];
       bh_spread_f2, bh_f2_inner, bh_f2_distal [10..12]; bh_f3_inner, bh_f3_distal [13..14];
       object_free x y z qw qx qy qz [15..21]. ctrl layout (nu 11): wam_m1..7, bh_spread, bh_f1, bh_f2, bh_f3. -->
  <keyframe>
    <!-- [LB] home (folded "cradle" posture), hand open, object at its nominal pose -->
    <key name="home" qpos="0 -1.9 0 3.14 0 0 0  0 0 0  0 0 0  0 0  0.70 0 0.78 1 0 0 0"/>
    <!-- start of the scripted grasp: palm site bh_palm at (0.565, 0, 0.78), i.e. 0.135 m before the cylinder
         axis (0.10 m palm-to-surface gap) along the approach +x, palm level (z = +x, x = -z_world); planar arm
         posture (J1 = J3 = J5 = J7 = 0) found by Newton IK; hand fully open (spread 0, flex 0). -->
    <key name="pregrasp" qpos="0 0.172332 0 1.883759 0 -0.485295 0  0 0 0  0 0 0  0 0  0.70 0 0.78 1 0 0 0"/>
  </keyframe>
</mujoco>
