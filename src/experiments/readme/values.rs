//! The inline values of the prose (`<!-- value:NAME -->…<!-- /value -->`, see [`super::super::analyse`]) and
//! the generated tables that state the protocol and the run times: every number the prose of
//! results/README.md, README.md and docs/status.md gives, from the committed files.
//!
//! A value is named `EXPERIMENT.what`; it is computed only when the experiment's folder exists.

use std::path::Path;

use crate::experiments::claims::*;
use crate::experiments::common::{read_csv, Result};
use crate::experiments::record::{Resolved, RunRecord};

/// The protocol of every experiment under `root`, from its `config.resolved.toml`: the hand's gate, where
/// the reach starts, and the grasp. Fig. 4–6 and the finger swap analyse Fig. 3's sessions.
pub(super) fn protocol_table(root: &Path) -> Result<String> {
    let default = crate::grasp::policy::Timing::default();
    let mut s = String::from(
        "| experiment | sessions | the hand's forcing terms gated by | the reach starts |\n|---|---|---|---|\n",
    );
    for (name, dir) in crate::experiments::registry::experiment_folders(root) {
        let resolved: Resolved<toml::Value> = Resolved::read(&dir)?;
        let (learn, whose) = match resolved.config.get("learn") {
            Some(l) => (Some(l.clone()), "its own".to_string()),
            None => match resolved
                .learning
                .as_ref()
                .and_then(|_| toml_learning(&dir).ok().flatten())
            {
                Some(l) => (Some(l), "Fig. 3's".to_string()),
                None => (None, "its own, on the task's defaults".to_string()),
            },
        };
        let get = |path: &[&str]| -> Option<toml::Value> {
            let mut v = learn.clone()?;
            for k in path {
                v = v.get(k)?.clone();
            }
            Some(v)
        };
        let num = |path: &[&str], d: f64| {
            get(path)
                .and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64)))
                .unwrap_or(d)
        };
        let gate = match get(&["dmp", "gating", "kind"]).and_then(|v| v.as_str().map(String::from))
        {
            Some(k) if k == "sigmoid" => {
                let dims = get(&["dmp", "gated_dims"])
                    .and_then(|v| v.as_array().map(|a| a.len()))
                    .map_or("every dimension".to_string(), |n| {
                        if n == 4 {
                            "the hand (its 4 dimensions); the palm the phase".to_string()
                        } else {
                            format!("{n} dimensions")
                        }
                    });
                format!(
                    "a sigmoid in time (centre {} T, steepness {}) on {dims}",
                    num(&["dmp", "gating", "centre"], f64::NAN),
                    num(&["dmp", "gating", "steepness"], f64::NAN)
                )
            }
            _ => "the phase (every dimension)".to_string(),
        };
        let back = num(&["timing", "approach_distance"], default.approach_distance);
        let side = num(&["timing", "approach_lateral"], default.approach_lateral);
        let up = num(&["timing", "approach_height"], default.approach_height);
        let start = if side == 0.0 {
            format!(
                "{:.0} cm straight behind, {:.0} cm above",
                back * 100.0,
                up * 100.0
            )
        } else {
            format!(
                "{:.0} cm behind, {:.0} cm beside, {:.0} cm above",
                back * 100.0,
                side * 100.0,
                up * 100.0
            )
        };
        s.push_str(&format!("| {name} | {whose} | {gate} | {start} |\n"));
    }
    Ok(s)
}

/// The `[learning.learn]` table of an experiment that analyses Fig. 3's sessions.
fn toml_learning(dir: &Path) -> Result<Option<toml::Value>> {
    let text = std::fs::read_to_string(dir.join("config.resolved.toml"))
        .map_err(|e| crate::experiments::common::io(&dir.join("config.resolved.toml"), e))?;
    let v: toml::Value = toml::from_str(&text).map_err(|e| {
        crate::experiments::common::ExperimentError::BadResult {
            path: dir.join("config.resolved.toml"),
            message: e.to_string(),
        }
    })?;
    Ok(v.get("learning").and_then(|l| l.get("learn")).cloned())
}

