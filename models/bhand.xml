<!--
  BarrettHand BH8-280: DEFAULTS, COUPLINGS and ACTUATORS. Written for pi2grasp from the facts in
  shared/reference/barrett.md ([JHU] kinematics and ranges, [OR]/[GI] distal coupling); no model file was copied.

  LAYOUT: include fragment for the TOP LEVEL of a scene: <include file="bhand.xml"/> as a child of the scene's
  <mujoco>. The hand's body tree is bhand_body.xml, included by wam7.xml inside the J7 body (a body-level
  fragment cannot carry <default>/<equality>/<actuator> in MuJoCo 2.2.2, hence two files). 2.2.2 parses the
  <default> section before the bodies regardless of where it appears, so the include may go anywhere at top level.

  Hand joints (all hinges, limits from [JHU]):
    bh_spread_f1, bh_spread_f2  0 .. pi       F1/F2 spread, mirrored (axes -z / +z), coupled 1:1 below
    bh_f1_inner, bh_f2_inner, bh_f3_inner      0 .. 2.4435 (140 deg)  flex, one motor each
    bh_f1_distal, bh_f2_distal, bh_f3_distal   0 .. 0.838  (48 deg)   coupled: distal = inner / 3
  The real BH8-280 has a breakaway clutch (the distal keeps closing once the inner link is blocked); it is not
  modelled: the coupling is rigid (soft equality), as in the [JHU] model.

  Actuators (position servos, force = kp (ctrl - q) - kv qdot, clamped to forcerange):
    bh_spread  -> bh_spread_f1  ctrlrange 0 .. 3.14159  kp 20, kv 0.5,  |force| <= 1.0 N m
    bh_f1/2/3  -> bh_f?_inner   ctrlrange 0 .. 2.4435   kp 10, kv 0.3,  |force| <= 1.2 N m
  1.2 N m at the flex joint gave ~16 N normal force per distal link on the 7 cm cylinder (measured), the order
  of the real hand's fingertip force; it holds a 0.3-0.5 kg cylinder with a wide margin at friction 1.
  kv gives damping ratio ~0.8 for a free finger (kv 0.05 rang visibly). The servos saturate when blocked by
  the object, so a grasp is effectively force-limited at forcerange.
-->
<mujoco>
  <default>
    <default class="bhand">
      <!-- contype 4 / conaffinity 9: collide with static world (1) and object (8) only -->
      <geom contype="4" conaffinity="9" condim="4" friction="1 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001"
            rgba="0.25 0.25 0.27 1"/>
      <joint type="hinge" axis="0 0 1" limited="true" damping="0.01" armature="0.002"/>
      <default class="bhand_vis">
        <geom contype="0" conaffinity="0" group="1" rgba="0.35 0.35 0.37 1"/>
      </default>
      <default class="bhand_spread">
        <joint range="0 3.14159265" damping="0.02" armature="0.002"/>
      </default>
      <default class="bhand_inner">
        <joint range="0 2.4435" damping="0.01" armature="0.002"/>
      </default>
      <default class="bhand_distal">
        <joint range="0 0.838" damping="0.005" armature="0.001"/>
      </default>
    </default>
  </default>

  <equality>
    <!-- F2 spread = F1 spread (the joint axes are already mirrored) -->
    <joint name="bh_spread_coupling" joint1="bh_spread_f2" joint2="bh_spread_f1" polycoef="0 1 0 0 0"
           solref="0.01 1"/>
    <!-- distal = inner / 3 (the 45 deg pre-bend is in the distal body quat) -->
    <joint name="bh_f1_coupling" joint1="bh_f1_distal" joint2="bh_f1_inner" polycoef="0 0.333333 0 0 0"
           solref="0.01 1"/>
    <joint name="bh_f2_coupling" joint1="bh_f2_distal" joint2="bh_f2_inner" polycoef="0 0.333333 0 0 0"
           solref="0.01 1"/>
    <joint name="bh_f3_coupling" joint1="bh_f3_distal" joint2="bh_f3_inner" polycoef="0 0.333333 0 0 0"
           solref="0.01 1"/>
  </equality>

  <actuator>
    <general name="bh_spread" joint="bh_spread_f1" ctrlrange="0 3.14159265" forcerange="-1 1"
             gaintype="fixed" biastype="affine" gainprm="20" biasprm="0 -20 -0.5"/>
    <general name="bh_f1" joint="bh_f1_inner" ctrlrange="0 2.4435" forcerange="-1.2 1.2"
             gaintype="fixed" biastype="affine" gainprm="10" biasprm="0 -10 -0.3"/>
    <general name="bh_f2" joint="bh_f2_inner" ctrlrange="0 2.4435" forcerange="-1.2 1.2"
             gaintype="fixed" biastype="affine" gainprm="10" biasprm="0 -10 -0.3"/>
    <general name="bh_f3" joint="bh_f3_inner" ctrlrange="0 2.4435" forcerange="-1.2 1.2"
             gaintype="fixed" biastype="affine" gainprm="10" biasprm="0 -10 -0.3"/>
  </actuator>
</mujoco>
