//! # Beyond the paper: an object benchmark
//!
//! The paper learns on a cylinder and on two non-convex objects (Stulp et al. 2011, Sec. V-E, Fig. 7).
//! This experiment asks the question a researcher asks next: does the method hold on objects of one's own?
//! Each object of `experiments/objects.toml` (the paper's cylinder with the planner's grasp, the H and the
//! T, and everyday shapes: a box, a bottle, a mug, a flat box, a ball on a stand, a bottle given as a mesh)
//! is planned once ([`super::plans`]); every session learns from the planner's best grasp at the paper's
//! α = 45°, σ 5 × 0.5 cm; the initial and the learned policy of each session are then evaluated on the same
//! `fresh_positions` new draws from that Gaussian (a paired design: McNemar per object, Holm over objects).
//!
//! Writes:
//! - `plans/<object>/`: the plan (the files of `pi2grasp plan`, and `plan.toml`);
//! - `learning_curves.csv` (`object,seed,update,rollouts,success_rate,lift_success_rate,skipped_updates`);
//! - `objects.csv` (`object,seed,policy,trials,success_rate,lift_success_rate`, policy ∈ `initial`,
//!   `learned`);
//! - `fresh.csv` (`object,seed,policy,index,dx_cm,dy_cm,success,lift,fault`): every fresh trial;
//! - `grasps.csv` (`object,azimuth_deg,elevation_deg,roll_deg,epsilon,robustness,robustness_failed,
//!   validation_lift,close_turn_deg,lift_turn_deg,lift_shift_mm`): each object's planned first grasp;
//! - `grasps.png`: each object's first grasp closed on it (rendered), when OpenGL is there;
//! - `learning_curves.png`: one panel per object.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::ConfigError;
use crate::grasp::{SuccessCriterion, UncertaintySpec};
use crate::planner::search::PlannerConfig;

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result, Scale};
use super::curves::{curve_lines, success_panel};
use super::record::Resolved;
use super::sessions::Declared;
use super::sessions::{fresh_trials, FreshTrial};
use super::uncertainty::p_short as p_text;
use crate::charts::{stacked_line_charts, LinePanel};
use crate::grasp::RotatedGaussian;
use crate::session::selection::Choice;
use crate::session::LearnConfig;
use crate::stats::holm;

/// The files this experiment writes (besides `plans/`).
pub(crate) const FILES: &[&str] = &[
    "learning_curves.csv",
    "learning_curves.png",
    "objects.csv",
    "fresh.csv",
    "grasps.csv",
    "grasps.png",
];

/// The gain that counts as learning (in success rate, over seeds and fresh positions).
pub const GAIN: f64 = 0.15;
/// The end that counts as good whatever the gain.
pub const GOOD_END: f64 = 0.85;
/// How far a learned mean may fall below its initial one and still count as not going backwards.
pub const BACKWARDS: f64 = 0.03;

fn default_capture_trials() -> usize {
    crate::planner::capture::DEFAULT_CAPTURE_TRIALS
}

/// `experiments/objects.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The objects (shipped names such as `box`, or MJCF paths, as `learn --object` takes them).
    pub objects: Vec<String>,
    /// Orientation of the uncertainty's major axis, degrees.
    pub alpha_deg: f64,
    /// Standard deviation along the major axis, cm.
    pub sigma_major_cm: f64,
    /// Standard deviation along the minor axis, cm.
    pub sigma_minor_cm: f64,
    /// New draws on which the initial and the learned policy of each session are evaluated.
    pub fresh_positions: usize,
    /// Under `success = "pickup"`, the capture check's draws per grasp ([`PlannerConfig::capture`]).
    #[serde(default = "default_capture_trials")]
    pub capture_trials: usize,
    /// The scale of every session.
    pub scale: Scale,
    /// Session settings that differ from the task's defaults (a partial `pi2grasp learn --config` table).
    /// The benchmark does not start from `protocol.toml` (see `experiments/objects.toml`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<LearnConfig>,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        super::common::check_learn(&self.learn)?;
        let (key, list) = ("objects", &self.objects);
        if list.is_empty() || list.len() > 32 {
            return Err(ConfigError::range(
                key,
                format!("{} entries", list.len()),
                "1 to 32 objects",
            ));
        }
        let mut names = Vec::new();
        for o in list {
            crate::scene::objects::resolve_object(o)
                .map_err(|e| ConfigError::rule(e.to_string()).within(key))?;
            let name = crate::scene::objects::object_name(Path::new(o));
            if names.contains(&name) {
                return Err(ConfigError::rule(format!(
                    "{key}: two objects are named '{name}' (their plans and sessions would share folders)"
                )));
            }
            names.push(name);
        }
        super::common::check_gaussian(self.alpha_deg, self.sigma_major_cm, self.sigma_minor_cm)?;
        super::common::check_counts(&[("fresh_positions", self.fresh_positions)], 1..=100_000)?;
        super::common::check_scale(&self.scale)
    }
}

impl Config {
    /// The session of `object` with `seed`, learning from the first grasp of `grasp_file`.
    pub fn learn_config(&self, object: &str, grasp_file: &Path, seed: u64) -> LearnConfig {
        LearnConfig {
            object: object.to_owned(),
            grasp: Some(grasp_file.to_path_buf()),
            grasp_rank: Some(1),
            uncertainty: UncertaintySpec::gaussian(
                self.alpha_deg,
                self.sigma_major_cm,
                self.sigma_minor_cm,
            ),
            ..self
                .scale
                .learn_config_from(self.learn.clone().unwrap_or_default(), seed)
        }
    }

