//! An object's geometry as the compiled model holds it ([`ObjectShape`]): its collision geoms as boxes,
//! cylinders, capsules, spheres, ellipsoids or meshes in the object frame, their surface points and the
//! centre of mass, for the planner's torque length, target points and drawings; and the comparison that
//! tells whether two scenes hold the same object.

use std::sync::Arc;

use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

use super::fault::{ShapeDifference, ShapeError};
use crate::mujoco::{GeomKind, Model, ObjType};
use crate::scene::Scene;

/// One collision geom of the object, in the object's frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectGeom {
    /// Geom id in the scene model.
    pub id: usize,
    /// Its shape kind (box, cylinder, capsule, sphere or ellipsoid).
    pub kind: GeomKind,
    /// MuJoCo's size parameters.
    pub size: [f64; 3],
    /// Pose in the object (body) frame.
    pub pose: Isometry3<f64>,
    /// A mesh geom's vertices in the geom's frame, as MuJoCo compiled them (empty for primitives).
    pub vertices: Arc<[Point3<f64>]>,
}

impl ObjectGeom {
    /// Points on the geom's surface (object frame): box corners, cylinder rims, capsule rims and poles, or
    /// the extreme points of spheres and ellipsoids along their axes and diagonals, or a mesh's vertices.
    /// Their convex hull is the geom up to ~2 % (16 points per circle; exactly the hull MuJoCo collides
    /// with for a mesh), good for radii, outlines and bounds.
    pub fn surface_points(&self) -> Vec<Point3<f64>> {
        const N: usize = 16;
        let [a, b, c] = self.size;
        let mut local: Vec<Vector3<f64>> = Vec::new();
        let circle = |r: f64, z: f64, out: &mut Vec<Vector3<f64>>| {
            for k in 0..N {
                let t = std::f64::consts::TAU * k as f64 / N as f64;
                out.push(Vector3::new(r * t.cos(), r * t.sin(), z));
            }
        };
        match self.kind {
            GeomKind::Box => {
                for i in 0..8 {
                    let s = |bit: usize| if i & bit == 0 { -1.0 } else { 1.0 };
                    local.push(Vector3::new(s(1) * a, s(2) * b, s(4) * c));
                }
            }
            GeomKind::Cylinder => {
                circle(a, -b, &mut local);
                circle(a, b, &mut local);
            }
            GeomKind::Capsule => {
                circle(a, -b, &mut local);
                circle(a, b, &mut local);
                local.push(Vector3::new(0.0, 0.0, -b - a));
                local.push(Vector3::new(0.0, 0.0, b + a));
            }
            GeomKind::Sphere | GeomKind::Ellipsoid => {
                let (rx, ry, rz) = if self.kind == GeomKind::Sphere {
                    (a, a, a)
                } else {
                    (a, b, c)
                };
                for k in 0..N {
                    let t = std::f64::consts::TAU * k as f64 / N as f64;
                    local.push(Vector3::new(rx * t.cos(), ry * t.sin(), 0.0));
                    local.push(Vector3::new(rx * t.cos(), 0.0, rz * t.sin()));
                    local.push(Vector3::new(0.0, ry * t.cos(), rz * t.sin()));
                }
            }
            GeomKind::Mesh => local.extend(self.vertices.iter().map(|v| v.coords)),
            _ => {}
        }
        local
            .into_iter()
            .map(|v| self.pose * Point3::from(v))
            .collect()
    }

    /// The lowest z of the geom in a frame where the object has orientation `rotation` (exact for every
    /// supported kind).
    pub fn lowest_z(&self, rotation: &UnitQuaternion<f64>) -> f64 {
        if self.kind == GeomKind::Mesh {
            return self
                .vertices
                .iter()
                .map(|v| (rotation * (self.pose * v)).z)
                .fold(f64::INFINITY, f64::min);
        }
        let r = (rotation * self.pose.rotation).to_rotation_matrix();
        let m = r.matrix();
        let cz = (rotation * self.pose.translation.vector).z;
        let [a, b, c] = self.size;
        let (r0, r1, r2) = (m[(2, 0)], m[(2, 1)], m[(2, 2)]);
        let half = match self.kind {
            GeomKind::Box => r0.abs() * a + r1.abs() * b + r2.abs() * c,
            GeomKind::Cylinder => r2.abs() * b + a * (1.0 - r2 * r2).max(0.0).sqrt(),
            GeomKind::Capsule => r2.abs() * b + a,
            GeomKind::Sphere => a,
            GeomKind::Ellipsoid => ((r0 * a).powi(2) + (r1 * b).powi(2) + (r2 * c).powi(2)).sqrt(),
            _ => 0.0,
        };
        cz - half
    }
}

/// The object's geometry, read from a compiled scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectShape {
    /// Its collision geoms.
    pub geoms: Vec<ObjectGeom>,
    /// The centre of mass (site `object_centre`), object frame.
    pub centre: Point3<f64>,
}

