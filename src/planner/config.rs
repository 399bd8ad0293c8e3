//! # The planner's settings
//!
//! [`PlannerConfig`], every tunable of the grasp search ([`super::search`]) with its default and its checks,
//! and [`RankBy`], the quality that orders the grasps (GraspIt!'s ε or volume, Miller & Allen 2004; or the
//! robustness to small object offsets).

use serde::{Deserialize, Serialize};

use super::candidates::SidePass;
use super::capture::CaptureConfig;
use super::contacts::{ProbeConfig, MAX_FLEX};
use super::gws::GwsConfig;
use super::stability::StabilityLimits;
use super::PlanError;
use crate::config::ConfigError;
use crate::grasp::policy::Timing;

/// Which quality orders the grasps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RankBy {
    /// Ferrari–Canny ε first, volume breaks ties (GraspIt!'s default).
    #[default]
    Epsilon,
    /// GWS volume first, ε breaks ties (the measure of the paper's Fig. 7).
    Volume,
    /// The robustness fraction first (the share of the robustness check's object offsets at which the
    /// initial policy succeeds), then ε and volume: [`ROBUSTNESS_POOL`] × `top` grasps are vetted in ε order
    /// and the most robust `top` of them are kept.
    Robustness,
    /// The capture rate first (the share of draws from the session's uncertainty at which the initial
    /// policy picks the object up, [`super::capture`]), then ε and volume: [`ROBUSTNESS_POOL`] × `top`
    /// grasps are vetted in ε order and the `top` that capture most often are kept. Needs the validation.
    Capture,
}

/// With [`RankBy::Robustness`], how many times `top` grasps are vetted (in ε order) before the most robust
/// `top` of them are kept.
pub const ROBUSTNESS_POOL: usize = 3;

/// All tunables of the planner.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannerConfig {
    /// Azimuths of the approach direction about world z, degrees (0 = world +x, away from the robot).
    pub azimuths_deg: Vec<f64>,
    /// Downward elevations of the approach direction, degrees (0 horizontal, 90 from above).
    pub elevations_deg: Vec<f64>,
    /// Rolls of the palm about the approach direction, degrees.
    pub rolls_deg: Vec<f64>,
    /// Finger spreads, rad (0 … π).
    pub spreads: Vec<f64>,
    /// Standoffs added to the approach-to-contact pose, m (0 = touching).
    pub backoffs: Vec<f64>,
    /// Spacing of extra target points along each geom's longest axis, m (0 = centres only).
    pub target_spacing: f64,
    /// How many grasps to return (≥ 1).
    pub top: usize,
    /// Clearance of the preshape's fingers from the object, m.
    pub preshape_margin: f64,
    /// Flexion added to the contact posture in the commanded grasp posture, rad.
    pub squeeze: f64,
    /// Two grasps with the same spread closer than this (m) and [`Self::min_separation_deg`] are duplicates.
    pub min_separation: f64,
    /// See [`Self::min_separation`], degrees.
    pub min_separation_deg: f64,
    /// Contacts needed at the closed grasp.
    pub min_contacts: usize,
    /// The ordering quality.
    pub rank_by: RankBy,
    /// Roll out the initial policy of each accepted grasp (object at its nominal pose) and require success.
    pub validate: bool,
    /// With [`Self::validate`], also require that the roll-out lifts the object (the paper's criterion is the
    /// 3 mm one only, so this is off by default).
    pub require_lift: bool,
    /// With [`Self::validate`], the robustness check's object offsets, m: each is applied once along and once
    /// across the approach direction (projected on the table), so 2 × len roll-outs per grasp.
    pub robustness_offsets: Vec<f64>,
    /// With [`Self::validate`], the smallest robustness fraction (of the offsets at which the initial policy
    /// still succeeds) that a grasp needs to be kept; 0 keeps every grasp and only reports the fraction.
    pub min_robustness: f64,
    /// With [`Self::validate`], reject grasps whose object turns or slides in the hand
    /// ([`super::stability`]); the measurements are reported either way.
    pub check_stability: bool,
    /// The stability check's thresholds.
    pub stability: StabilityLimits,
    /// Only approaches whose azimuth lies in this range (degrees, inclusive) are tried; the approach from
    /// above has azimuth 0.
    pub azimuth_range_deg: Option<(f64, f64)>,
    /// Only approaches whose elevation lies in this range (degrees, inclusive) are tried.
    pub elevation_range_deg: Option<(f64, f64)>,
    /// Timing of the initial policy (reach start, closing time) used for the preshape sweep, the reference
    /// and the validation.
    pub timing: Timing,
    /// The contact probe's tolerances.
    pub probe: ProbeConfig,
    /// The wrench-space settings.
    pub gws: GwsConfig,
    /// With [`RankBy::Capture`], the capture check's uncertainty, draws and DMP.
    pub capture: CaptureConfig,
    /// Also aim at the object's upper surface above each target point ([`super::candidates::targets`]);
    /// off in the grid, on in the side pass.
    pub surface_targets: bool,
    /// Close each finger only as far as the hand stays clear of the table top
    /// ([`super::contacts::HandProbe::close_until`]); off in the grid, on in the side pass.
    pub fingers_stop_at_table: bool,
    /// When the grid accepts nothing, the second pass from above and oblique over the object's upper
    /// surface with standoffs that clear the table ([`SidePass`]); `None` turns it off.
    pub side_pass: Option<SidePass>,
}