    /// The planner's settings for the objects: the defaults under the paper's criterion; under `pickup`
    /// those a `learn --object` session plans with (only grasps that lift, ranked by capture under the
    /// benchmark's Gaussian, with `capture_trials` draws).
    pub fn planner(&self) -> PlannerConfig {
        let learn = self.learn.clone().unwrap_or_default();
        if learn.success == SuccessCriterion::Planned {
            return PlannerConfig::default();
        }
        let mut planner = crate::session::session_planner(&LearnConfig {
            uncertainty: UncertaintySpec::gaussian(
                self.alpha_deg,
                self.sigma_major_cm,
                self.sigma_minor_cm,
            ),
            ..learn
        });
        planner.capture.trials = self.capture_trials;
        planner
    }

    /// What the sessions learn for (the `[learn]` table's `success`; the paper's by default).
    pub fn criterion(&self) -> SuccessCriterion {
        self.learn
            .as_ref()
            .map_or(SuccessCriterion::Planned, |l| l.success)
    }

    /// Roll-outs of the whole experiment with `n_seeds` seeds (for progress).
    pub fn cost(&self, n_seeds: usize) -> u64 {
        (self.objects.len() * n_seeds) as u64
            * (self.scale.rollouts_per_session() + 2 * self.fresh_positions as u64)
    }
}

/// A session's folder name.
pub fn key(object: &str, seed: u64) -> String {
    format!(
        "{}_seed_{seed}",
        crate::scene::objects::object_name(Path::new(object))
    )
}

csv_row! {
    /// One row of `learning_curves.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct CurveCsvRow {
        /// The object.
        pub object: String => Text,
        /// Seed.
        pub seed: u64 => Count,
        /// Updates applied.
        pub update: usize => Count,
        /// Cumulative exploration roll-outs.
        pub rollouts: usize => Count,
        /// Noise-free evaluation success rate on the session's E positions.
        pub success_rate: f64 => Rate,
        /// Evaluation: object held through the lift.
        pub lift_success_rate: f64 => Rate,
        /// Updates skipped so far (every exploration roll-out of the update had the same cost).
        pub skipped_updates: usize => Count,
    }
}

csv_row! {
    /// One row of `objects.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct ResultRow {
        /// The object.
        pub object: String => Text,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial` or `learned`.
        pub policy: String => Text,
        /// Fresh positions.
        pub trials: usize => Count,
        /// Success rate (3 mm criterion).
        pub success_rate: f64 => Rate,
        /// Lift success rate.
        pub lift_success_rate: f64 => Rate,
    }
}

csv_row! {
    /// One row of `fresh.csv`.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct TrialRow {
        /// The object.
        pub object: String => Text,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial` or `learned`.
        pub policy: String => Text,
        /// Index of the fresh draw (the same draws for both policies of a session).
        pub index: usize => Count,
        /// Offset along world x, cm.
        pub dx_cm: f64 => Real,
        /// Offset along world y, cm.
        pub dy_cm: f64 => Real,
        /// The 3 mm verdict.
        pub success: bool => Bool,
        /// Held through the lift.
        pub lift: bool => Bool,
        /// Why the roll-out faulted, if it did.
        pub fault: String => Text,
    }
}

impl TrialRow {
    /// The trial's verdict by `criterion`: held through the lift under pickup, the 3 mm one under planned.
    pub fn verdict(&self, criterion: SuccessCriterion) -> bool {
        match criterion {
            SuccessCriterion::Planned => self.success,
            SuccessCriterion::Pickup => self.lift,
        }
    }
}

csv_row! {
    /// One row of `grasps.csv`: an object's planned first grasp.
    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
    pub struct GraspRow {
        /// The object.
        pub object: String => Text,
        /// Approach azimuth, degrees.
        pub azimuth_deg: f64 => Real,
        /// Approach elevation, degrees.
        pub elevation_deg: f64 => Real,
        /// Roll about the approach, degrees.
        pub roll_deg: f64 => Real,
        /// GWS ε.
        pub epsilon: f64 => NonNeg,
        /// Fraction of the robustness offsets at which the grasp succeeds.
        pub robustness: f64 => RateOrNaN,
        /// The robustness offsets that failed.
        pub robustness_failed: String => Text,
        /// Whether the planner's own lift check held.
        pub validation_lift: bool => Bool,
        /// How far the object turned in the closing hand, degrees.
        pub close_turn_deg: f64 => NonNegOrNaN,
        /// How far it turned in the hand during the lift, degrees.
        pub lift_turn_deg: f64 => NonNegOrNaN,
        /// How far it moved in the hand during the lift, mm.
        pub lift_shift_mm: f64 => NonNegOrNaN,
    }
}

/// The row of the planner's `grasps.csv` for one grasp, as the columns this experiment reads.
#[derive(Debug, Deserialize)]
struct PlanCsvRow {
    rank: usize,
    epsilon: f64,
    robustness: Option<f64>,
    azimuth_deg: f64,
    elevation_deg: f64,
    roll_deg: f64,
    validation_lift: Option<bool>,
    robustness_failed: String,
    close_turn_deg: Option<f64>,
    lift_turn_deg: Option<f64>,
    lift_shift_mm: Option<f64>,
}

