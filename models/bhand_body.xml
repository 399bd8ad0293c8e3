<!--
  BarrettHand BH8-280: BODY TREE ONLY. Written for pi2grasp from the facts in shared/reference/barrett.md
  (geometry/kinematics [JHU], palm mass/COM [UW]); no model file was copied.

  LAYOUT: include fragment. wam7.xml includes this file inside its J7 body (wam_link7); MuJoCo 2.2.2 inserts
  the children of this <mujoco> element in place. It uses the default classes bhand, bhand_vis, bhand_spread,
  bhand_inner, bhand_distal, which are defined in bhand.xml together with the coupling equalities and the four
  actuators: a scene that includes wam7.xml MUST also include bhand.xml at top level (else: "unknown default
  class" at load time, which is the intended loud failure).

  PALM FRAME (body bhand_palm, and site bh_palm which is the same frame moved to the palm surface):
    origin at the hand mount face = site hand_mount (0.06 m beyond the J7 frame), orientation = J7 frame;
    +z out of the palm (the approach direction; fingers close towards +z);
    +x = finger-spread direction: F1 knuckle at x = -0.025, F2 at x = +0.025 (at spread 0 they sit side by side);
    +y = towards F3: F3 flex axis at y = +0.05, F1/F2 flex axes at y = -0.05 (at spread 0).
  FINGER FRAMES (bh_f?_inner, bh_f?_distal): joint axis = local z, link along local +x, local +y = closing side
    at zero flex. Flex 0 = finger straight out in the palm plane; positive flex closes towards +z of the palm.
    The distal link has the fixed 45 deg pre-bend [JHU] built into its body quat, so bh_f?_distal = 0 is the
    pre-bent rest pose; fingertip sites bh_f?_tip are 0.05 m along the distal link's x.
  COLLISION: palm = wrist cylinder + spine box + palm plate (the [JHU] primitives); fingers = capsules (2.2.2's
  box-box collision is unreliable). Hand geoms: contype 4, conaffinity 9: they hit the static world (bit 1) and
  the object (bit 8), never the arm or each other.
-->
<mujoco>
  <body name="bhand_palm" pos="0 0 0.06" childclass="bhand">
    <!-- [UW] palm mass and COM; inertia approximated by a solid cylinder r 0.045, h 0.08 -->
    <inertial pos="0 0.0045 0.0373" mass="0.609" diaginertia="0.00063 0.00063 0.00062"/>
    <geom name="bh_wrist_col" friction="0.3 0.005 0.0001" type="cylinder" size="0.045 0.021" pos="0 0 0.0203"/>
    <geom name="bh_spine_col" friction="0.3 0.005 0.0001" type="box" size="0.012 0.054 0.0165" pos="0 0.011 0.0577"/>
    <!-- [JHU] plate 0.076 x 0.046 x 0.012 at z 0.0724; half-thickness raised to 0.0076 so the surface is z 0.08 -->
    <geom name="bh_palm_col" friction="0.3 0.005 0.0001" type="box" size="0.038 0.023 0.0076" pos="0 0 0.0724"/>
    <site name="bh_palm" pos="0 0 0.08" size="0.006" rgba="0 0.8 0 1"/>

    <!-- F1: spread knuckle at (-0.025, 0, 0.0415), rpy (0,0,-pi/2), spread axis -z -->
    <body name="bh_f1_knuckle" pos="-0.025 0 0.0415" quat="0.707107 0 0 -0.707107">
      <joint name="bh_spread_f1" class="bhand_spread" axis="0 0 -1"/>
      <inertial pos="0.03 0 0.02" mass="0.141" diaginertia="3e-05 5e-05 5e-05"/>
      <geom class="bhand_vis" type="capsule" fromto="0 0 0.005 0.045 0 0.03" size="0.012"/>
      <!-- flex (inner) joint at (0.05, 0, 0.0339) in the knuckle frame, rpy (pi/2,0,0) -->
      <body name="bh_f1_inner" pos="0.05 0 0.0339" quat="0.707107 0.707107 0 0">
        <joint name="bh_f1_inner" class="bhand_inner"/>
        <inertial pos="0.035 0 0" mass="0.062" diaginertia="4e-06 2.7e-05 2.7e-05"/>
        <geom name="bh_f1_inner_col" type="capsule" fromto="0 0 0 0.062 0 0" size="0.0105"/>
        <!-- distal joint 0.06994 m along the inner link, with the fixed 45 deg pre-bend about z -->
        <body name="bh_f1_distal" pos="0.06994 0 0" quat="0.92388 0 0 0.382683">
          <joint name="bh_f1_distal" class="bhand_distal"/>
          <inertial pos="0.022 0 0" mass="0.042" diaginertia="3e-06 1e-05 1e-05"/>
          <geom name="bh_f1_distal_col" type="capsule" fromto="0 0 0 0.042 0 0" size="0.0095"/>
          <site name="bh_f1_tip" pos="0.05 0 0" size="0.004" rgba="1 0 0 1"/>
        </body>
      </body>
    </body>

    <!-- F2: mirror of F1 at (+0.025, 0, 0.0415), spread axis +z (coupled to F1 in bhand.xml) -->
    <body name="bh_f2_knuckle" pos="0.025 0 0.0415" quat="0.707107 0 0 -0.707107">
      <joint name="bh_spread_f2" class="bhand_spread" axis="0 0 1"/>
      <inertial pos="0.03 0 0.02" mass="0.141" diaginertia="3e-05 5e-05 5e-05"/>
      <geom class="bhand_vis" type="capsule" fromto="0 0 0.005 0.045 0 0.03" size="0.012"/>
      <body name="bh_f2_inner" pos="0.05 0 0.0339" quat="0.707107 0.707107 0 0">
        <joint name="bh_f2_inner" class="bhand_inner"/>
        <inertial pos="0.035 0 0" mass="0.062" diaginertia="4e-06 2.7e-05 2.7e-05"/>
        <geom name="bh_f2_inner_col" type="capsule" fromto="0 0 0 0.062 0 0" size="0.0105"/>
        <body name="bh_f2_distal" pos="0.06994 0 0" quat="0.92388 0 0 0.382683">
          <joint name="bh_f2_distal" class="bhand_distal"/>
          <inertial pos="0.022 0 0" mass="0.042" diaginertia="3e-06 1e-05 1e-05"/>
          <geom name="bh_f2_distal_col" type="capsule" fromto="0 0 0 0.042 0 0" size="0.0095"/>
          <site name="bh_f2_tip" pos="0.05 0 0" size="0.004" rgba="1 0 0 1"/>
        </body>
      </body>
    </body>

    <!-- F3: no spread joint; flex link on the palm at (0, 0.05, 0.0754), rpy (pi/2, 0, pi/2) -->
    <body name="bh_f3_inner" pos="0 0.05 0.0754" quat="0.5 0.5 0.5 0.5">
      <joint name="bh_f3_inner" class="bhand_inner"/>
      <inertial pos="0.035 0 0" mass="0.062" diaginertia="4e-06 2.7e-05 2.7e-05"/>
      <geom name="bh_f3_inner_col" type="capsule" fromto="0 0 0 0.062 0 0" size="0.0105"/>
      <body name="bh_f3_distal" pos="0.06994 0 0" quat="0.92388 0 0 0.382683">
        <joint name="bh_f3_distal" class="bhand_distal"/>
        <inertial pos="0.022 0 0" mass="0.042" diaginertia="3e-06 1e-05 1e-05"/>
        <geom name="bh_f3_distal_col" type="capsule" fromto="0 0 0 0.042 0 0" size="0.0095"/>
        <site name="bh_f3_tip" pos="0.05 0 0" size="0.004" rgba="1 0 0 1"/>
      </body>
    </body>
  </body>
</mujoco>
