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
    // The hint follows where most candidates died (the furthest stage first on a tie), and names the
    // candidates that reached the simulation as well, the nearest misses. `--fine` is suggested only to a
    // search whose grid is coarser than it.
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
    let fine = super::PlannerConfig::fine();
    let fine_already = config.azimuths_deg.len() >= fine.azimuths_deg.len()
        && config.rolls_deg.len() >= fine.rolls_deg.len()
        && config.spreads.len() >= fine.spreads.len();
    let try_fine = if fine_already { "" } else { "--fine, " };
    let tip_executed = format!(
        "{executed} candidates reached the simulation and failed there: try {try_fine}--min-robustness below \
         {}, or wider stability limits (--max-close-turn-deg, --max-lift-turn-deg, --max-lift-shift-mm; \
         --no-stability-check shows the grasps with their turns)",
        config.min_robustness
    );
    let tip_gws = if fine_already {
        format!(
            "{gws} candidates touched the object without force closure, on --fine's grid already: the hand \
             finds no opposing contacts on this shape (docs/objects.md: a part the hand can close around)"
        )
    } else {
        format!(
            "{gws} candidates touched the object without force closure: try --fine (a denser grid of approaches)"
        )
    };
    let tip_reach = format!(
        "{reach} candidates are out of the WAM's reach: move the object's nominal place (docs/objects.md)"
    );
    let tip_table = format!(
        "{table} candidates put the hand below the table: raise the object or allow approaches from above \
         (--elevation-deg)"
    );
    // In the order of the pipeline's stages, furthest first, so that a tie keeps the furthest.
    let stages = [
        (executed, tip_executed.clone()),
        (gws, tip_gws),
        (reach, tip_reach),
        (table, tip_table),
    ];
    let most = stages
        .iter()
        .enumerate()
        .filter(|(_, (n, _))| *n > 0)
        .max_by(|(i, (a, _)), (j, (b, _))| a.cmp(b).then(j.cmp(i)))
        .map(|(i, _)| i);
    if let Some(i) = most {
        tips.push(stages[i].1.clone());
        if i != 0 && executed > 0 {
            tips.push(tip_executed);
        }
    }
    if config.azimuth_range_deg.is_some() || config.elevation_range_deg.is_some() {
        tips.push("the approach filters (--azimuth-deg, --elevation-deg) leave few directions: widen them".into());
    }
    if tips.is_empty() && !fine_already {
        "try --fine".into()
    } else if tips.is_empty() {
        "the finer grid (--fine) was searched already: see docs/objects.md for what the planner needs of an \
         object"
            .into()
    } else {
        format!("try: {}", tips.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected(n: usize, reason: &'static str) -> Vec<Rejection> {
        (0..n)
            .map(|candidate| Rejection {
                candidate,
                approach: Approach {
                    target: [0.0; 3],
                    azimuth_deg: 0.0,
                    elevation_deg: 0.0,
                    roll_deg: 0.0,
                    spread: 0.0,
                    backoff: 0.0,
                },
                reason,
                detail: String::new(),
            })
            .collect()
    }

    #[test]
    fn the_hint_follows_where_most_died_and_never_suggests_fine_after_fine() {
        let object = crate::scene::objects::load_object_scene("cylinder").unwrap();
        let mut r = rejected(90, "open hand below the table");
        r.extend(rejected(5, "no force closure"));
        r.extend(rejected(2, "unstable in the hand"));
        let r = Rejections(r);
        let coarse = failure_hint(&object, &PlannerConfig::default(), &r);
        assert!(
            coarse.starts_with("try: 90 candidates put the hand below the table"),
            "{coarse}"
        );
        assert!(
            coarse.contains("2 candidates reached the simulation"),
            "{coarse}"
        );
        assert!(coarse.contains("--fine"), "{coarse}");
        let fine = failure_hint(&object, &PlannerConfig::fine(), &r);
        assert!(!fine.contains("--fine"), "{fine}");
        let gws = Rejections(rejected(40, "no force closure"));
        assert!(failure_hint(&object, &PlannerConfig::default(), &gws).contains("try --fine"));
        let after_fine = failure_hint(&object, &PlannerConfig::fine(), &gws);
        assert!(
            after_fine.contains("on --fine's grid already"),
            "{after_fine}"
        );
        let none = failure_hint(&object, &PlannerConfig::fine(), &Rejections::default());
        assert!(!none.starts_with("try --fine"), "{none}");
    }
}