/// The first grasp of a plan folder's `grasps.csv`.
fn first_grasp(object: &str, plan_dir: &Path) -> Result<GraspRow> {
    let path = plan_dir.join("grasps.csv");
    let rows: Vec<PlanCsvRow> = read_csv(&path)?;
    let r = rows
        .into_iter()
        .find(|r| r.rank == 1)
        .ok_or_else(|| ExperimentError::BadResult {
            path: path.clone(),
            message: "no grasp of rank 1".into(),
        })?;
    Ok(GraspRow {
        object: object.to_owned(),
        azimuth_deg: r.azimuth_deg,
        elevation_deg: r.elevation_deg,
        roll_deg: r.roll_deg,
        epsilon: r.epsilon,
        robustness: r.robustness.unwrap_or(f64::NAN),
        robustness_failed: r.robustness_failed,
        validation_lift: r.validation_lift.unwrap_or(false),
        close_turn_deg: r.close_turn_deg.unwrap_or(f64::NAN),
        lift_turn_deg: r.lift_turn_deg.unwrap_or(f64::NAN),
        lift_shift_mm: r.lift_shift_mm.unwrap_or(f64::NAN),
    })
}

pub(crate) fn run(ctx: &Ctx, config: &Config) -> Result<Vec<String>> {
    let seeds = &ctx.opts.seeds;
    ctx.progress.set_total(config.cost(seeds.len()));
    let dist = RotatedGaussian::new(
        config.sigma_major_cm / 100.0,
        config.sigma_minor_cm / 100.0,
        config.alpha_deg.to_radians(),
    )?;
    let (mut curves, mut results, mut trials, mut grasps) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut pictured = Vec::new();
    let mut notes = Vec::new();
    let declared = Declared::of(sessions_of(config, &ctx.dir, seeds));
    for object in &config.objects {
        ctx.check_stop()?;
        ctx.progress.note(&format!("planning {object}"));
        super::plans::ensure_plan(&ctx.dir, object, &config.planner())?;
        grasps.push(first_grasp(
            object,
            &super::plans::plan_dir(&ctx.dir, object),
        )?);
        for &seed in seeds {
            let s = declared.obtain(ctx, &key(object, seed), &[])?;
            curves.extend(s.rows.iter().map(|r| CurveCsvRow {
                object: object.clone(),
                seed,
                update: r.update,
                rollouts: r.rollouts,
                success_rate: r.success_rate,
                lift_success_rate: r.lift_success_rate,
                skipped_updates: r.skipped_updates,
            }));
            let mut fresh = fresh_trials(ctx, &s, dist, config.fresh_positions, seed, object)?;
            // The policy the session handed over is one of its two ends: its trials are that end's.
            if let Some(choice) = s.selected {
                let from = match choice {
                    Choice::Final => "learned",
                    Choice::Initial => "initial",
                };
                let copies: Vec<_> = fresh
                    .iter()
                    .filter(|t| t.policy == from)
                    .map(|t| FreshTrial {
                        policy: "selected",
                        ..t.clone()
                    })
                    .collect();
                fresh.extend(copies);
            }
            for name in ["initial", "learned", "selected"] {
                let out: Vec<_> = fresh
                    .iter()
                    .filter(|t| t.policy == name)
                    .map(|t| t.outcome.clone())
                    .collect();
                if out.is_empty() {
                    continue;
                }
                let (success_rate, lift_success_rate) = super::sessions::rates(&out);
                results.push(ResultRow {
                    object: object.clone(),
                    seed,
                    policy: name.into(),
                    trials: out.len(),
                    success_rate,
                    lift_success_rate,
                });
            }
            trials.extend(fresh.iter().map(|t| TrialRow {
                object: object.clone(),
                seed,
                policy: t.policy.into(),
                index: t.index,
                dx_cm: t.offset.dx * 100.0,
                dy_cm: t.offset.dy * 100.0,
                success: t.outcome.success,
                lift: t.outcome.lift,
                fault: crate::grasp::Fault::text_of(&t.outcome.fault),
            }));
            if Some(&seed) == seeds.first() {
                let scene = super::sessions::session_scene(&s.config)?;
                pictured.push((object.clone(), scene, s.initial.grasp.clone()));
            }
        }
    }
    write_csv(&ctx.dir.join("learning_curves.csv"), &curves)?;
    write_csv(&ctx.dir.join("objects.csv"), &results)?;
    write_csv(&ctx.dir.join("fresh.csv"), &trials)?;
    write_csv(&ctx.dir.join("grasps.csv"), &grasps)?;
    // Each object's first grasp, closed on it: drawn now, while the scenes are at hand (OpenGL may be missing).
    let picture = ctx.dir.join("grasps.png");
    let rows: Vec<(String, &crate::scene::Scene, &crate::grasp::GraspDefinition)> = pictured
        .iter()
        .map(|(o, scene, g)| (format!("{o}: the planner's first grasp"), scene, g))
        .collect();
    let close = LearnConfig::default().timing.duration / 2.0;
    match crate::render::draw_grasp_rows(
        &picture,
        "objects: each object's first grasp",
        &rows,
        close,
    ) {
        Ok(()) => {}
        Err(e) => {
            if picture.exists() {
                std::fs::remove_file(&picture).map_err(|err| super::common::io(&picture, err))?;
            }
            notes.push(format!("grasps.png was not drawn: {e}"));
        }
    }
    Ok(notes)
}

/// An object's paired comparison over seeds and fresh positions.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectResult {
    /// The object.
    pub object: String,
    /// Mean initial success rate over seeds.
    pub initial: f64,
    /// Mean learned success rate over seeds.
    pub learned: f64,
    /// Trials only the initial policy grasped.
    pub only_initial: u64,
    /// Trials only the learned policy grasped.
    pub only_learned: u64,
    /// McNemar's exact two-sided p.
    pub p: f64,
    /// Holm-corrected over the objects.
    pub p_holm: f64,
    /// The per-seed paired t-test's two-sided p (NaN with fewer than two seeds).
    pub p_seeds: f64,
}