/// The wall time of every experiment's last run (`run.toml`) and how many sessions it reused.
pub(super) fn runtime_table(root: &Path) -> Result<String> {
    let mut s = String::from(
        "| experiment | wall time of its last run | sessions reused |\n|---|---|---|\n",
    );
    let mut total = 0.0;
    for (name, dir) in crate::experiments::registry::experiment_folders(root) {
        let run = RunRecord::read(&dir)?;
        total += run.wall_time_s;
        s.push_str(&format!(
            "| {name} | {} s | {} |\n",
            thousands(run.wall_time_s.round() as usize),
            run.reused_sessions
        ));
    }
    s.push_str(&format!(
        "| sum of these runs (made at different times, not one run) | {} s ({:.0} min) | |\n",
        thousands(total.round() as usize),
        total / 60.0
    ));
    Ok(s)
}

/// Every inline value, by name, for the experiment folders under `root` that exist.
pub(crate) fn values(root: &Path) -> Result<Vec<(String, String)>> {
    let mut v: Vec<(String, String)> = Vec::new();
    let mut put = |k: &str, x: String| v.push((k.to_string(), x));
    let has = |name: &str| root.join(name).join("config.resolved.toml").is_file();
    if has("fig3") {
        use crate::experiments::fig3::{Config, FreshRow};
        let dir = root.join("fig3");
        let resolved = Resolved::<Config>::read(&dir)?;
        let fresh: Vec<FreshRow> = read_csv(&dir.join("fresh.csv"))?;
        let means = |policy: &str| -> Vec<f64> {
            resolved
                .config
                .alphas_deg
                .iter()
                .map(|&a| {
                    let x: Vec<f64> = fresh
                        .iter()
                        .filter(|r| r.alpha_deg == a && r.policy == policy)
                        .map(|r| r.success_rate)
                        .collect();
                    x.iter().sum::<f64>() / x.len().max(1) as f64
                })
                .collect()
        };
        for policy in ["initial", "learned"] {
            let m = means(policy);
            let (lo, hi) = m
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            put(
                &format!("fig3.fresh_{policy}"),
                m.iter()
                    .map(|x| format!("{x:.2}"))
                    .collect::<Vec<_>>()
                    .join(" / "),
            );
            put(
                &format!("fig3.fresh_{policy}_range"),
                format!("{lo:.2}–{hi:.2}"),
            );
        }
        put("fig3.seeds", resolved.seeds.len().to_string());
    }
    if has("fig5") {
        use crate::experiments::fig5::SpanSummaryRow;
        use crate::stats::mean;
        let rows: Vec<SpanSummaryRow> = read_csv(&root.join("fig5").join("span_summary.csv"))?;
        let of = |f: fn(&SpanSummaryRow) -> f64| mean(&rows.iter().map(f).collect::<Vec<_>>());
        put("fig5.span", format!("{:+.1} %", of(|r| r.increase_pct)));
        put(
            "fig5.span_half",
            format!("{:+.1} %", of(|r| r.increase_half_pct)),
        );
    }
    if has("fig6") {
        let row = crate::experiments::fig6::claim::fig6_row(&root.join("fig6"))?;
        // "learned 11 / 5 / 11 of 19 per seed, initial …"
        let learned = row[2]
            .strip_prefix("learned ")
            .and_then(|r| r.split(" of ").next())
            .unwrap_or("?")
            .to_string();
        put("fig6.good_per_seed", learned);
    }
    if has("table1") {
        let (column, p) = crate::experiments::table1::claim::table1_column(&root.join("table1"))?;
        put("table1.column", column);
        put("table1.p", p);
    }
    if has("fig7") {
        use crate::experiments::fig7::{CorrelationRow, GraspRow};
        let dir = root.join("fig7");
        let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
        let high = grasps
            .iter()
            .filter(|g| g.fresh_final_success >= 0.85 - 1e-12)
            .count();
        put("fig7.high_fresh", format!("{high} of {}", grasps.len()));
        let corr: Vec<CorrelationRow> = read_csv(&dir.join("correlations.csv"))?;
        for success in ["initial", "final"] {
            if let Some(c) = corr
                .iter()
                .find(|c| c.quality == "volume" && c.success == success)
            {
                put(
                    &format!("fig7.rho_volume_{success}"),
                    format!("ρ = {:.2}, {}", c.spearman_rho, p_text(c.p)),
                );
            }
        }
        let (mut rollouts, mut faults, mut held, mut sessions, mut total) = (0, 0, 0, 0, 0);
        for s in sessions_named(&dir, "")? {
            let rows: Vec<crate::session::EvaluationRow> = read_csv(&s.join("evaluation.csv"))?;
            total += 1;
            rollouts += rows.len();
            let lift: Vec<_> = rows
                .iter()
                .filter(|r| r.fault.starts_with("lift"))
                .collect();
            faults += lift.len();
            held += lift.iter().filter(|r| r.success).count();
            sessions += usize::from(!lift.is_empty());
        }
        put("fig7.sessions", total.to_string());
        put("fig7.evaluation_rollouts", thousands(rollouts));
        put("fig7.lift_faults", thousands(faults));
        put("fig7.lift_fault_successes", thousands(held));
        put("fig7.lift_fault_sessions", sessions.to_string());
    }
    if has("optimizers") {
        put(
            "optimizers.verdict",
            crate::experiments::optimizers::claim::optimizers_row(&root.join("optimizers"))?[4]
                .clone(),
        );
    }
    if has("uncertainty") {
        put(
            "uncertainty.verdict",
            crate::experiments::uncertainty::claim::uncertainty_row(&root.join("uncertainty"))?[4]
                .clone(),
        );
    }
    if has("objects") {
        use crate::experiments::objects::{compare, ResultRow, TrialRow};
        let dir = root.join("objects");
        let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
        let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
        let resolved =
            crate::experiments::record::Resolved::<crate::experiments::objects::Config>::read(
                &dir,
            )?;
        let config = &resolved.config;
        let criterion = config.criterion();
        let c = compare(&results, &trials, criterion);
        put(
            "objects.enough",
            format!(
                "{} of {}",
                c.iter().filter(|r| r.learned_enough()).count(),
                c.len()
            ),
        );
        objects_values(&c, &results, &trials, &mut put);
        window_values(config, &c, &trials, criterion, &mut put);
        if crate::experiments::objects::has_selected(&results) {
            let seeds = &resolved.seeds;
            let sel = crate::experiments::objects::compare_after(
                &results, &trials, criterion, "selected",
            );
            selected_values(&dir, seeds, &sel, criterion, &mut put)?;
        }
    }
    let banana = root
        .join("records")
        .join("banana-reach")
        .join("summary.csv");
    if banana.is_file() {
        banana_values(&read_csv(&banana)?, &mut put);
    }
    Ok(v)
}

