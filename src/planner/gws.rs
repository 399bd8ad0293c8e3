//! # Grasp wrench space and grasp quality
//!
//! The grasp-wrench-space (GWS) quality measures that GraspIt! uses to rank grasps
//! (Miller & Allen 2004), after Ferrari & Canny (1992): the ε quality (the radius of the largest
//! wrench-space ball, centred on the origin, that fits inside the GWS) and the GWS volume.
//!
//! ## The model
//!
//! A [`Contact`] is a hard-finger point contact with Coulomb friction μ at `p_i`, with the inward
//! unit normal `n_i` (pointing into the object). Its friction cone
//! `{ f : |f − (f·n_i) n_i| ≤ μ f·n_i }` is linearised by `m` edges (default
//! [`DEFAULT_CONE_EDGES`] = 8), each with *unit normal component*:
//!
//! ```text
//! f_ij = n_i + μ (cos θ_j t_i + sin θ_j b_i),   θ_j = 2π j / m,   j = 0 … m−1
//! ```
//!
//! where `(t_i, b_i = n_i × t_i)` is an orthonormal tangent basis (the first edge points along
//! [`Contact::tangent`] if given, else along a fixed axis-derived direction, see
//! [`Contact::tangent_basis`]). A frictionless contact (μ = 0) contributes the single force `n_i`.
//!
//! Each edge force gives the 6-D wrench, forces and torques made commensurate by a characteristic
//! length ρ (GraspIt! divides torques by the object's maximum radius about its centre of mass):
//!
//! ```text
//! w_ij = ( f_ij ,  (p_i − c) × f_ij / ρ )
//! ```
//!
//! with `c` the object's reference point (centre of mass); see [`WrenchFrame`].
//!
//! ## The grasp wrench space and its measures
//!
//! * [`WrenchNorm::L1`] (the default, and GraspIt!'s default "epsilon" and "volume" qualities):
//!   the GWS is the convex hull of the union `∪_i {w_ij}`, i.e. the wrenches reachable with a
//!   *total* normal force `Σ_i f_i·n_i ≤ 1` (Ferrari & Canny's `W_L1`).
//! * [`WrenchNorm::LInf`]: the convex hull of the Minkowski sum `⊕_i ({0} ∪ {w_ij})`, the wrenches
//!   reachable with every *individual* normal force `f_i·n_i ≤ 1` (Ferrari & Canny's `W_L∞`).
//!   The zero wrench is included in each summand because a finger may push with any force in
//!   `[0, 1]`; without it every point of the hull would have all normal forces exactly 1. The
//!   number of summed points, `Π_i (m_i + 1)`, grows exponentially and is capped by
//!   [`GwsConfig::max_minkowski_points`].
//!
//! The hull is computed in 6-D with Qhull (Barber et al. 1996) through the `qhull` crate, on the
//! wrench set scaled to unit max-coordinate. Each facet is a hyperplane `a·x + d = 0` with outward
//! unit normal `a` (so `d < 0` for facets that have the origin strictly on their inner side).
//! Qhull is run with, in turn, until one succeeds:
//!
//! 1. `Qt Q0` (no facet merging; only for ≤ 256 points): about 4× faster than the default in 6-D
//!    (≈1 ms against ≈4 ms for 32 wrenches), accepted only if every point is inside every facet
//!    (to 1e-9) and all facet simplices have one orientation;
//! 2. `Qt` with Qhull's default merging (`C-0`, and `Qx` in 5-D and up) — robust on the heavily
//!    coplanar point sets of symmetric grasps and of L∞ Minkowski sums;
//! 3. `QJ` (joggled input, perturbation ~1e-11 relative), for input Qhull's merging rejects.
//!
//! * **ε** (Ferrari–Canny Q1) `= min_facets (−d)`, the distance from the origin to the nearest
//!   facet, when the origin is strictly inside the hull (force closure); otherwise 0.
//! * **volume**: the 6-D volume of the hull, `|Σ_facets ± det[v_1 − q, …, v_6 − q]| / 6!` over the
//!   triangulated facets `(v_1 … v_6)` and an interior point `q` (the centroid of the wrenches),
//!   each term signed by the facet's orientation flag. The signs matter: `Qt` triangulates a
//!   merged (non-simplicial) facet by coning an apex over its ridges, and those cones overlap
//!   with opposite orientations — summing |det| over-counts (77.6 instead of 64 for the
//!   3⁶-point grid of [−1, 1]⁶).
//!
//! A wrench set whose affine hull has dimension < 6 (too few wrenches, frictionless contacts,
//! contacts whose normals all pass through `c`, …) has zero 6-D volume and cannot contain a 6-D
//! ball: it is reported as ε = 0, volume = 0, no force closure — without calling Qhull, whose
//! initial-simplex construction fails on flat input ("QH6154 initial simplex is flat"). The
//! affine rank is measured with an SVD of the centred wrench matrix (relative tolerance
//! [`RANK_TOLERANCE`]). If Qhull still fails on nearly flat input it is retried once with
//! joggled input (`QJ`); a second failure, or a panic inside the wrapper, is reported as
//! [`GwsError::Qhull`]. Non-finite inputs are rejected with [`GwsError::NonFinite`]. No input
//! makes this module panic.
//!
//! ## References
//! - C. Ferrari, J. Canny. *Planning optimal grasps.* ICRA 1992, pp. 2290–2295.
//!   doi:10.1109/ROBOT.1992.219918
//! - A. T. Miller, P. K. Allen. *GraspIt! A versatile simulator for robotic grasping.* IEEE Robotics
//!   & Automation Magazine 11(4):110–122, 2004. doi:10.1109/MRA.2004.1371616
//! - C. B. Barber, D. P. Dobkin, H. Huhdanpaa. *The Quickhull algorithm for convex hulls.* ACM
//!   Transactions on Mathematical Software 22(4):469–483, 1996. doi:10.1145/235815.235821
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::panic::{catch_unwind, AssertUnwindSafe};