impl ObjectResult {
    /// Whether it learned: gained at least [`GAIN`] or ended at [`GOOD_END`] or more.
    pub fn learned_enough(&self) -> bool {
        self.learned - self.initial >= GAIN - 1e-12 || self.learned >= GOOD_END - 1e-12
    }

    /// Whether its learned mean is below its initial one by more than [`BACKWARDS`].
    pub fn backwards(&self) -> bool {
        self.learned < self.initial - BACKWARDS - 1e-12
    }
}

/// Per object (in file order): the means over seeds and McNemar on the paired fresh trials, by `criterion`
/// (the 3 mm `success`, or the pick-up `lift`), with the per-seed test beside it: the learned (final)
/// policy against the initial one.
pub fn compare(
    results: &[ResultRow],
    trials: &[TrialRow],
    criterion: SuccessCriterion,
) -> Vec<ObjectResult> {
    compare_after(results, trials, criterion, "learned")
}

/// What the benchmark's targets are judged on, from [`compare`]'s results: how many objects end at
/// [`GOOD_END`] or more, the mean end, and the objects significantly below their start after Holm.
pub(crate) struct Targets<'a> {
    /// Objects ending ≥ [`GOOD_END`].
    pub good: usize,
    /// Mean of the ends (NaN for no object).
    pub mean: f64,
    /// Objects below their start with Holm's p < 0.05.
    pub below: Vec<&'a str>,
}

impl<'a> Targets<'a> {
    /// The targets' numbers of `results`.
    pub fn of(results: &'a [ObjectResult]) -> Self {
        Targets {
            good: results
                .iter()
                .filter(|r| r.learned >= GOOD_END - 1e-12)
                .count(),
            mean: crate::stats::mean(&results.iter().map(|r| r.learned).collect::<Vec<_>>()),
            below: results
                .iter()
                .filter(|r| r.learned < r.initial && r.p_holm < 0.05)
                .map(|r| r.object.as_str())
                .collect(),
        }
    }
}

/// Whether the rows hold the policies the sessions handed over (`selected`, [`LearnConfig::select_draws`]).
pub(crate) fn has_selected(results: &[ResultRow]) -> bool {
    results.iter().any(|r| r.policy == "selected")
}

/// [`compare`] with `after` (`learned`, or `selected`: the policy each session handed over) in the place
/// of the learned policy; [`ObjectResult::learned`] is then its rate.
pub(crate) fn compare_after<'a>(
    results: &[ResultRow],
    trials: &[TrialRow],
    criterion: SuccessCriterion,
    after: &'a str,
) -> Vec<ObjectResult> {
    let rate_of = |r: &ResultRow| match criterion {
        SuccessCriterion::Planned => r.success_rate,
        SuccessCriterion::Pickup => r.lift_success_rate,
    };
    let verdict_of = |t: &TrialRow| t.verdict(criterion);
    let mut objects: Vec<&str> = Vec::new();
    for r in results {
        if !objects.contains(&r.object.as_str()) {
            objects.push(&r.object);
        }
    }
    let mean = |o: &str, policy: &str| {
        let v: Vec<f64> = results
            .iter()
            .filter(|r| r.object == o && r.policy == policy)
            .map(rate_of)
            .collect();
        v.iter().sum::<f64>() / v.len().max(1) as f64
    };
    // Per seed: the learned rate minus the initial one, by a paired t-test over the seeds (the seed is the
    // unit the policies are independent in; the pooled McNemar treats every trial as one).
    let per_seed = |o: &str| {
        let of = |policy: &str| -> Vec<(u64, f64)> {
            results
                .iter()
                .filter(|r| r.object == o && r.policy == policy)
                .map(|r| (r.seed, rate_of(r)))
                .collect()
        };
        let (a, b): (Vec<f64>, Vec<f64>) = of("initial")
            .into_iter()
            .filter_map(|(s, i)| {
                of(after)
                    .into_iter()
                    .find(|(t, _)| *t == s)
                    .map(|(_, l)| (i, l))
            })
            .unzip();
        if a.len() >= 2 {
            crate::stats::paired_t_test(&b, &a).p
        } else {
            f64::NAN
        }
    };
    let mut out: Vec<ObjectResult> = objects
        .iter()
        .map(|&o| {
            let of = |policy: &'a str| {
                trials
                    .iter()
                    .filter(move |t| t.object == o && t.policy == policy)
            };
            let pairs = of("initial").filter_map(|t| {
                of(after)
                    .find(|u| u.seed == t.seed && u.index == t.index)
                    .map(|u| (verdict_of(t), verdict_of(u)))
            });
            let (b, c, p) = crate::stats::mcnemar(pairs);
            ObjectResult {
                object: o.to_owned(),
                initial: mean(o, "initial"),
                learned: mean(o, after),
                only_initial: b,
                only_learned: c,
                p,
                p_holm: f64::NAN,
                p_seeds: per_seed(o),
            }
        })
        .collect();
    let adjusted = holm(&out.iter().map(|r| r.p).collect::<Vec<_>>());
    for (r, h) in out.iter_mut().zip(adjusted) {
        r.p_holm = h;
    }
    out
}

