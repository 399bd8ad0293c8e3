//! # Closing the hand on the fixed object
//!
//! A kinematic probe of hand–object contact, the way GraspIt! evaluates a grasp (Miller & Allen 2004):
//! the object is fixed, the hand is placed at a pose relative to it, moved along its approach direction
//! until it touches ("approach to contact"), and each finger is then closed until it touches too
//! ("auto-grasp"). Nothing is simulated: each query is one `mj_kinematics` + `mj_collision` on a private
//! copy of the scene's model.
//!
//! ## How
//!
//! The arm stays at its reach posture and the *object* is moved instead: with the palm frame at `P₀` (world),
//! a palm pose `X` relative to the object puts the object at `P₀ X⁻¹`. Hand–object contacts depend only on
//! that relative pose, so no inverse kinematics is needed while searching. The table, which cannot move, is
//! checked analytically: the hand's geoms are mapped to where they would be with the object at its nominal
//! pose and their lowest points compared with the table top ([`HandProbe::lowest_hand_z`]).
//!
//! The probe model gives the object's geoms a collision margin, so MuJoCo reports every hand–object pair
//! closer than it, with its signed distance: "touching" is a distance below [`ProbeConfig::touch_tolerance`],
//! "clear" a distance above a margin (the preshape). Contact points, normals (into the object) and
//! friction coefficients (MuJoCo's combination of the two geoms', i.e. the model's) become the
//! [`gws::Contact`]s of the grasp-wrench-space quality.
//!
//! ## References
//! - A. T. Miller, P. K. Allen. *GraspIt! A versatile simulator for robotic grasping.* IEEE Robotics
//!   & Automation Magazine 11(4):110–122, 2004. doi:10.1109/MRA.2004.1371616
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::gws;
use crate::mujoco::{Data, JointInfo, Model, ObjType};
use crate::robot::{HandPosture, Wam};
use crate::scene::objects::{ObjectGeom, TABLE_HEIGHT};
use crate::scene::Scene;

/// Largest inner-link flexion of the BarrettHand (rad, 140°).
pub(crate) const MAX_FLEX: f64 = 2.4435;

/// Largest single step of the approach march (m), whatever distance MuJoCo reports.
const MAX_ADVANCE: f64 = 0.01;

/// A part of the hand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum HandLink {
    /// The palm (wrist cylinder, spine, palm plate).
    Palm,
    /// Finger 1, 2 or 3 (inner or distal link).
    Finger(u8),
}

impl HandLink {
    /// A short label: `palm`, `f1`, `f2`, `f3`.
    pub fn label(&self) -> String {
        match self {
            HandLink::Palm => "palm".into(),
            HandLink::Finger(k) => format!("f{k}"),
        }
    }
}

/// A hand–object contact found by the probe, object frame.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProbeContact {
    /// Which part of the hand touches.
    pub link: HandLink,
    /// Contact point, object frame (m).
    pub position: [f64; 3],
    /// Unit normal into the object, object frame.
    pub normal: [f64; 3],
    /// Coulomb (sliding) friction coefficient of the pair.
    pub friction: f64,
    /// Signed distance of the surfaces (m; ≤ the touch tolerance).
    pub distance: f64,
}

impl ProbeContact {
    /// As a frictional point contact for the wrench space.
    pub fn to_gws(&self) -> Result<gws::Contact, gws::GwsError> {
        gws::Contact::new(
            Point3::from(self.position),
            Vector3::from(self.normal),
            self.friction,
        )
    }
}

/// Tolerances of the probe.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeConfig {
    /// Surfaces closer than this count as touching (m).
    pub touch_tolerance: f64,
    /// Collision margin given to the object's geoms: the largest distance the probe can measure (m).
    pub sensing_range: f64,
    /// Hand geoms must stay this far above the table top (m).
    pub table_clearance: f64,
    /// Step of the approach march (m); each step that touches is refined by bisection.
    pub approach_step: f64,
    /// Step of the finger-closing march (rad).
    pub flex_step: f64,
    /// Bisection steps after a march touches.
    pub bisections: usize,
}