use nalgebra::{DMatrix, Matrix6, Point3, Unit, Vector3, Vector6};
use qhull::Qh;
use thiserror::Error;

/// Default number of friction-cone edges per contact (GraspIt! uses 8).
pub const DEFAULT_CONE_EDGES: usize = 8;

/// Default cap on the number of points of the L∞ Minkowski sum.
pub(crate) const DEFAULT_MAX_MINKOWSKI_POINTS: usize = 20_000;

/// Relative tolerance on singular values (relative to the largest) below which a direction of the
/// centred wrench set counts as flat when measuring its affine rank.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Relative tolerance (relative to the largest wrench coordinate) that the origin's distance to every
/// facet must exceed for the origin to count as *strictly* inside the hull.
pub(crate) const INTERIOR_TOLERANCE: f64 = 1e-10;

/// 6! — the volume of a 6-simplex is |det| / 6!.
const FACTORIAL_6: f64 = 720.0;

/// Errors of the grasp-wrench-space computation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GwsError {
    /// A position, normal, tangent, friction coefficient or wrench is NaN or infinite.
    #[error("non-finite value in {0}")]
    NonFinite(&'static str),
    /// The friction coefficient is negative.
    #[error("friction coefficient must be >= 0, got {0}")]
    NegativeFriction(f64),
    /// A contact normal has (near) zero length.
    #[error("contact normal has zero length")]
    ZeroNormal,
    /// A contact's tangent reference is (nearly) parallel to its normal.
    #[error("contact tangent is parallel to the normal")]
    DegenerateTangent,
    /// The friction cone needs at least 3 edges to be a cone.
    #[error("friction cone needs at least 3 edges, got {0}")]
    TooFewConeEdges(usize),
    /// The torque length ρ must be finite and strictly positive.
    #[error("torque length must be finite and > 0, got {0}")]
    InvalidTorqueLength(f64),
    /// No surface points were given to derive the torque length from.
    #[error("no surface points to derive the torque length from")]
    NoSurfacePoints,
    /// The L∞ Minkowski sum would have too many points.
    #[error("L-infinity GWS needs {needed} Minkowski-sum points, more than the limit {limit}")]
    TooManyMinkowskiPoints {
        /// Points the Minkowski sum would have (saturating).
        needed: usize,
        /// The configured limit.
        limit: usize,
    },
    /// Qhull failed (also after joggling) or its wrapper panicked.
    #[error("qhull failed: {0}")]
    Qhull(String),
}