/// What a session's files say about how it learned: the palm goal's move in the table plane, initial to
/// learned, cm (from `policy_initial.json`, `policy_final.json`), and the mean success of its exploration
/// roll-outs over the updates by the criterion learned for (`learning_curve.csv`: the pick-up rate under
/// `pickup`, NaN for a session written before its exploration's pick-up rate was recorded).
fn session_diagnosis(dir: &Path, object: &str, seed: u64, pickup: bool) -> Result<(f64, f64)> {
    let session = dir.join("sessions").join(key(object, seed));
    let read = |name: &str| -> Result<crate::grasp::GraspPolicy> {
        let path = session.join(name);
        let text = crate::report::read_text_limited(&path, crate::report::TEXT_LIMIT)
            .map_err(|e| super::common::io(&path, e))?;
        crate::grasp::GraspPolicy::from_json(&text).map_err(|e| ExperimentError::BadResult {
            path,
            message: e.to_string(),
        })
    };
    let (a, b) = (read("policy_initial.json")?, read("policy_final.json")?);
    let (ga, gb) = (a.dmp.goal(), b.dmp.goal());
    let moved = ((gb[0] - ga[0]).powi(2) + (gb[1] - ga[1]).powi(2)).sqrt() * 100.0;
    let rows: Vec<crate::session::CurveRow> = read_csv(&session.join("learning_curve.csv"))?;
    let expl: Vec<f64> = rows
        .iter()
        .filter_map(|r| {
            if pickup {
                r.exploration_lift_rate()
            } else {
                r.exploration_success_rate
            }
        })
        .collect();
    let mean = if expl.is_empty() {
        f64::NAN
    } else {
        expl.iter().sum::<f64>() / expl.len() as f64
    };
    Ok((moved, mean))
}

/// How many of `object`'s sessions handed over their initial policy (their `validation.csv` chose it).
pub(crate) fn kept_initial(
    dir: &Path,
    object: &str,
    seeds: &[u64],
    criterion: SuccessCriterion,
) -> Result<usize> {
    let mut n = 0;
    for &seed in seeds {
        let session = dir.join("sessions").join(key(object, seed));
        let choice = crate::session::selection::read_choice(&session, criterion).map_err(|e| {
            ExperimentError::BadResult {
                path: session.clone(),
                message: e.to_string(),
            }
        })?;
        n += usize::from(choice == Choice::Initial);
    }
    Ok(n)
}

/// The summary's part on the policies the sessions handed over (`selected`).
fn selected_lines(
    dir: &Path,
    seeds: &[u64],
    results: &[ResultRow],
    trials: &[TrialRow],
    criterion: SuccessCriterion,
) -> Result<Vec<String>> {
    let selected = compare_after(results, trials, criterion, "selected");
    let mut lines = vec![
        String::new(),
        "## Handed over: each session's `policy_selected.json`".into(),
        String::new(),
        "The final policy, unless on the session's held-out draws (`validation.csv`, a stream of their own, \
         not the fresh positions below) it succeeds less often than the initial one; then the initial one."
            .into(),
        String::new(),
        "| object | initial | handed over | kept initial (sessions) | only initial / only handed over | McNemar p | \
         Holm p |"
            .into(),
        "|---|---|---|---|---|---|---|".into(),
    ];
    let mut kept_total = 0;
    for r in &selected {
        let kept = kept_initial(dir, &r.object, seeds, criterion)?;
        kept_total += kept;
        lines.push(format!(
            "| {} | {:.2} | {:.2} | {kept} of {} | {} / {} | {} | {} |",
            r.object,
            r.initial,
            r.learned,
            seeds.len(),
            r.only_initial,
            r.only_learned,
            p_text(r.p),
            p_text(r.p_holm)
        ));
    }
    let Targets { good, mean, below } = Targets::of(&selected);
    lines.push(String::new());
    lines.push(format!(
        "- Handed over: {good} of {} objects end ≥ {GOOD_END} pick-up on the fresh positions, mean {mean:.2}; \
         {kept_total} of {} sessions kept their initial policy; {}.",
        selected.len(),
        selected.len() * seeds.len(),
        if below.is_empty() {
            "none is significantly below its start after Holm".to_string()
        } else {
            format!("below their start after Holm: {}", below.join(", "))
        }
    ));
    Ok(lines)
}