impl Default for ProbeConfig {
    fn default() -> Self {
        ProbeConfig {
            touch_tolerance: 0.002,
            sensing_range: 0.03,
            table_clearance: 0.003,
            approach_step: 0.004,
            flex_step: 0.06,
            bisections: 7,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct HandGeom {
    id: usize,
    link: HandLink,
}

/// The shared, read-only part of a probe: the model with margins and the resolved handles.
pub struct ProbeModel {
    model: Arc<Model>,
    wam: Wam,
    arm_q: [f64; crate::robot::WAM_DOF],
    object_joint: JointInfo,
    object_geom: Vec<bool>,
    hand_geoms: Vec<HandGeom>,
    hand_shapes: Vec<ObjectGeom>,
    palm_site: usize,
    /// (qpos address, coefficient) per posture component: spread ×2, flex inner, flex/3 distal.
    posture_adr: [Vec<(usize, f64)>; 4],
    config: ProbeConfig,
    object_nominal: Isometry3<f64>,
}

/// A probe: the shared model and one private state (one per thread).
pub struct HandProbe {
    shared: Arc<ProbeModel>,
    data: Data,
    palm0: Isometry3<f64>,
    /// The current palm pose relative to the object.
    palm_in_object: Isometry3<f64>,
}

impl ProbeModel {
    /// Builds the probe's model: `model` is a fresh compile of the scene (it is modified: the object's geoms
    /// get the sensing range as collision margin), `scene` provides the handles.
    pub fn new(
        mut model: Model,
        scene: &Scene,
        object_geoms: &[usize],
        config: ProbeConfig,
    ) -> crate::mujoco::Result<ProbeModel> {
        let margin = config.sensing_range.max(config.touch_tolerance);
        for &g in object_geoms {
            model.set_geom_margin(g, margin)?;
        }
        let mut object_geom = vec![false; model.ngeom()];
        for &g in object_geoms {
            object_geom[g] = true;
        }
        let mut hand_geoms = Vec::new();
        let mut hand_shapes = Vec::new();
        let mut body_link = vec![None; model.nbody()];
        body_link[scene.hand.palm_body] = Some(HandLink::Palm);
        for k in 1..=3u8 {
            for part in ["inner", "distal"] {
                let b = model.id(ObjType::Body, &format!("bh_f{k}_{part}"))?;
                body_link[b] = Some(HandLink::Finger(k));
            }
        }
        for g in 0..model.ngeom() {
            let Some(b) = model.geom_body(g) else {
                continue;
            };
            let Some(link) = body_link[b] else { continue };
            let (ct, ca) = model.geom_contype_conaffinity(g).unwrap_or((0, 0));
            if ct == 0 && ca == 0 {
                continue;
            }
            hand_geoms.push(HandGeom { id: g, link });
            hand_shapes.push(ObjectGeom {
                id: g,
                kind: model.geom_kind(g).unwrap_or(crate::mujoco::GeomKind::Other),
                size: model.geom_size(g).unwrap_or([0.0; 3]),
                pose: Isometry3::identity(),
                vertices: std::sync::Arc::from(Vec::new()),
            });
        }
        let adr = |name: &str| -> crate::mujoco::Result<usize> { Ok(model.joint(name)?.qpos_adr) };
        let posture_adr = [
            vec![(adr("bh_spread_f1")?, 1.0), (adr("bh_spread_f2")?, 1.0)],
            vec![
                (adr("bh_f1_inner")?, 1.0),
                (adr("bh_f1_distal")?, 1.0 / 3.0),
            ],
            vec![
                (adr("bh_f2_inner")?, 1.0),
                (adr("bh_f2_distal")?, 1.0 / 3.0),
            ],
            vec![
                (adr("bh_f3_inner")?, 1.0),
                (adr("bh_f3_distal")?, 1.0 / 3.0),
            ],
        ];
        Ok(ProbeModel {
            wam: scene.wam.clone(),
            arm_q: scene.reach_posture(),
            object_joint: scene.object_joint,
            object_geom,
            hand_geoms,
            hand_shapes,
            palm_site: scene.hand.palm_site,
            posture_adr,
            config,
            object_nominal: scene.object_nominal,
            model: Arc::new(model),
        })
    }

    /// The probe's tolerances.
    pub fn config(&self) -> &ProbeConfig {
        &self.config
    }

    /// The probe's model (the scene with sensing margins on the object's geoms).
    pub fn model(&self) -> Arc<Model> {
        self.model.clone()
    }
}

impl HandProbe {
    /// A probe with its own state.
    pub fn new(shared: Arc<ProbeModel>) -> crate::mujoco::Result<HandProbe> {
        let mut data = Data::new(shared.model.clone())?;
        shared.wam.set_q(&mut data, &shared.arm_q);
        data.kinematics()?;
        let r = Rotation3::from_matrix_unchecked(data.site_xmat(shared.palm_site));
        let palm0 = Isometry3::from_parts(
            Translation3::from(data.site_xpos(shared.palm_site)),
            UnitQuaternion::from_rotation_matrix(&r),
        );
        Ok(HandProbe {
            shared,
            data,
            palm0,
            palm_in_object: Isometry3::identity(),
        })
    }

    /// The probe's tolerances.
    pub fn config(&self) -> ProbeConfig {
        self.shared.config
    }

    /// Places the hand at `palm_in_object` with `posture` and runs collision detection.
    pub fn set(
        &mut self,
        palm_in_object: &Isometry3<f64>,
        posture: &HandPosture,
    ) -> crate::mujoco::Result<()> {
        self.palm_in_object = *palm_in_object;
        let object = self.palm0 * palm_in_object.inverse();
        let a = self.shared.object_joint.qpos_adr;
        let t = object.translation.vector;
        let q = object.rotation.coords;
        let qpos = self.data.qpos_mut();
        qpos[a..a + 7].copy_from_slice(&[t.x, t.y, t.z, q.w, q.x, q.y, q.z]);
        for (k, adrs) in self.shared.posture_adr.iter().enumerate() {
            for &(adr, c) in adrs {
                qpos[adr] = c * posture[k];
            }
        }
        self.data.collision()
    }

    /// The hand–object pairs currently within the sensing range: (link, contact index).
    fn pairs(&self) -> impl Iterator<Item = (HandLink, bool, crate::mujoco::Contact)> + '_ {
        let s = &self.shared;
        self.data.contacts().filter_map(move |c| {
            let (o0, o1) = (s.object_geom[c.geom[0]], s.object_geom[c.geom[1]]);
            if o0 == o1 {
                return None;
            }
            let hand = if o0 { c.geom[1] } else { c.geom[0] };
            let link = s.hand_geoms.iter().find(|h| h.id == hand)?.link;
            Some((link, o0, c))
        })
    }

    /// The smallest hand–object distance of the links accepted by `which` (the sensing range if none is
    /// closer).
    pub fn min_distance(&self, which: impl Fn(HandLink) -> bool) -> f64 {
        self.pairs()
            .filter(|(l, _, _)| which(*l))
            .map(|(_, _, c)| c.dist)
            .fold(self.shared.config.sensing_range, f64::min)
    }

    /// The contacts of the current configuration closer than the touch tolerance, object frame.
    pub fn touching(&self) -> Vec<ProbeContact> {
        let tol = self.shared.config.touch_tolerance;
        let object = self.palm0 * self.palm_in_object.inverse();
        let inv = object.inverse();
        self.pairs()
            .filter(|(_, _, c)| c.dist < tol)
            .filter_map(|(link, object_first, c)| {
                // MuJoCo's normal points from geom[0] to geom[1]: into the object when the hand is geom[0].
                let n = if object_first { -c.normal } else { c.normal };
                let n = Unit::try_new(inv.rotation * n, 1e-9)?;
                let p = inv * Point3::from(c.pos);
                Some(ProbeContact {
                    link,
                    position: [p.x, p.y, p.z],
                    normal: [n.x, n.y, n.z],
                    friction: c.friction,
                    distance: c.dist,
                })
            })
            .collect()
    }

    /// The lowest point of the hand (world z) if the object stood at its nominal pose, for the current
    /// configuration.
    pub fn lowest_hand_z(&self) -> f64 {
        let s = &self.shared;
        let object_probe = self.palm0 * self.palm_in_object.inverse();
        let to_real = s.object_nominal * object_probe.inverse();
        let mut lowest = f64::INFINITY;
        for shape in &s.hand_shapes {
            let r = Rotation3::from_matrix_unchecked(self.data.geom_xmat(shape.id));
            let pose = Isometry3::from_parts(
                Translation3::from(self.data.geom_xpos(shape.id)),
                UnitQuaternion::from_rotation_matrix(&r),
            );
            let g = ObjectGeom {
                pose: to_real * pose,
                ..shape.clone()
            };
            lowest = lowest.min(g.lowest_z(&UnitQuaternion::identity()));
        }
        lowest
    }

    /// Whether the hand clears the table top by the configured clearance.
    pub fn clears_table(&self) -> bool {
        self.lowest_hand_z() >= TABLE_HEIGHT + self.shared.config.table_clearance
    }

    /// Whether any link accepted by `which` touches (distance below the tolerance) or penetrates.
    pub fn touches(&self, which: impl Fn(HandLink) -> bool) -> bool {
        self.min_distance(which) < self.shared.config.touch_tolerance
    }

    /// Moves the hand along its approach axis (palm +z) from `far` (a palm pose where nothing touches)
    /// towards the object until any part of the hand comes within the touch tolerance. Returns the travel
    /// from `far` to the first pose that touches (to the bisection's resolution), or `None` if the hand passes `max_travel` without
    /// touching (or touches already at `far`).
    pub fn approach(
        &mut self,
        far: &Isometry3<f64>,
        posture: &HandPosture,
        max_travel: f64,
    ) -> crate::mujoco::Result<Option<f64>> {
        let dir = far.rotation * Vector3::z();
        let at = |s: f64| Translation3::from(dir * s) * far;
        self.set(far, posture)?;
        if self.touches(|_| true) {
            return Ok(None);
        }
        let step = self.shared.config.approach_step;
        let mut free = 0.0;
        loop {
            // Conservative advancement: the nearest surface is at least `d` away in any direction.
            // (capped, in case a pair's distance is not measured exactly).
            let d = self.min_distance(|_| true) - self.shared.config.touch_tolerance;
            let next = free + d.clamp(step, MAX_ADVANCE);
            if next > max_travel {
                return Ok(None);
            }
            self.set(&at(next), posture)?;
            if !self.touches(|_| true) {
                free = next;
                continue;
            }
            let (mut lo, mut hi) = (free, next);
            for _ in 0..self.shared.config.bisections {
                let mid = 0.5 * (lo + hi);
                self.set(&at(mid), posture)?;
                if self.touches(|_| true) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            // The touching side of the bracket: the hand within the tolerance of the surface.
            return Ok(Some(hi));
        }
    }

    /// Closes each finger from `open` (spread and flexions) until it touches the object or reaches the
    /// flexion limit; the hand stays at `palm_in_object`. Returns the closed posture.
    pub fn close(
        &mut self,
        palm_in_object: &Isometry3<f64>,
        open: &HandPosture,
    ) -> crate::mujoco::Result<HandPosture> {
        self.close_until(palm_in_object, open, false)
    }

    /// [`Self::close`], where with `stop_at_table` a finger also stops at the last flexion step that keeps
    /// the hand clear of the table top (it comes to rest on the table, as it would in simulation, instead
    /// of curling through it).
    pub fn close_until(
        &mut self,
        palm_in_object: &Isometry3<f64>,
        open: &HandPosture,
        stop_at_table: bool,
    ) -> crate::mujoco::Result<HandPosture> {
        let mut posture = *open;
        let step = self.shared.config.flex_step;
        for k in 1..=3usize {
            let finger = HandLink::Finger(k as u8);
            let is = |l: HandLink| l == finger;
            self.set(palm_in_object, &posture)?;
            if self.touches(is) {
                continue; // already touching at the open posture
            }
            let mut free = posture[k];
            let mut blocked = None;
            while free < MAX_FLEX {
                let next = (free + step).min(MAX_FLEX);
                posture[k] = next;
                self.set(palm_in_object, &posture)?;
                if stop_at_table && !self.clears_table() {
                    posture[k] = free;
                    break;
                }
                if self.touches(is) {
                    blocked = Some(next);
                    break;
                }
                free = next;
            }
            posture[k] = match blocked {
                None if posture[k] == free => free,
                None => MAX_FLEX,
                Some(hi) => {
                    let (mut lo, mut hi) = (free, hi);
                    for _ in 0..self.shared.config.bisections {
                        let mid = 0.5 * (lo + hi);
                        posture[k] = mid;
                        self.set(palm_in_object, &posture)?;
                        if self.touches(is) {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                    // The touching side of the bracket: the finger is within the tolerance of the surface.
                    hi
                }
            };
        }
        self.set(palm_in_object, &posture)?;
        Ok(posture)
    }

    /// Positions of the hand's capsule links (fingers) as segments, object frame, for drawings.
    pub fn finger_segments(&self) -> Vec<(HandLink, [f64; 3], [f64; 3])> {
        let s = &self.shared;
        let inv = (self.palm0 * self.palm_in_object.inverse()).inverse();
        s.hand_geoms
            .iter()
            .zip(&s.hand_shapes)
            .filter(|(_, sh)| sh.kind == crate::mujoco::GeomKind::Capsule)
            .map(|(h, sh)| {
                let c = Point3::from(self.data.geom_xpos(h.id));
                let ax = self.data.geom_xmat(h.id).column(2).into_owned() * sh.size[1];
                let a = inv * (c - ax);
                let b = inv * (c + ax);
                (h.link, [a.x, a.y, a.z], [b.x, b.y, b.z])
            })
            .collect()
    }

    /// The palm outline (palm plate corners) in the object frame, for drawings.
    pub fn palm_pose_in_object(&self) -> Isometry3<f64> {
        self.palm_in_object
    }
}