/// A hard-finger point contact with Coulomb friction, in the object frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Contact point in the object frame (metres).
    pub position: Point3<f64>,
    /// Unit contact normal, pointing *into* the object (the direction the finger pushes).
    pub normal: Unit<Vector3<f64>>,
    /// Coulomb friction coefficient μ ≥ 0.
    pub friction: f64,
    /// Optional direction of the first friction-cone edge's tangential part (projected onto the
    /// tangent plane). `None` picks a deterministic direction from the normal alone.
    pub tangent: Option<Vector3<f64>>,
}

impl Contact {
    /// A contact at `position` pushing along `normal` (normalised here) with friction `friction`.
    pub fn new(
        position: Point3<f64>,
        normal: Vector3<f64>,
        friction: f64,
    ) -> Result<Self, GwsError> {
        if !position.coords.iter().all(|x| x.is_finite()) {
            return Err(GwsError::NonFinite("contact position"));
        }
        let normal = unit_normal(&normal)?;
        check_friction(friction)?;
        Ok(Self {
            position,
            normal,
            friction,
            tangent: None,
        })
    }

    /// The same contact with the first friction-cone edge pointing along `tangent` (projected
    /// onto the tangent plane). Fixing the tangent makes the linearised cone rotate rigidly with
    /// the contact, so the quality is exactly invariant under rigid motions of the contact set.
    pub fn with_tangent(mut self, tangent: Vector3<f64>) -> Self {
        self.tangent = Some(tangent);
        self
    }

    /// The orthonormal tangent basis `(t, b)` with `b = n × t` used to linearise the cone.
    ///
    /// With no [`Contact::tangent`], `t` is the normalised `n × a` for the coordinate axis `a`
    /// least aligned with `n` (ties broken towards x, then y).
    pub fn tangent_basis(&self) -> Result<(Vector3<f64>, Vector3<f64>), GwsError> {
        let n = unit_normal(self.normal.as_ref())?;
        let t = match self.tangent {
            Some(r) => {
                if !r.iter().all(|x| x.is_finite()) {
                    return Err(GwsError::NonFinite("contact tangent"));
                }
                let projected = r - n.as_ref() * n.dot(&r);
                let len = projected.norm();
                if len <= 1e-9 * r.norm() || len == 0.0 {
                    return Err(GwsError::DegenerateTangent);
                }
                projected / len
            }
            None => {
                let a = n.iamin();
                let mut axis = Vector3::zeros();
                axis[a] = 1.0;
                n.cross(&axis).normalize()
            }
        };
        let b = n.cross(&t);
        Ok((t, b))
    }

    /// The linearised friction-cone edge forces `f_ij` (unit normal component); a single force
    /// `n` for a frictionless contact.
    pub fn cone_edges(&self, edges: usize) -> Result<Vec<Vector3<f64>>, GwsError> {
        if edges < 3 {
            return Err(GwsError::TooFewConeEdges(edges));
        }
        check_friction(self.friction)?;
        let n = unit_normal(self.normal.as_ref())?.into_inner();
        if self.friction == 0.0 {
            return Ok(vec![n]);
        }
        let (t, b) = self.tangent_basis()?;
        Ok((0..edges)
            .map(|j| {
                let theta = std::f64::consts::TAU * j as f64 / edges as f64;
                n + (t * theta.cos() + b * theta.sin()) * self.friction
            })
            .collect())
    }
}

/// Where torques are taken and how they are scaled: `τ = (p − centre) × f / torque_length`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchFrame {
    /// The object's reference point `c` (its centre of mass), object frame.
    pub centre: Point3<f64>,
    /// The characteristic length ρ > 0 dividing torques (GraspIt!: the object's maximum radius).
    pub torque_length: f64,
}

impl WrenchFrame {
    /// A frame with an explicit torque length.
    pub fn new(centre: Point3<f64>, torque_length: f64) -> Result<Self, GwsError> {
        let frame = Self {
            centre,
            torque_length,
        };
        frame.validate()?;
        Ok(frame)
    }