/// The summary of an objects folder, from its CSVs and its sessions' files.
pub(crate) fn summary_from(dir: &Path) -> Result<Vec<String>> {
    let resolved = Resolved::<Config>::read(dir)?;
    let config = &resolved.config;
    let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
    let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
    let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
    let curves: Vec<CurveCsvRow> = read_csv(&dir.join("learning_curves.csv"))?;
    let criterion = config.criterion();
    let pickup = criterion == SuccessCriterion::Pickup;
    let compared = compare(&results, &trials, criterion);
    // Under pick-up the 3 mm rates stand beside (the paper's criterion, not learned on).
    let planned = pickup.then(|| compare(&results, &trials, SuccessCriterion::Planned));
    let n_fresh = results.first().map_or(0, |r| r.trials);
    let mut lines = vec![
        format!(
            "# Objects: the planner's first grasp of each object, learned at α = {}°, σ {} × {} cm",
            config.alpha_deg, config.sigma_major_cm, config.sigma_minor_cm
        ),
        String::new(),
        format!(
            "Seeds {}; {} fresh positions per session, the same for its initial and its learned policy \
             (McNemar, exact, on the paired trials pooled over seeds; Holm over the {} objects).",
            resolved
                .seeds
                .iter()
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            n_fresh,
            compared.len()
        ),
        String::new(),
    ];
    if pickup {
        lines[0] = lines[0].replace("learned at", "learned for pick-up (lifted and held) at");
        lines.push(
            "| object | grasp (azimuth / elevation / roll) | lift check | turn closing | pick-up initial | \
             learned | change | only initial / only learned | McNemar p | Holm p | per-seed p | 3 mm initial | \
             3 mm learned | skipped updates | exploration success | goal moved (cm) |"
                .into(),
        );
        lines.push("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|".into());
    } else {
        lines.push(
            "| object | grasp (azimuth / elevation / roll) | lift check | turn closing | initial | learned | \
             change | only initial / only learned | McNemar p | Holm p | skipped updates | exploration success | \
             goal moved (cm) |"
                .into(),
        );
        lines.push("|---|---|---|---|---|---|---|---|---|---|---|---|---|".into());
    }
    for r in &compared {
        let g = grasps.iter().find(|g| g.object == r.object);
        let pose = g.map_or("?".into(), |g| {
            format!(
                "{:.0}° / {:.0}° / {:.0}°",
                g.azimuth_deg, g.elevation_deg, g.roll_deg
            )
        });
        let lift = g.map_or("?", |g| if g.validation_lift { "holds" } else { "fails" });
        let turn = g.map_or("?".into(), |g| format!("{:.1}°", g.close_turn_deg));
        let skipped: usize = resolved
            .seeds
            .iter()
            .map(|&s| {
                curves
                    .iter()
                    .filter(|c| c.object == r.object && c.seed == s)
                    .map(|c| c.skipped_updates)
                    .max()
                    .unwrap_or(0)
            })
            .sum();
        let diagnosis: Vec<(f64, f64)> = resolved
            .seeds
            .iter()
            .map(|&s| session_diagnosis(dir, &r.object, s, pickup))
            .collect::<Result<_>>()?;
        let n = diagnosis.len().max(1) as f64;
        let moved = diagnosis.iter().map(|d| d.0).sum::<f64>() / n;
        let explored = diagnosis.iter().map(|d| d.1).sum::<f64>() / n;
        let beside = match planned
            .as_ref()
            .and_then(|c| c.iter().find(|x| x.object == r.object))
        {
            Some(mm) => format!(
                " {} | {:.2} | {:.2} |",
                if r.p_seeds.is_finite() {
                    p_text(r.p_seeds)
                } else {
                    "–".into()
                },
                mm.initial,
                mm.learned
            ),
            None => String::new(),
        };
        lines.push(format!(
            "| {} | {pose} | {lift} | {turn} | {:.2} | {:.2} | {:+.2} | {} / {} | {} | {} |{beside} {skipped} | \
             {explored:.2} | {moved:.1} |",
            r.object,
            r.initial,
            r.learned,
            r.learned - r.initial,
            r.only_initial,
            r.only_learned,
            p_text(r.p),
            p_text(r.p_holm)
        ));
    }
    lines.push(String::new());
    lines.push(
        "Initial and learned: mean success over seeds on the fresh positions; skipped updates: summed over \
         seeds; exploration success: the mean over updates and seeds of the share of exploration roll-outs \
         that succeed by the criterion learned for; goal moved: the palm goal's move in the table plane from the initial to the learned \
         policy, mean over seeds."
            .into(),
    );
    if pickup {
        let Targets { good, mean, below } = Targets::of(&compared);
        lines.push(String::new());
        lines.push(format!(
            "- {good} of {} objects end ≥ {GOOD_END} pick-up on the fresh positions, mean {mean:.2} \
             (target: at least 12 of 14, mean ≥ 0.9).",
            compared.len()
        ));
        lines.push(if below.is_empty() {
            "- No object's learned pick-up is below its initial one after Holm.".into()
        } else {
            format!(
                "- Learned pick-up below initial after Holm: {}.",
                below.join(", ")
            )
        });
        lines.extend(window_lines(config, &trials, &compared, criterion));
        if has_selected(&results) {
            lines.extend(selected_lines(
                dir,
                &resolved.seeds,
                &results,
                &trials,
                criterion,
            )?);
        }
        return Ok(lines);
    }
    let enough = compared.iter().filter(|r| r.learned_enough()).count();
    let backwards: Vec<&str> = compared
        .iter()
        .filter(|r| r.backwards())
        .map(|r| r.object.as_str())
        .collect();
    let unstable: Vec<&str> = grasps
        .iter()
        .filter(|g| !g.validation_lift)
        .map(|g| g.object.as_str())
        .collect();
    lines.push(String::new());
    lines.push(format!(
        "- {enough} of {} objects gain ≥ {GAIN} or end ≥ {GOOD_END} (target: at least 5 of 8).",
        compared.len()
    ));
    lines.push(if backwards.is_empty() {
        format!("- No object's learned mean is below its initial mean by more than {BACKWARDS}.")
    } else {
        format!(
            "- Learned below initial by more than {BACKWARDS}: {}.",
            backwards.join(", ")
        )
    });
    lines.push(if unstable.is_empty() {
        "- Every object's first grasp passes the planner's lift check and its stability check (a grasp that \
         fails the stability check is not accepted)."
            .into()
    } else {
        format!(
            "- First grasps that fail the planner's lift check: {}.",
            unstable.join(", ")
        )
    });
    Ok(lines)
}

/// One object's and policy's capture window along the uncertainty's major axis, pooled over seeds.
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectWindow {
    /// The object.
    pub object: String,
    /// `initial` or `learned`.
    pub policy: String,
    /// The fitted window in cm along the major axis (`None`: nothing succeeded).
    pub window: Option<crate::stats::CaptureWindow>,
    /// The most a window of that width catches of the major axis' Gaussian.
    pub ceiling: f64,
}