/// One place of `scripts/banana_reach.sh`'s `summary.csv`: the banana moved `nearer_cm` towards the robot,
/// the fingertip pinches the hand closes on it and how many of them the WAM reaches.
#[derive(Debug, serde::Deserialize)]
struct BananaReachRow {
    nearer_cm: u32,
    poses: usize,
    force_closure: usize,
    lowest_contact_mm_median: f64,
    standoff_cm_min: f64,
    standoff_cm_max: f64,
    reach_grasp: usize,
    reach_grasp_lift: usize,
    reach_all: usize,
}

/// Why the banana gets no grasp (issue 36), from `results/records/banana-reach/summary.csv`: its pinches
/// at the benchmark's place (the row `nearer_cm` 0), their standoffs and contact height, how many the WAM
/// reaches there (at the grasp, at the grasp and the lift's top, at all three), and from how much nearer
/// one is reachable at the grasp, the reach's start and the lift.
fn banana_values(rows: &[BananaReachRow], put: &mut impl FnMut(&str, String)) {
    let Some(here) = rows.iter().find(|r| r.nearer_cm == 0) else {
        return;
    };
    put(
        "banana.pinches",
        format!("{} of {}", here.force_closure, thousands(here.poses)),
    );
    put(
        "banana.pinch_standoffs",
        format!("{:.1}–{:.1} cm", here.standoff_cm_min, here.standoff_cm_max),
    );
    put(
        "banana.pinch_contact",
        format!("{:.0} mm", here.lowest_contact_mm_median),
    );
    put("banana.reach_grasp", here.reach_grasp.to_string());
    put("banana.reach_grasp_lift", here.reach_grasp_lift.to_string());
    put("banana.reach_all", here.reach_all.to_string());
    put(
        "banana.reachable_from",
        rows.iter()
            .filter(|r| r.reach_all > 0)
            .map(|r| r.nearer_cm)
            .min()
            .map_or("nowhere tried".to_string(), |n| format!("{n} cm")),
    );
}