    /// A frame whose torque length is the maximum distance from `centre` to the object's
    /// `surface_points` (e.g. its mesh vertices) — GraspIt!'s "max radius".
    pub fn from_surface_points(
        centre: Point3<f64>,
        surface_points: &[Point3<f64>],
    ) -> Result<Self, GwsError> {
        if surface_points.is_empty() {
            return Err(GwsError::NoSurfacePoints);
        }
        let mut rho = 0.0_f64;
        for p in surface_points {
            let d = (p - centre).norm();
            if !d.is_finite() {
                return Err(GwsError::NonFinite("surface point"));
            }
            rho = rho.max(d);
        }
        Self::new(centre, rho)
    }

    fn validate(&self) -> Result<(), GwsError> {
        if !self.centre.coords.iter().all(|x| x.is_finite()) {
            return Err(GwsError::NonFinite("wrench frame centre"));
        }
        if !(self.torque_length.is_finite() && self.torque_length > 0.0) {
            return Err(GwsError::InvalidTorqueLength(self.torque_length));
        }
        Ok(())
    }

    /// The wrench `(f, (p − c) × f / ρ)` of force `f` applied at `p`.
    pub fn wrench(&self, p: &Point3<f64>, f: &Vector3<f64>) -> Vector6<f64> {
        let tau = (p - self.centre).cross(f) / self.torque_length;
        Vector6::new(f.x, f.y, f.z, tau.x, tau.y, tau.z)
    }
}

/// Which grasp wrench space to build from the contact wrenches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WrenchNorm {
    /// Convex hull of the union of all contact wrenches (total normal force ≤ 1); GraspIt!'s
    /// default.
    #[default]
    L1,
    /// Convex hull of the Minkowski sum of the per-contact sets `{0} ∪ {w_ij}` (each normal
    /// force ≤ 1).
    LInf,
}

/// Settings of the quality computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GwsConfig {
    /// Friction-cone edges per contact (≥ 3; even numbers make the hull grow monotonically
    /// with μ).
    pub cone_edges: usize,
    /// L1 (union) or L∞ (Minkowski sum) wrench space.
    pub norm: WrenchNorm,
    /// Upper bound on the number of L∞ Minkowski-sum points.
    pub max_minkowski_points: usize,
}

impl Default for GwsConfig {
    fn default() -> Self {
        Self {
            cone_edges: DEFAULT_CONE_EDGES,
            norm: WrenchNorm::L1,
            max_minkowski_points: DEFAULT_MAX_MINKOWSKI_POINTS,
        }
    }
}

/// The measures of the convex hull of a raw wrench set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HullQuality {
    /// Distance from the origin to the nearest hull facet if the origin is strictly inside,
    /// else 0.
    pub epsilon: f64,
    /// 6-D volume of the hull (0 if the wrench set is lower-dimensional).
    pub volume: f64,
    /// Whether the origin is strictly inside the hull.
    pub force_closure: bool,
    /// Dimension of the affine hull of the wrenches (0 … 6; 0 for an empty set).
    pub rank: usize,
    /// Number of (triangulated) hull facets; 0 when Qhull was not needed.
    pub n_facets: usize,
    /// Outward unit normal of the facet nearest the origin: the wrench direction in which the
    /// grasp is weakest (`None` when the set is lower-dimensional or empty).
    pub weakest_direction: Option<Vector6<f64>>,
}

impl HullQuality {
    fn flat(rank: usize) -> Self {
        Self {
            epsilon: 0.0,
            volume: 0.0,
            force_closure: false,
            rank,
            n_facets: 0,
            weakest_direction: None,
        }
    }
}

/// The quality of a grasp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraspQuality {
    /// Ferrari–Canny ε (0 without force closure).
    pub epsilon: f64,
    /// 6-D volume of the grasp wrench space.
    pub volume: f64,
    /// Whether the origin is strictly inside the grasp wrench space.
    pub force_closure: bool,
    /// Number of contacts.
    pub n_contacts: usize,
    /// Number of points handed to the hull (L1: cone edges over all contacts; L∞: Minkowski
    /// sums).
    pub n_wrenches: usize,
    /// Dimension of the affine hull of the wrench points.
    pub rank: usize,
    /// See [`HullQuality::weakest_direction`].
    pub weakest_direction: Option<Vector6<f64>>,
}