/// The capture windows of every object's initial and learned policy on the fresh positions, by `criterion`
/// ([`crate::stats::capture_window`]): where along the uncertainty's major axis (`alpha_deg`) each picks the
/// object up, and what a window that wide can reach at `sigma_major_cm` (issue 36's "measured cause").
pub fn windows(
    config: &Config,
    trials: &[TrialRow],
    objects: &[&str],
    criterion: SuccessCriterion,
) -> Vec<ObjectWindow> {
    let (sin, cos) = config.alpha_deg.to_radians().sin_cos();
    let mut out = Vec::new();
    for &object in objects {
        for policy in ["initial", "learned"] {
            let rows: Vec<&TrialRow> = trials
                .iter()
                .filter(|t| t.object == object && t.policy == policy)
                .collect();
            let u: Vec<f64> = rows.iter().map(|t| t.dx_cm * cos + t.dy_cm * sin).collect();
            let hit: Vec<bool> = rows.iter().map(|t| t.verdict(criterion)).collect();
            let window = crate::stats::capture_window(&u, &hit);
            out.push(ObjectWindow {
                object: object.to_string(),
                policy: policy.to_string(),
                ceiling: window.map_or(0.0, |w| {
                    crate::stats::window_ceiling(w.width(), config.sigma_major_cm)
                }),
                window,
            });
        }
    }
    out
}

/// The width of window that reaches [`GOOD_END`] at the benchmark's σ along the major axis, cm.
pub(crate) fn window_for_good_end(config: &Config) -> f64 {
    crate::stats::window_needed(GOOD_END, config.sigma_major_cm)
}

fn window_text(w: &Option<crate::stats::CaptureWindow>) -> String {
    match w {
        Some(w) => format!(
            "{}{:+.1} … {:+.1}{} ({:.1}; {:.2})",
            if w.open.0 { "≤ " } else { "" },
            w.lo,
            w.hi,
            if w.open.1 { " ≥" } else { "" },
            w.width(),
            w.agreement
        ),
        None => "none".into(),
    }
}

fn window_lines(
    config: &Config,
    trials: &[TrialRow],
    compared: &[ObjectResult],
    criterion: SuccessCriterion,
) -> Vec<String> {
    let objects: Vec<&str> = compared.iter().map(|r| r.object.as_str()).collect();
    let all = windows(config, trials, &objects, criterion);
    let mut lines = vec![
        String::new(),
        format!(
            "## Capture windows along the uncertainty's major axis (α = {}°, σ {} cm)",
            config.alpha_deg, config.sigma_major_cm
        ),
        String::new(),
        format!(
            "Where on the major axis each policy picks the object up, fitted to its fresh trials pooled over \
             seeds (the interval that classifies them best; `stats::capture_window`): ends in cm (≤ / ≥: the \
             window reaches the farthest draw), width in cm, and the share of trials the interval classifies \
             right. Ceiling: the most a window that wide catches of N(0, {sigma}²) wherever it is placed; {good} \
             needs {need:.1} cm.",
            sigma = config.sigma_major_cm,
            good = GOOD_END,
            need = window_for_good_end(config),
        ),
        String::new(),
        "| object | initial window (width; agreement) | ceiling | learned window (width; agreement) | ceiling | learned |"
            .into(),
        "|---|---|---|---|---|---|".into(),
    ];
    for r in compared {
        let of = |policy: &str| {
            all.iter()
                .find(|w| w.object == r.object && w.policy == policy)
        };
        let (Some(i), Some(l)) = (of("initial"), of("learned")) else {
            continue;
        };
        lines.push(format!(
            "| {} | {} | {:.2} | {} | {:.2} | {:.2} |",
            r.object,
            window_text(&i.window),
            i.ceiling,
            window_text(&l.window),
            l.ceiling,
            r.learned
        ));
    }
    lines
}

/// Redraws `learning_curves.png` from `learning_curves.csv` (`grasps.png` needs the simulation: `run`).
pub fn plot(dir: &Path) -> Result<()> {
    let rows: Vec<CurveCsvRow> = read_csv(&dir.join("learning_curves.csv"))?;
    // The criterion learned for: the pick-up under `pickup`, the 3 mm verdict under `planned`.
    let pickup = Resolved::<Config>::read(dir)?.config.criterion() == SuccessCriterion::Pickup;
    let (what, rate): (&str, fn(&CurveCsvRow) -> f64) = if pickup {
        ("pick-up", |r| r.lift_success_rate)
    } else {
        ("success", |r| r.success_rate)
    };
    let mut objects: Vec<&str> = Vec::new();
    for r in &rows {
        if !objects.contains(&r.object.as_str()) {
            objects.push(&r.object);
        }
    }
    let panels: Vec<LinePanel> = objects
        .iter()
        .map(|&o| {
            let data: Vec<(String, u64, usize, f64)> = rows
                .iter()
                .filter(|r| r.object == o)
                .map(|r| (what.to_string(), r.seed, r.update, rate(r)))
                .collect();
            success_panel(
                format!("{o}: {what} on the session's own evaluation positions"),
                "PI2 update",
                &format!("{what} rate"),
                curve_lines(&data, false),
            )
        })
        .collect();
    let path = dir.join("learning_curves.png");
    stacked_line_charts(&path, &panels).map_err(ExperimentError::Chart)
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "learning_curves.csv",
        columns: CurveCsvRow::COLUMNS,
    },
    CsvSpec {
        file: "objects.csv",
        columns: ResultRow::COLUMNS,
    },
    CsvSpec {
        file: "fresh.csv",
        columns: TrialRow::COLUMNS,
    },
    CsvSpec {
        file: "grasps.csv",
        columns: GraspRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "objects",
    paper: "beyond",
    what: "the object benchmark: everyday shapes and meshes, each from the planner's grasp, picked up and held",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary: summary_from,
    claims: Some(Claims {
        ran: "objects.csv",
        rows: |d| Ok(vec![claim::objects_row(d)?]),
    }),
};

