<!--
  The power-grasp cylinder of Stulp et al. 2011 (Sec. V-A). pi2grasp object fragment.

  LAYOUT / OBJECT CONVENTION (shared by every file in models/objects/):
    MuJoCo 2.2.2 allows a free joint only on a top-level body ("free joint can only be used on top level") and an
    <include> cannot set attributes, so the SCENE owns the body element, its pose and its free joint:
        <body name="object" pos="NOMINAL CENTRE"> <freejoint name="object_free"/>
          <include file="objects/cylinder.xml"/> </body>
    and this file supplies what goes inside it: the collision geom(s) (main one named object_geom), the mass,
    and the site object_centre at the centre of mass. Body frame = object centre, z up when standing.
    Swapping objects (h-shape.xml, t-shape.xml) = swapping the include file; names object / object_free /
    object_centre stay the same.

  SIZE: radius 0.035 m (diameter 7 cm), height 0.16 m, mass 0.30 kg (density ~490 kg/m^3, a part-filled can).
    Why: the BarrettHand's opposing flex axes are 0.10 m apart (F1/F2 at palm y = -0.05, F3 at +0.05) and the
    finger capsules are ~0.01 m thick, so a 7 cm diameter sits between them with the fingers wrapping past
    90 deg flex (a power grasp, the palm touching), yet is big enough that the fingers close around it instead of
    pinching it. With the palm x axis vertical, F1/F2 grasp 2.5 cm below/above the centre; a 16 cm height keeps
    the hand's wrist cylinder (r 0.045), the arm's wrist and the lower finger >= 3 cm clear of the table when the
    grasp is at the object's centre (0.08 m above the table), as in the paper. 0.3 kg matches the slip test in
    barrett.md.
  CONTACT: condim 3, friction 0.3 (painted can). MuJoCo 2.2.2 combines geom pairs by max(), so finger-object contacts get the
    fingers' condim 4 / friction 1 (rubber pads), palm-object 0.3 (smooth palm, see bhand_body.xml), object-table 0.4 (the support plane; scene_cylinder.xml
    says why it must stay below 0.44).
    contype 8 / conaffinity 16: the object touches the arm and hand (their conaffinity has bit 8) and the
    table's support plane (contype 16), but not the table box (a cylinder on a box is a single MPR contact in
    2.2.2 and rocks; on a plane it gets 3 contacts and rests still).
-->
<mujoco>
  <geom name="object_geom" type="cylinder" size="0.035 0.08" mass="0.3" condim="3" friction="0.3 0.005 0.0001"
        solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16" rgba="0.85 0.2 0.15 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005" rgba="1 1 0 1"/>
</mujoco>