/// The per-contact wrench sets `{w_ij}` (one `Vec` per contact, in contact order).
pub fn contact_wrenches(
    contacts: &[Contact],
    frame: &WrenchFrame,
    cone_edges: usize,
) -> Result<Vec<Vec<Vector6<f64>>>, GwsError> {
    frame.validate()?;
    if cone_edges < 3 {
        return Err(GwsError::TooFewConeEdges(cone_edges));
    }
    contacts
        .iter()
        .map(|c| {
            if !c.position.coords.iter().all(|x| x.is_finite()) {
                return Err(GwsError::NonFinite("contact position"));
            }
            Ok(c.cone_edges(cone_edges)?
                .iter()
                .map(|f| frame.wrench(&c.position, f))
                .collect())
        })
        .collect()
}

/// The grasp quality (ε, volume, force closure) of `contacts` about `frame`.
pub fn grasp_quality(
    contacts: &[Contact],
    frame: &WrenchFrame,
    config: &GwsConfig,
) -> Result<GraspQuality, GwsError> {
    let sets = contact_wrenches(contacts, frame, config.cone_edges)?;
    let points = match config.norm {
        WrenchNorm::L1 => sets.concat(),
        WrenchNorm::LInf => minkowski_with_zero(&sets, config.max_minkowski_points)?,
    };
    let hull = quality_of_wrenches(&points)?;
    Ok(GraspQuality {
        epsilon: hull.epsilon,
        volume: hull.volume,
        force_closure: hull.force_closure,
        n_contacts: contacts.len(),
        n_wrenches: points.len(),
        rank: hull.rank,
        weakest_direction: hull.weakest_direction,
    })
}

/// The measures of the L∞ wrench space `conv(⊕_i ({0} ∪ sets[i]))` of raw per-contact sets.
pub fn quality_of_wrench_sets_linf(
    sets: &[Vec<Vector6<f64>>],
    max_points: usize,
) -> Result<HullQuality, GwsError> {
    quality_of_wrenches(&minkowski_with_zero(sets, max_points)?)
}

/// The Minkowski sum `⊕_i ({0} ∪ sets[i])`, without its all-zero choice when at least one set
/// is non-empty (it lies in the hull's interior or on it anyway).
fn minkowski_with_zero(
    sets: &[Vec<Vector6<f64>>],
    max_points: usize,
) -> Result<Vec<Vector6<f64>>, GwsError> {
    let needed = sets
        .iter()
        .try_fold(1usize, |acc, s| acc.checked_mul(s.len() + 1))
        .unwrap_or(usize::MAX);
    if needed > max_points {
        return Err(GwsError::TooManyMinkowskiPoints {
            needed,
            limit: max_points,
        });
    }
    let mut sums = vec![Vector6::zeros()];
    for set in sets {
        let mut next = Vec::with_capacity(sums.len() * (set.len() + 1));
        for s in &sums {
            next.push(*s);
            next.extend(set.iter().map(|w| s + w));
        }
        sums = next;
    }
    Ok(sums)
}

/// The ε quality, volume and force closure of the convex hull of a raw 6-D wrench set.
///
/// Lower-dimensional sets (including empty ones and sets of fewer than 7 points) give
/// `ε = 0, volume = 0, force_closure = false`; non-finite wrenches give
/// [`GwsError::NonFinite`]. The hull is computed on the set scaled to unit max-coordinate; the
/// volume is rescaled by `scale⁶`, which saturates to 0 or ∞ for absurd magnitudes
/// (|w| ≳ 1e51 or ≲ 1e-51).
pub fn quality_of_wrenches(wrenches: &[Vector6<f64>]) -> Result<HullQuality, GwsError> {
    if wrenches.iter().any(|w| !w.iter().all(|x| x.is_finite())) {
        return Err(GwsError::NonFinite("wrench"));
    }
    let rank = affine_rank(wrenches);
    if rank < 6 {
        return Ok(HullQuality::flat(rank));
    }
    // Work on the set scaled to max |coordinate| = 1 (Qhull's tolerances are relative anyway,
    // and this keeps determinants finite); ε scales by `scale`, the volume by `scale⁶`.
    let scale = wrenches.iter().map(|w| w.amax()).fold(0.0, f64::max);
    let unit: Vec<Vector6<f64>> = wrenches.iter().map(|w| w / scale).collect();
    let centroid = unit.iter().sum::<Vector6<f64>>() / unit.len() as f64;

    let facets = run_strategies(&unit, &centroid)?;

    let mut min_dist = f64::INFINITY;
    let mut weakest = None;
    for facet in &facets {
        // a·x + d = 0 with outward a: the origin's signed distance is d, inside ⇔ d < 0.
        let dist = -facet.offset;
        if dist < min_dist {
            min_dist = dist;
            weakest = Some(facet.normal);
        }
    }
    let signed_volume: f64 = facets.iter().map(|f| f.oriented_volume(&centroid)).sum();
    if !(min_dist.is_finite() && signed_volume.is_finite()) {
        return Err(GwsError::Qhull("non-finite facet data".into()));
    }
    let force_closure = min_dist > INTERIOR_TOLERANCE;
    Ok(HullQuality {
        epsilon: if force_closure { min_dist * scale } else { 0.0 },
        volume: signed_volume.abs() * scale.powi(6),
        force_closure,
        rank,
        n_facets: facets.len(),
        weakest_direction: weakest,
    })
}