/// The sessions a run with `seeds` into the experiment folder `dir` learns (`--emit-jobs`).
pub(crate) fn sessions_of(c: &Config, dir: &Path, seeds: &[u64]) -> Vec<(String, LearnConfig)> {
    let mut sessions = Vec::new();
    for object in &c.objects {
        let grasps = super::plans::grasp_file(dir, object);
        for &seed in seeds {
            sessions.push((key(object, seed), c.learn_config(object, &grasps, seed)));
        }
    }
    sessions
}

/// The objects whose grasps are planned before the sessions learn.
pub(crate) fn planned_objects(config: &Config) -> Vec<(String, PlannerConfig)> {
    config
        .objects
        .iter()
        .map(|o| (o.clone(), config.planner()))
        .collect()
}

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::cohen_h;
    use std::path::Path;

    /// Beyond the paper: the object benchmark in one row (the generated table has the objects).
    pub(crate) fn objects_row(dir: &Path) -> Result<[String; 5]> {
        use crate::experiments::objects::{compare, ResultRow, TrialRow, GOOD_END};
        let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
        let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
        let criterion =
            crate::experiments::record::Resolved::<crate::experiments::objects::Config>::read(dir)?
                .config
                .criterion();
        let compared = compare(&results, &trials, criterion);
        let what = match criterion {
            crate::grasp::SuccessCriterion::Pickup => "pick-up",
            crate::grasp::SuccessCriterion::Planned => "3 mm",
        };
        let enough = compared
            .iter()
            .filter(|r| r.learned >= GOOD_END - 1e-12)
            .count();
        let mean = crate::stats::mean(&compared.iter().map(|r| r.learned).collect::<Vec<_>>());
        let learns = compared
            .iter()
            .filter(|r| r.p_holm < LEVEL && cohen_h(r.learned, r.initial) >= MIN_EFFECT)
            .count();
        let backwards = compared
            .iter()
            .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
            .count();
        Ok([
            "Beyond: objects of one's own, each from the planner's first grasp".into(),
            "—".into(),
            format!(
                "{what}: {}",
                compared
                    .iter()
                    .map(|r| format!("{} {:.2} → {:.2}", r.object, r.initial, r.learned))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            format!(
                "McNemar on the same fresh positions, Holm over {}: {learns} learn (h ≥ {MIN_EFFECT}), {backwards} \
                 significantly backwards",
                compared.len()
            ),
            format!(
                "{enough} of {} end ≥ {GOOD_END} {what}, mean {mean:.2} (the objects table below)",
                compared.len()
            ),
        ])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(object: &str, policy: &str, index: usize, success: bool) -> TrialRow {
        TrialRow {
            object: object.into(),
            seed: 1,
            policy: policy.into(),
            index,
            dx_cm: 0.0,
            dy_cm: 0.0,
            success,
            lift: success,
            fault: String::new(),
        }
    }

    fn result(object: &str, policy: &str, rate: f64) -> ResultRow {
        ResultRow {
            object: object.into(),
            seed: 1,
            policy: policy.into(),
            trials: 10,
            success_rate: rate,
            lift_success_rate: rate,
        }
    }

    #[test]
    fn pairs_are_counted_by_seed_and_index() {
        // Index i: initial succeeds for i < 3, learned for 1 <= i < 9: only initial at i = 0, only learned
        // at 3..=8.
        let mut trials = Vec::new();
        for i in 0..10 {
            trials.push(trial("box", "initial", i, i < 3));
            trials.push(trial("box", "learned", i, (1..9).contains(&i)));
        }
        let results = [result("box", "initial", 0.3), result("box", "learned", 0.8)];
        let r = &compare(&results, &trials, SuccessCriterion::Planned)[0];
        assert_eq!((r.only_initial, r.only_learned), (1, 6));
        // Two-sided exact: 2 P(X <= 1), X ~ Bin(7, 1/2) = 2 (1 + 7) / 128.
        assert!((r.p - 0.125).abs() < 1e-12, "{}", r.p);
        assert!(r.learned_enough() && !r.backwards());
        // Shuffling the learned policy's indices breaks the pairing: the counts change.
        let mut shuffled = trials.clone();
        for t in shuffled.iter_mut().filter(|t| t.policy == "learned") {
            t.index = (t.index + 5) % 10;
        }
        let s = &compare(&results, &shuffled, SuccessCriterion::Planned)[0];
        assert_ne!((s.only_initial, s.only_learned), (1, 6));
    }

    #[test]
    fn backwards_and_enough_follow_the_thresholds() {
        let r = |initial: f64, learned: f64| ObjectResult {
            object: "x".into(),
            initial,
            learned,
            only_initial: 0,
            only_learned: 0,
            p: 1.0,
            p_holm: 1.0,
            p_seeds: 1.0,
        };
        assert!(r(0.5, 0.46).backwards());
        assert!(!r(0.5, 0.48).backwards());
        assert!(r(0.5, 0.65).learned_enough());
        assert!(!r(0.5, 0.64).learned_enough());
        assert!(r(0.8, 0.85).learned_enough());
    }
}
