<!--
  Barrett WAM 7-DOF arm (with the BarrettHand BH8-280 body tree included at the flange).
  Written for pi2grasp from published facts collected in shared/reference/barrett.md; no model file was copied.

  LAYOUT / HOW TO USE (MuJoCo 2.2.2 <include> semantics, tested):
    * This file is an include FRAGMENT, not a loadable model. Its <mujoco> root holds one <body> (wam_base),
      so it is included inside the scene's <worldbody> (wam_base then sits at the world origin, as in
      scene_cylinder.xml: the WAM stands on the floor) or inside a static body of it to raise/move it, e.g.
          <body name="wam_pedestal" pos="0 0 H"> <include file="wam7.xml"/> </body>
      wam_base has no pos/quat: its world pose is the enclosing frame (the scene chooses it).
      2.2.2 replaces <include> by the children of the included <mujoco> element, anywhere in the tree, and
      resolves every include path (nested ones too) relative to the directory of the MAIN model file, so a
      scene that includes this file must itself live in models/ (tested: from another directory the nested
      bhand_body.xml is looked up next to the scene and "XML_ERROR_FILE_NOT_FOUND" results).
    * The J7 body includes bhand_body.xml (the hand's body tree). The hand's non-tree parts (default classes,
      coupling equalities, actuators) are in bhand.xml, which the scene must include at top level: an
      <equality>/<actuator>/<default> inside a <body> is a schema error in 2.2.2, hence the split.
    * Arm actuators are NOT here (the scene defines motors wam_m1..wam_m7).
    * No <default> classes can be used in a body-level fragment unless the scene defines them, so all arm
      attributes are explicit.

  KINEMATICS: libbarrett standard (distal) DH [LB], T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i), realised as the
  equivalent body chain of [JHU] in which every joint axis is the body's local z:
      base -> J1 pos (0,0,0.346); J1->J2 rot x -pi/2; J2->J3 rot x +pi/2; J3->J4 pos (0.045,0,0.55) rot x -pi/2;
      J4->J5 pos (-0.045,-0.3,0) rot x +pi/2; J5->J6 rot x -pi/2; J6->J7 rot x +pi/2.
  q = 0 is the arm straight up. Body frame wam_link<i> (after its joint) relates to the DH frames F_i by
      wam_link1 = Tz(0.346) Rz(q1)             (the DH base frame F_0 is wam_base translated by 0.346 m)
      wam_link<i> = F_{i-1} Rz(q_i)            for i = 2,3,4,6,7;   wam_link5 = F_4 Tz(0.30) Rz(q5)
  so wam_link7 = F_0 . DH_1..DH_6 . Rz(q7), i.e. the J7 frame sits at the wrist centre (DH row 7 taken with
  d = 0, alpha = 0).  Site hand_mount = wam_link7 frame translated 0.06 m along its z [JHU]:
      X_world(hand_mount) = X_world(wam_base) . Tz(0.346) . prod_{i=1..7} DH_i(q_i) . Tz(0.06)
  with DH row 7 = (alpha 0, a 0, d 0)  [equivalently row 7 = (alpha 0, a 0, d 0.0609) followed by Tz(-0.0009)].
  (libbarrett's own tool frame is d7 = 0.0609 with alpha -pi/2 and a +pi/2 tool plate, net alpha 0.)

  JOINT LIMITS: all from [JHU] (J2 +-1.985 rather than [UW]'s +-2.0; J7 +-2.95 rather than [UW] +-2.2 / [OR] +-3.0).
  MASSES, COMs, INERTIAS: [LB] wam7w.conf ("inertial specifications Sept 2008"), given there in the DH link frame
  F_i; transformed exactly into each body frame (the frames differ by a signed axis permutation and an offset),
  and entered as fullinertia, so NO diagonal approximation was needed. Exception: link 7's tensor is a disk
  about the J7 axis, so it is taken in the tool-plate-corrected frame (net alpha 0), i.e. F_7' = wam_link7 Tz(0.0609).
  ARMATURE: approximate motor reflected inertia (cable-drive ratios 42/28/28/18 on J1-J4, ~10-15 on the wrist
  [LB j2mp]); DAMPING: small viscous friction. No frictionloss.

  COLLISION: simple capsules/cylinders, contype=2 conaffinity=9 (bit 1 = static world: floor/table box,
  bit 8 = object): arm links collide with the table, floor and object, never with each other or the hand.
  The fixed base collides with the object only (contype 0, conaffinity 8), so the arm can swing through it.
-->
<mujoco>
  <body name="wam_base">
    <!-- [UW] base mass 9.97 kg (static body: its mass does not affect the dynamics) -->
    <inertial pos="0 0 0.1" mass="9.97" diaginertia="0.1 0.1 0.08"/>
    <geom name="wam_base_col" type="cylinder" size="0.1 0.08" pos="0 0 0.08" contype="0" conaffinity="8"
          rgba="0.75 0.75 0.78 1"/>

    <!-- J1 base yaw: 0.346 m above the base (shoulder centre = DH base frame F_0) -->
    <body name="wam_link1" pos="0 0 0.346">
      <joint name="wam_j1" axis="0 0 1" range="-2.6 2.6" damping="0.5" armature="0.25"/>
      <inertial mass="10.7677" pos="-0.00443 -0.00066 -0.12189"
                fullinertia="0.13488033 0.0904633 0.11328369 -0.00012485 0.00213041 -0.00068555"/>
      <!-- shoulder housing around the J1 axis, below the shoulder centre -->
      <geom name="wam_link1_col" type="cylinder" fromto="0 0 -0.185 0 0 -0.04" size="0.095" contype="2"
            conaffinity="9" rgba="0.9 0.9 0.92 1"/>

      <!-- J2 base pitch: quat = Rx(alpha_1 = -pi/2) -->
      <body name="wam_link2" quat="0.707107 -0.707107 0 0">
        <joint name="wam_j2" axis="0 0 1" range="-1.985 1.985" damping="0.5" armature="0.25"/>
        <inertial mass="3.8749" pos="-0.00237 -0.01542 0.03106"
                  fullinertia="0.02140958 0.01558906 0.01377875 -2.461e-05 0.00027172 0.0018192"/>
        <!-- shoulder pitch housing, along the J2 axis -->
        <geom name="wam_link2_col" type="capsule" fromto="0 0 -0.07 0 0 0.07" size="0.07" contype="2"
              conaffinity="9" rgba="0.9 0.9 0.92 1"/>

        <!-- J3 twist: quat = Rx(alpha_2 = +pi/2) -->
        <body name="wam_link3" quat="0.707107 0.707107 0 0">
          <joint name="wam_j3" axis="0 0 1" range="-2.8 2.8" damping="0.5" armature="0.1"/>
          <inertial mass="1.8023" pos="0.00674 3e-05 0.34249"
                    fullinertia="0.05911077 0.05927043 0.0032455 7.38e-06 0.00249612 1.767e-05"/>
          <!-- upper arm, along the J3 axis from the shoulder to just below the elbow -->
          <geom name="wam_link3_col" type="capsule" fromto="0 0 0.09 0 0 0.45" size="0.05" contype="2"
                conaffinity="9" rgba="0.9 0.9 0.92 1"/>

          <!-- J4 elbow: pos = (a_3, 0, d_3) = (0.045, 0, 0.55), quat = Rx(alpha_3 = -pi/2) -->
          <body name="wam_link4" pos="0.045 0 0.55" quat="0.707107 -0.707107 0 0">
            <joint name="wam_j4" axis="0 0 1" range="-0.9 3.14159265" damping="0.5" armature="0.1"/>
            <inertial mass="2.17266212" pos="-0.03946592 -0.11927695 6.822e-05"
                      fullinertia="0.01067491 0.00282036 0.01058659 0.00135557 4.503e-05 0.00011002"/>
            <!-- elbow housing along the J4 axis, and the forearm along -y towards the wrist -->
            <geom name="wam_elbow_col" type="capsule" fromto="0 0 -0.045 0 0 0.045" size="0.05" contype="2"
                  conaffinity="9" rgba="0.9 0.9 0.92 1"/>
            <geom name="wam_link4_col" type="capsule" fromto="-0.045 -0.06 0 -0.045 -0.25 0" size="0.042"
                  contype="2" conaffinity="9" rgba="0.9 0.9 0.92 1"/>

            <!-- J5 wrist yaw: pos = a_4 along x plus d_5 = 0.30 along F_4 z (= -y here), quat = Rx(alpha_4 = +pi/2);
                 frame at the wrist centre -->
            <body name="wam_link5" pos="-0.045 -0.3 0" quat="0.707107 0.707107 0 0">
              <joint name="wam_j5" axis="0 0 1" range="-4.8 1.3" damping="0.05" armature="0.02"/>
              <inertial mass="0.35655692" pos="5.483e-05 0.00148493 -0.02886286"
                        fullinertia="0.00037112 0.00038209 0.00019434 -3e-08 8e-08 1.613e-05"/>
              <geom name="wam_link5_col" type="cylinder" fromto="0 0 -0.06 0 0 -0.01" size="0.045" contype="2"
                    conaffinity="9" rgba="0.3 0.3 0.32 1"/>

              <!-- J6 wrist pitch: quat = Rx(alpha_5 = -pi/2) -->
              <body name="wam_link6" quat="0.707107 -0.707107 0 0">
                <joint name="wam_j6" axis="0 0 1" range="-1.5707 1.5707" damping="0.05" armature="0.02"/>
                <inertial mass="0.40915886" pos="-5.923e-05 -0.02419052 -0.01686123"
                          fullinertia="0.00054889 0.00045133 0.00023846 1e-07 1.9e-07 4.43e-05"/>
                <geom name="wam_link6_col" type="capsule" fromto="0 0 -0.035 0 0 0.035" size="0.04" contype="2"
                      conaffinity="9" rgba="0.3 0.3 0.32 1"/>

                <!-- J7 wrist twist: quat = Rx(alpha_6 = +pi/2); frame at the wrist centre, z = J7 axis = approach -->
                <body name="wam_link7" quat="0.707107 0.707107 0 0">
                  <joint name="wam_j7" axis="0 0 1" range="-2.95 2.95" damping="0.02" armature="0.01"/>
                  <inertial mass="0.0754827" pos="0.00014836 7.252e-05 0.05754815"
                            fullinertia="3.911e-05 3.877e-05 7.614e-05 1.9e-07 0 0"/>
                  <!-- wrist output flange up to the hand mount face -->
                  <geom name="wam_link7_col" type="cylinder" fromto="0 0 0.03 0 0 0.058" size="0.04" contype="2"
                        conaffinity="9" rgba="0.3 0.3 0.32 1"/>
                  <!-- hand flange: 0.06 m beyond the J7 frame along its z [JHU]; frame = J7 frame translated -->
                  <site name="hand_mount" pos="0 0 0.06" size="0.005" rgba="1 0.5 0 1"/>
                  <!-- BarrettHand body tree (bhand_palm sits at hand_mount) -->
                  <include file="bhand_body.xml"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </body>
</mujoco>