/// Dimension of the affine hull of `points`: the number of singular values of the centred point
/// matrix above [`RANK_TOLERANCE`] times the largest (0 for an empty or single-point set, and
/// for sets containing non-finite coordinates, which the SVD cannot handle).
pub fn affine_rank(points: &[Vector6<f64>]) -> usize {
    if points.is_empty() || points.iter().any(|w| !w.iter().all(|x| x.is_finite())) {
        return 0;
    }
    let n = points.len() as f64;
    let mean = points.iter().sum::<Vector6<f64>>() / n;
    let m = DMatrix::from_fn(points.len(), 6, |r, c| points[r][c] - mean[c]);
    let sv = m.singular_values();
    let max = sv.max();
    if !(max.is_finite() && max > f64::MIN_POSITIVE) {
        return 0;
    }
    sv.iter().filter(|&&s| s > RANK_TOLERANCE * max).count()
}

/// One simplicial hull facet: outward unit normal, offset, and its 6 vertices.
struct HullFacet {
    normal: Vector6<f64>,
    offset: f64,
    top_orient: bool,
    vertices: Vec<Vector6<f64>>,
}

/// How Qhull is asked to handle round-off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Strategy {
    /// `Qt Q0`: no facet merging — about 4× faster in 6-D, but the output is only accepted after
    /// [`hull_is_valid`] confirms it.
    Unmerged,
    /// `Qt` with Qhull's default merging (`C-0`, `Qx` in 5-D and up).
    Merged,
    /// `QJ`: joggled input (perturbation ~1e-11 of the coordinates), simplicial output.
    Joggled,
}

/// Largest point set tried [`Strategy::Unmerged`] first (the check costs points × facets).
const UNMERGED_MAX_POINTS: usize = 256;

/// Tries [`Strategy::Unmerged`] (small sets), then [`Strategy::Merged`], then
/// [`Strategy::Joggled`]; the last error is returned if all fail.
fn run_strategies(
    points: &[Vector6<f64>],
    centroid: &Vector6<f64>,
) -> Result<Vec<HullFacet>, GwsError> {
    let mut last = GwsError::Qhull("no strategy tried".into());
    for strategy in [Strategy::Unmerged, Strategy::Merged, Strategy::Joggled] {
        if strategy == Strategy::Unmerged && points.len() > UNMERGED_MAX_POINTS {
            continue;
        }
        match hull_facets(points, strategy) {
            Ok(f) if f.is_empty() => last = GwsError::Qhull("hull has no facets".into()),
            Ok(f) if strategy == Strategy::Unmerged && !hull_is_valid(&f, points, centroid) => {
                last = GwsError::Qhull("unmerged hull failed the containment check".into());
            }
            Ok(f) => return Ok(f),
            Err(e) => last = e,
        }
    }
    Err(last)
}

/// Every facet has a unit normal, the centroid strictly inside, no point more than 1e-9
/// (unit-scaled coordinates) outside it, and all facet cones have the same orientation (an
/// unmerged hull is a simplicial complex, so nothing may overlap).
fn hull_is_valid(facets: &[HullFacet], points: &[Vector6<f64>], centroid: &Vector6<f64>) -> bool {
    let contained = facets.iter().all(|f| {
        (f.normal.norm() - 1.0).abs() < 1e-9
            && f.normal.dot(centroid) + f.offset < 0.0
            && points.iter().all(|p| f.normal.dot(p) + f.offset <= 1e-9)
    });
    if !contained {
        return false;
    }
    let terms: Vec<f64> = facets.iter().map(|f| f.oriented_volume(centroid)).collect();
    let big = terms.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    let tol = 1e-12 * big;
    terms.iter().all(|&t| t >= -tol) || terms.iter().all(|&t| t <= tol)
}