impl ObjectShape {
    /// Reads the object's geoms and centre from a scene; every geom must be a supported primitive that the
    /// hand can touch.
    pub fn from_scene(scene: &Scene) -> Result<ObjectShape, ShapeError> {
        let model = &scene.model;
        let site = model
            .id(ObjType::Site, "object_centre")
            .map_err(|_| ShapeError::NoCentre)?;
        let mut data = scene.new_data()?;
        scene.place_object(&mut data, 0.0, 0.0, 0.0);
        data.kinematics()?;
        let pose = scene.object_pose(&data);
        let centre = pose.inverse_transform_point(&Point3::from(data.site_xpos(site)));
        let hand_geom = model
            .body_geoms(scene.hand.palm_body)
            .first()
            .copied()
            .ok_or(ShapeError::HandWithoutGeoms)?;
        let (hand_type, hand_aff) = contype_affinity(model, hand_geom);
        let mut geoms = Vec::new();
        for id in model.body_geoms(scene.object_body) {
            let kind = model.geom_kind(id).ok_or(ShapeError::BadGeomId)?;
            let name = model
                .name(ObjType::Geom, id)
                .map(str::to_owned)
                .unwrap_or_else(|| format!("#{id}"));
            let (ct, ca) = contype_affinity(model, id);
            if ct & hand_aff == 0 && hand_type & ca == 0 {
                // Visual-only geoms (contype = conaffinity = 0) are skipped; so are geoms the hand cannot touch.
                continue;
            }
            if !matches!(
                kind,
                GeomKind::Box
                    | GeomKind::Cylinder
                    | GeomKind::Capsule
                    | GeomKind::Sphere
                    | GeomKind::Ellipsoid
                    | GeomKind::Mesh
            ) {
                return Err(ShapeError::Unsupported { name, kind });
            }
            let vertices: Arc<[Point3<f64>]> = match model.geom_mesh_vertices(id) {
                Some(v) => v.into_iter().map(Point3::from).collect(),
                None if kind == GeomKind::Mesh => {
                    return Err(ShapeError::MeshWithoutVertices(name))
                }
                None => Arc::from(Vec::new()),
            };
            let (p, q) = model.geom_local_pose(id).ok_or(ShapeError::BadGeomId)?;
            let pose = Isometry3::from_parts(
                Translation3::new(p[0], p[1], p[2]),
                UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3])),
            );
            geoms.push(ObjectGeom {
                id,
                kind,
                size: model.geom_size(id).ok_or(ShapeError::BadGeomId)?,
                pose,
                vertices,
            });
        }
        if geoms.is_empty() {
            return Err(ShapeError::NoTouchableGeom);
        }
        Ok(ObjectShape { geoms, centre })
    }

    /// All surface points of all geoms (object frame).
    pub fn surface_points(&self) -> Vec<Point3<f64>> {
        self.geoms.iter().flat_map(|g| g.surface_points()).collect()
    }

    /// The largest distance from `p` to the object's surface points.
    pub fn radius_about(&self, p: &Point3<f64>) -> f64 {
        self.surface_points()
            .iter()
            .map(|q| (q - p).norm())
            .fold(0.0, f64::max)
    }
}

pub(super) fn contype_affinity(model: &Model, geom: usize) -> (i32, i32) {
    model.geom_contype_conaffinity(geom).unwrap_or((0, 0))
}

/// Whether two object shapes are the same object: the same geoms (kind, size, pose in the object frame, in
/// order) and centre, to 0.1 mm. `None` if they are, else what differs.
pub(super) fn shape_difference(
    expected: &ObjectShape,
    found: &ObjectShape,
) -> Option<ShapeDifference> {
    const TOL: f64 = 1e-4;
    if expected.geoms.len() != found.geoms.len() {
        return Some(ShapeDifference::GeomCount(
            found.geoms.len(),
            expected.geoms.len(),
        ));
    }
    for (i, (e, f)) in expected.geoms.iter().zip(&found.geoms).enumerate() {
        if e.kind != f.kind {
            return Some(ShapeDifference::Kind {
                index: i,
                found: f.kind,
                expected: e.kind,
            });
        }
        let size = e.size.iter().zip(&f.size).any(|(a, b)| (a - b).abs() > TOL);
        let place = (e.pose.translation.vector - f.pose.translation.vector).norm() > TOL
            || e.pose.rotation.angle_to(&f.pose.rotation) > 1e-3;
        let mesh = e.vertices.len() != f.vertices.len()
            || e.vertices
                .iter()
                .zip(f.vertices.iter())
                .any(|(a, b)| (a - b).norm() > TOL);
        if size || place || mesh {
            let place = |g: &ObjectGeom| g.pose.translation.vector.into();
            return Some(ShapeDifference::Geom {
                index: i,
                kind: f.kind,
                found: (f.size, place(f)),
                expected: (e.size, place(e)),
            });
        }
    }
    if (expected.centre - found.centre).norm() > TOL {
        return Some(ShapeDifference::Centre);
    }
    None
}