/// The object benchmark's values for the policies the sessions handed over: how many end high, their mean,
/// those below their start, and how many sessions kept their initial policy.
fn selected_values(
    dir: &std::path::Path,
    seeds: &[u64],
    sel: &[crate::experiments::objects::ObjectResult],
    criterion: crate::grasp::SuccessCriterion,
    put: &mut impl FnMut(&str, String),
) -> Result<()> {
    use crate::experiments::objects::{kept_initial, GOOD_END};
    put(
        "objects.selected_good",
        format!(
            "{} of {}",
            sel.iter().filter(|r| r.learned >= GOOD_END - 1e-12).count(),
            sel.len()
        ),
    );
    put(
        "objects.selected_mean",
        format!(
            "{:.2}",
            crate::stats::mean(&sel.iter().map(|r| r.learned).collect::<Vec<_>>())
        ),
    );
    let below: Vec<String> = sel
        .iter()
        .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
        .map(object_change)
        .collect();
    put("objects.selected_below", list_or_none(below));
    let mut kept = Vec::new();
    let mut total = 0;
    for r in sel {
        let n = kept_initial(dir, &r.object, seeds, criterion)?;
        total += n;
        if n > 0 {
            kept.push(format!("{} {n} of {}", r.object, seeds.len()));
        }
    }
    put(
        "objects.kept_initial",
        format!("{total} of {}", sel.len() * seeds.len()),
    );
    put("objects.kept_initial_which", list_or_none(kept));
    Ok(())
}

/// An object's change, initial → after, as the prose states it.
fn object_change(r: &crate::experiments::objects::ObjectResult) -> String {
    format!("{} {:.2} → {:.2}", r.object, r.initial, r.learned)
}

