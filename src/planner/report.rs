//! The account of a planner run: the grasps it accepted and, for every other candidate, the filter that
//! dropped it ([`Rejections`], `rejections.csv`), with a hint of what to try when none passed.

use std::collections::BTreeMap;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::candidates::Approach;
use super::config::PlannerConfig;
use super::search::PlannedGrasp;
use crate::scene::objects::ObjectScene;

/// One candidate (an approach line at one standoff) that the planner did not keep, and why.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rejection {
    /// The candidate's index: approach line × standoffs + standoff, in the order the grid is generated.
    pub candidate: usize,
    /// The candidate's pose parameters.
    pub approach: Approach,
    /// The filter that rejected it (a fixed phrase, the key of the summary).
    pub reason: &'static str,
    /// What the filter measured, where it measured something (e.g. how far the object turned).
    pub detail: String,
}

/// Why candidates were dropped: one row per candidate, for `rejections.csv`, the error message and the
/// summary that `plan` prints.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct Rejections(pub Vec<Rejection>);

impl Rejections {
    pub(super) fn add(&mut self, candidate: usize, approach: &Approach, reason: &'static str) {
        self.add_detail(candidate, approach, reason, String::new());
    }
    pub(super) fn add_detail(
        &mut self,
        candidate: usize,
        approach: &Approach,
        reason: &'static str,
        detail: String,
    ) {
        self.0.push(Rejection {
            candidate,
            approach: *approach,
            reason,
            detail,
        });
    }
    /// How many candidates each reason rejected, by reason.
    pub fn counts(&self) -> BTreeMap<&'static str, usize> {
        let mut m = BTreeMap::new();
        for r in &self.0 {
            *m.entry(r.reason).or_insert(0) += 1;
        }
        m
    }
    /// "N candidates; rejected: reason: n, …".
    pub fn summary(&self, total: usize) -> String {
        let parts: Vec<String> = self
            .counts()
            .iter()
            .map(|(k, v)| format!("{k}: {v}"))
            .collect();
        format!("{total} candidates; rejected: {}", parts.join(", "))
    }
}

/// What a planner run produced: the accepted grasps and an account of every other candidate.
#[derive(Debug, Clone)]
pub struct PlanReport {
    /// The accepted grasps, ranked (rank 1 first).
    pub grasps: Vec<PlannedGrasp>,
    /// Every candidate that was not accepted, with its reason (`not examined` for the ones after the
    /// search had its `top` grasps); `grasps.len() + rejections.0.len()` is [`PlanReport::candidates`].
    pub rejections: Rejections,
    /// How many candidates the grid made (approach lines × standoffs).
    pub candidates: usize,
}

impl PlanReport {
    /// One line: candidates, accepted, and the count of each rejection reason.
    pub fn summary(&self) -> String {
        let parts: Vec<String> = self
            .rejections
            .counts()
            .iter()
            .map(|(k, v)| format!("{k} {v}"))
            .collect();
        format!(
            "{} candidates: {} accepted; {}",
            self.candidates,
            self.grasps.len(),
            parts.join(", ")
        )
    }
}

/// What to try when no candidate passed, from the object's size and the filter that rejected the most.
pub(super) fn failure_hint(
    object: &ObjectScene,
    config: &PlannerConfig,
    rejections: &Rejections,
) -> String {
    // The BarrettHand closes on objects up to about 20 cm across (F3 opposite F1/F2 at 10 cm apart on
    // 14 cm fingers, barrett.md); the narrowest horizontal width is what a side grasp must span.
    let points = object.shape.surface_points();
    let width = |dir: Vector3<f64>| {
        let (lo, hi) = points.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
            let v = p.coords.dot(&dir);
            (lo.min(v), hi.max(v))
        });
        hi - lo
    };
    let narrowest = (0..36)
        .map(|k| {
            let t = (k as f64 * 5.0).to_radians();
            width(Vector3::new(t.cos(), t.sin(), 0.0))
        })
        .fold(f64::MAX, f64::min);
    let height = width(Vector3::z());
    let mut tips = Vec::new();
    if narrowest > 0.20 {
        tips.push(format!(
            "the object is {:.0} cm wide at its narrowest, wider than the hand's span of about 20 cm: grasp a \
             narrower part or scale the object",
            narrowest * 100.0
        ));
    } else if narrowest < 0.015 && height < 0.015 {
        tips.push(
            "the object is thinner than 1.5 cm: the fingers cannot find force closure on it".into(),
        );
    }
    // The hint follows the furthest stage any candidate reached: execution in simulation, then the grasp
    // wrench space, then the geometry of the approach.
    let counts = rejections.counts();
    let count = |reasons: &[&str]| -> usize {
        reasons
            .iter()
            .map(|r| counts.get(r).copied().unwrap_or(0))
            .sum()
    };
    let executed = count(&[
        "nominal roll-out fails",
        "knife-edge: fails at small object offsets",
        "unstable in the hand",
    ]);
    let gws = count(&[
        "no force closure",
        "too few contacts",
        "approach misses the object",
    ]);
    let reach = count(&["out of the arm's reach"]);
    let table = count(&["open hand below the table", "closed hand below the table"]);
    if executed > 0 {
        tips.push(format!(
            "{executed} candidates reached the simulation and failed there: try --fine, --min-robustness below \
             {}, or wider stability limits (--max-close-turn-deg, --max-lift-turn-deg, --max-lift-shift-mm; \
             --no-stability-check shows the grasps with their turns)",
            config.min_robustness
        ));
    } else if gws > 0 {
        tips.push(format!(
            "{gws} candidates touched the object without force closure: try --fine (a denser grid of approaches)"
        ));
    } else if reach >= table && reach > 0 {
        tips.push(format!(
            "{reach} candidates are out of the WAM's reach: move the object's nominal place (docs/objects.md)"
        ));
    } else if table > 0 {
        tips.push(format!(
            "{table} candidates put the hand below the table: raise the object or allow approaches from above \
             (--elevation-deg)"
        ));
    }
    if config.azimuth_range_deg.is_some() || config.elevation_range_deg.is_some() {
        tips.push("the approach filters (--azimuth-deg, --elevation-deg) leave few directions: widen them".into());
    }
    if tips.is_empty() {
        "try --fine".into()
    } else {
        format!("try: {}", tips.join("; "))
    }
}