impl Default for PlannerConfig {
    /// Horizontal and tilted approaches from the robot's side within ±60° of world +x (every 20°), plus from
    /// above; rolls every 90°; spreads 0 and π/2; standoffs 0, 1 and 2 cm; top 5; preshape margin 1 cm;
    /// robustness offsets ±0.5 and ±1 cm along and across the approach, of which a grasp must survive
    /// [`DEFAULT_MIN_ROBUSTNESS`].
    fn default() -> Self {
        PlannerConfig {
            azimuths_deg: vec![-60.0, -40.0, -20.0, 0.0, 20.0, 40.0, 60.0],
            elevations_deg: vec![0.0, 30.0, 60.0, 90.0],
            rolls_deg: vec![0.0, 90.0, 180.0, 270.0],
            spreads: vec![0.0, std::f64::consts::FRAC_PI_2],
            backoffs: vec![0.0, 0.01, 0.02],
            target_spacing: 0.04,
            top: 5,
            preshape_margin: 0.01,
            squeeze: 0.6,
            min_separation: 0.01,
            min_separation_deg: 15.0,
            min_contacts: 3,
            rank_by: RankBy::Epsilon,
            validate: true,
            require_lift: false,
            robustness_offsets: vec![-0.01, -0.005, 0.005, 0.01],
            min_robustness: DEFAULT_MIN_ROBUSTNESS,
            check_stability: true,
            stability: StabilityLimits::default(),
            azimuth_range_deg: None,
            elevation_range_deg: None,
            timing: Timing::default(),
            probe: ProbeConfig::default(),
            gws: GwsConfig::default(),
            capture: CaptureConfig::default(),
            surface_targets: false,
            fingers_stop_at_table: false,
            side_pass: Some(SidePass::default()),
        }
    }
}

impl PlannerConfig {
    /// The (azimuth, elevation) pairs of the grid inside the approach filters, degrees: every azimuth for
    /// each elevation below 90°, and azimuth 0 alone for the approach from above.
    pub fn approach_directions(&self) -> Vec<(f64, f64)> {
        let inside =
            |v: f64, r: Option<(f64, f64)>| r.is_none_or(|(a, b)| a - 1e-9 <= v && v <= b + 1e-9);
        let mut out = Vec::new();
        for &el in &self.elevations_deg {
            let azimuths: &[f64] = if el >= 89.999 {
                &[0.0]
            } else {
                &self.azimuths_deg
            };
            for &az in azimuths {
                if inside(az, self.azimuth_range_deg) && inside(el, self.elevation_range_deg) {
                    out.push((az, el));
                }
            }
        }
        out
    }

    /// A finer search: azimuths every 15°, rolls every 45°, spreads 0, π/4 and π/2 (about 4× the candidates
    /// of the default, 15–35 s per object on 2 cores instead of 3–10 s). It finds slightly better grasps
    /// (e.g. on the cylinder a power grasp at the centre with spread π/4, ε 0.175 against 0.160).
    pub fn fine() -> PlannerConfig {
        PlannerConfig {
            azimuths_deg: (-4..=4).map(|k| 15.0 * k as f64).collect(),
            rolls_deg: (0..8).map(|k| 45.0 * k as f64).collect(),
            spreads: vec![
                0.0,
                std::f64::consts::FRAC_PI_4,
                std::f64::consts::FRAC_PI_2,
            ],
            ..PlannerConfig::default()
        }
    }