/// A list as the prose states it: comma-separated, or "none".
fn list_or_none(v: Vec<String>) -> String {
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

/// The object benchmark's prose values: how many objects end high, the mean end, those below their start,
/// those short of the end and the cylinder's case, on the criterion learned for; and the other criterion's
/// drops.
fn objects_values(
    c: &[crate::experiments::objects::ObjectResult],
    results: &[crate::experiments::objects::ResultRow],
    trials: &[crate::experiments::objects::TrialRow],
    put: &mut impl FnMut(&str, String),
) {
    use crate::experiments::objects::{compare, GOOD_END};
    use crate::grasp::SuccessCriterion;
    let change = object_change;
    let list = list_or_none;
    put("objects.count", c.len().to_string());
    put(
        "objects.good",
        format!(
            "{} of {}",
            c.iter().filter(|r| r.learned >= GOOD_END - 1e-12).count(),
            c.len()
        ),
    );
    put(
        "objects.mean_learned",
        format!(
            "{:.2}",
            crate::stats::mean(&c.iter().map(|r| r.learned).collect::<Vec<_>>())
        ),
    );
    put(
        "objects.mean_initial",
        format!(
            "{:.2}",
            crate::stats::mean(&c.iter().map(|r| r.initial).collect::<Vec<_>>())
        ),
    );
    put(
        "objects.below",
        list(
            c.iter()
                .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
                .map(change)
                .collect(),
        ),
    );
    put(
        "objects.short",
        list(
            c.iter()
                .filter(|r| r.learned < GOOD_END - 1e-12)
                .map(change)
                .collect(),
        ),
    );
    if let Some(r) = c.iter().find(|r| r.object == "cylinder") {
        put(
            "objects.cylinder",
            format!("{:.2} → {:.2}", r.initial, r.learned),
        );
    }
    // The 3 mm criterion beside pick-up: the objects whose 3 mm rate fell significantly while learning for
    // pick-up.
    let planned = compare(results, trials, SuccessCriterion::Planned);
    put(
        "objects.planned_below",
        list(
            planned
                .iter()
                .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
                .map(change)
                .collect(),
        ),
    );
}

/// The capture windows of the objects short of [`crate::experiments::objects::GOOD_END`], initial → learned
/// (`objects/summary.md`, "Capture windows"), and the width the benchmark's σ needs.
fn window_values(
    config: &crate::experiments::objects::Config,
    c: &[crate::experiments::objects::ObjectResult],
    trials: &[crate::experiments::objects::TrialRow],
    criterion: crate::grasp::SuccessCriterion,
    put: &mut impl FnMut(&str, String),
) {
    use crate::experiments::objects::{window_for_good_end, windows, GOOD_END};
    let short: Vec<&str> = c
        .iter()
        .filter(|r| r.learned < GOOD_END - 1e-12)
        .map(|r| r.object.as_str())
        .collect();
    let all = windows(config, trials, &short, criterion);
    let width = |object: &str, policy: &str| {
        all.iter()
            .find(|w| w.object == object && w.policy == policy)
            .map_or((0.0, 0.0), |w| {
                (w.window.map_or(0.0, |w| w.width()), w.ceiling)
            })
    };
    put(
        "objects.short_windows",
        list_or_none(
            short
                .iter()
                .map(|o| {
                    let (i, _) = width(o, "initial");
                    let (l, ceiling) = width(o, "learned");
                    format!("{o} {i:.1} → {l:.1} cm (ceiling {ceiling:.2})")
                })
                .collect(),
        ),
    );
    put(
        "objects.window_needed",
        format!("{:.1} cm", window_for_good_end(config)),
    );
}

#[cfg(test)]
mod tests {
    use super::{change_text, ordering_text, thousands};

    #[test]
    fn ties_are_printed_as_ties() {
        assert_eq!(
            ordering_text(&[52.0 / 60.0, 52.0 / 60.0, 55.0 / 60.0]),
            "0.87 = 0.87 < 0.92"
        );
        assert_eq!(ordering_text(&[0.4, 0.6, 0.8]), "0.40 < 0.60 < 0.80");
        // Different, but alike at two decimals: three.
        assert_eq!(ordering_text(&[0.866, 0.870, 0.9]), "0.866 < 0.870 < 0.900");
        assert_eq!(ordering_text(&[0.9, 0.5]), "0.90 > 0.50");
    }

    #[test]
    fn changes_are_rounded_after_the_comparison() {
        assert_eq!(change_text(0.1467, 0.15), "+0.147");
        assert_eq!(change_text(0.152, 0.15), "+0.15");
        assert_eq!(change_text(0.27, 0.15), "+0.27");
        assert_eq!(change_text(-0.01, 0.15), "-0.01");
    }

    #[test]
    fn thousands_are_spaced() {
        assert_eq!(thousands(30300), "30 300");
        assert_eq!(thousands(890), "890");
        assert_eq!(thousands(1180), "1 180");
    }
}