impl HullFacet {
    /// `± det[v_1 − q, …, v_6 − q] / 6!`, signed by Qhull's orientation flag. Qhull's `Qt` cones
    /// each merged (non-simplicial) facet from an apex over its ridges, and those cones overlap
    /// with opposite orientations: only the signed sum is the volume.
    fn oriented_volume(&self, q: &Vector6<f64>) -> f64 {
        let mut m = Matrix6::zeros();
        for (k, v) in self.vertices.iter().enumerate() {
            m.set_column(k, &(v - q));
        }
        let sign = if self.top_orient { 1.0 } else { -1.0 };
        sign * m.determinant() / FACTORIAL_6
    }
}

/// Runs Qhull with `strategy` and copies the facets out; catches wrapper panics.
fn hull_facets(points: &[Vector6<f64>], strategy: Strategy) -> Result<Vec<HullFacet>, GwsError> {
    let coords: Vec<f64> = points.iter().flat_map(|w| w.iter().copied()).collect();
    // `QJ` output is simplicial already (Qhull warns that `Qt` is redundant with it).
    let args: &[&str] = match strategy {
        Strategy::Joggled => &["QJ"],
        _ => &["Qt"],
    };
    let run = || -> Result<Vec<HullFacet>, GwsError> {
        let builder = Qh::builder()
            .capture_stdout(true)
            .capture_stderr(true)
            .qhull_args(args)
            .map_err(|e| GwsError::Qhull(e.to_string()))?;
        // `Q0` is not accepted as a command-line flag by the wrapper's option check, but the
        // equivalent setting is.
        let builder = if strategy == Strategy::Unmerged {
            builder.no_premerge(true)
        } else {
            builder
        };
        let qh = builder
            .build_managed(6, coords)
            .map_err(|e| GwsError::Qhull(summarise_error(&e.to_string())))?;
        let mut out = Vec::with_capacity(qh.num_facets());
        for f in qh.facets() {
            let normal = f
                .normal()
                .filter(|n| n.len() == 6)
                .ok_or_else(|| GwsError::Qhull("facet without normal".into()))?;
            let vertices: Vec<Vector6<f64>> = f
                .vertices()
                .map(|set| {
                    set.iter()
                        .filter_map(|v| v.point().filter(|p| p.len() == 6))
                        .map(Vector6::from_column_slice)
                        .collect()
                })
                .unwrap_or_default();
            if vertices.len() != 6 {
                return Err(GwsError::Qhull(format!(
                    "non-simplicial facet with {} vertices",
                    vertices.len()
                )));
            }
            out.push(HullFacet {
                normal: Vector6::from_column_slice(normal),
                offset: f.offset(),
                top_orient: f.top_orient(),
                vertices,
            });
        }
        Ok(out)
    };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(r) => r,
        Err(payload) => {
            let msg = payload
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "panic".into());
            Err(GwsError::Qhull(format!("qhull wrapper panicked: {msg}")))
        }
    }
}

fn summarise_error(s: &str) -> String {
    s.lines().take(3).collect::<Vec<_>>().join(" | ")
}

fn unit_normal(n: &Vector3<f64>) -> Result<Unit<Vector3<f64>>, GwsError> {
    if !n.iter().all(|x| x.is_finite()) {
        return Err(GwsError::NonFinite("contact normal"));
    }
    let len = n.norm();
    if len.is_nan() || len <= 1e-12 {
        return Err(GwsError::ZeroNormal);
    }
    Ok(Unit::new_unchecked(n / len))
}

fn check_friction(mu: f64) -> Result<(), GwsError> {
    if !mu.is_finite() {
        return Err(GwsError::NonFinite("friction coefficient"));
    }
    if mu < 0.0 {
        return Err(GwsError::NegativeFriction(mu));
    }
    Ok(())
}