    /// Checks every field.
    pub fn check(&self) -> Result<(), PlanError> {
        let bad = |m: String| Err(PlanError::InvalidConfig(ConfigError::rule(m)));
        if self.top == 0 {
            return bad("top must be at least 1 (how many grasps to return)".into());
        }
        for (name, list) in [
            ("azimuths_deg", &self.azimuths_deg),
            ("elevations_deg", &self.elevations_deg),
            ("rolls_deg", &self.rolls_deg),
            ("spreads", &self.spreads),
            ("backoffs", &self.backoffs),
        ] {
            if list.is_empty() {
                return bad(format!("{name} is empty"));
            }
            if list.iter().any(|v| !v.is_finite()) {
                return bad(format!("{name} holds a non-finite value"));
            }
        }
        if self
            .elevations_deg
            .iter()
            .any(|e| !(-30.0..=90.0).contains(e))
        {
            return bad("elevations_deg must lie in [-30, 90]".into());
        }
        if self
            .spreads
            .iter()
            .any(|s| !(0.0..=std::f64::consts::PI).contains(s))
        {
            return bad("spreads must lie in [0, π]".into());
        }
        if self.backoffs.iter().any(|b| !(0.0..=0.1).contains(b)) {
            return bad("backoffs must lie in [0, 0.1] m".into());
        }
        for (name, v, hi) in [
            ("preshape_margin", self.preshape_margin, 0.05),
            ("squeeze", self.squeeze, MAX_FLEX),
            ("min_separation", self.min_separation, 1.0),
            ("target_spacing", self.target_spacing, 1.0),
            ("min_separation_deg", self.min_separation_deg, 180.0),
        ] {
            if !(v.is_finite() && (0.0..=hi).contains(&v)) {
                return bad(format!("{name} = {v}: expected a number in [0, {hi}]"));
            }
        }
        let p = &self.probe;
        for (name, v) in [
            ("probe.touch_tolerance", p.touch_tolerance),
            ("probe.sensing_range", p.sensing_range),
            ("probe.approach_step", p.approach_step),
            ("probe.flex_step", p.flex_step),
        ] {
            if !(v.is_finite() && v > 0.0 && v < 0.5) {
                return bad(format!(
                    "{name} = {v}: expected a positive number below 0.5"
                ));
            }
        }
        if !(p.table_clearance.is_finite() && p.table_clearance >= 0.0) {
            return bad("probe.table_clearance must be >= 0".into());
        }
        if self
            .robustness_offsets
            .iter()
            .any(|d| !(d.is_finite() && d.abs() <= 0.1))
        {
            return bad("robustness_offsets must be finite offsets within ±0.1 m".into());
        }
        if !(self.min_robustness.is_finite() && (0.0..=1.0).contains(&self.min_robustness)) {
            return bad(format!(
                "min_robustness = {}: expected a fraction in [0, 1]",
                self.min_robustness
            ));
        }
        if self.min_robustness > 0.0 && self.validate && self.robustness_offsets.is_empty() {
            return bad("min_robustness > 0 needs at least one robustness offset".into());
        }
        if p.sensing_range < self.preshape_margin {
            return bad("probe.sensing_range must be at least preshape_margin".into());
        }
        for (name, range, lo, hi) in [
            ("azimuth", self.azimuth_range_deg, -180.0, 180.0),
            ("elevation", self.elevation_range_deg, -30.0, 90.0),
        ] {
            if let Some((a, b)) = range {
                if !(a.is_finite() && b.is_finite() && lo <= a && a <= b && b <= hi) {
                    return bad(format!(
                        "{name} range {a},{b}: expected MIN,MAX with {lo} <= MIN <= MAX <= {hi} degrees"
                    ));
                }
            }
        }
        if self.azimuth_range_deg.is_some() || self.elevation_range_deg.is_some() {
            let kept = self.approach_directions().len();
            if kept == 0 {
                return bad(format!(
                    "no approach direction of the grid lies in the azimuth/elevation ranges (azimuths {:?}, \
                     elevations {:?} degrees)",
                    self.azimuths_deg, self.elevations_deg
                ));
            }
        }
        if self.rank_by == RankBy::Capture {
            if !self.validate {
                return bad("rank_by = capture needs the validation roll-outs (validate)".into());
            }
            self.capture.check()?;
        }
        self.stability.check()?;
        Ok(self.timing.check()?)
    }
}

/// The default [`PlannerConfig::min_robustness`]: a grasp must survive at least 5 of the 8 default offsets.
pub const DEFAULT_MIN_ROBUSTNESS: f64 = 0.6;
