//! # Fig. 5: how the hand posture adapts
//!
//! Stulp et al. 2011, Sec. V-B, Fig. 5, on the policies of Fig. 3's sessions:
//! - above, the finger span over time, initial vs learned for each α (paper: the maximum span grows for every
//!   α, by 31 % on average);
//! - below, the three flex joints over time averaged over the sessions, with a Welch t-test per time step
//!   between the two spread fingers F1 and F2 (time steps with p < 0.05 drawn thicker; paper: significant
//!   around t = 2.0 s of its movement).
//!
//! Finger span: the largest distance from the thumb's (F3's) fingertip site to either spread finger's
//! fingertip site (`bh_f3_tip` to `bh_f1_tip` / `bh_f2_tip`), computed kinematically in the hand model from
//! the commanded hand posture `[spread, f1, f2, f3]` of the DMP at each time step, clamped to the servos'
//! ranges (the arm does not affect it). F1 is the upper spread finger (the palm's x axis points down), F2 the lower one; a smaller flex angle
//! is a more open finger.
//!
//! Writes `span.csv`, `span_summary.csv`, `flex.csv` and `fig5.png`.

use super::experiment::{About, Claims};
use crate::report::validate::CsvSpec;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::config::{require, ConfigError};

use super::common::{read_csv, write_csv, Ctx, ExperimentConfig, ExperimentError, Result};
use super::protocol;
use super::record::Resolved;
use crate::charts::{stacked_line_charts, Line, LinePanel};
use crate::grasp::GraspPolicy;
use crate::robot::HandPosture;
use crate::scene::Scene;
use crate::stats::{mean, welch_t_test};

/// The files Fig. 5 writes.
pub(crate) const FILES: &[&str] = &["span.csv", "span_summary.csv", "flex.csv", "fig5.png"];

/// `experiments/fig5.toml`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Significance level of the per-time-step Welch t-test.
    pub significance: f64,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        require(
            "significance",
            self.significance,
            self.significance > 0.0 && self.significance < 1.0,
            "a level in (0, 1)",
        )
    }
}

csv_row! {
    /// One row of `span.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct SpanRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// `initial` or `learned`.
        pub policy: String => Text,
        /// Time, s.
        pub t: f64 => NonNeg,
        /// Finger span, mm.
        pub span_mm: f64 => NonNeg,
    }
}

csv_row! {
    /// One row of `span_summary.csv`.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct SpanSummaryRow {
        /// α, degrees.
        pub alpha_deg: f64 => Real,
        /// Seed.
        pub seed: u64 => Count,
        /// Largest span of the initial policy, mm.
        pub max_span_initial_mm: f64 => NonNeg,
        /// Largest span of the learned policy, mm.
        pub max_span_learned_mm: f64 => NonNeg,
        /// Relative increase, %.
        pub increase_pct: f64 => Real,
        /// Span of the initial policy at T/2 (the end of the reach, where the hand starts closing), mm.
        pub span_half_initial_mm: f64 => NonNeg,
        /// Span of the learned policy at T/2, mm.
        pub span_half_learned_mm: f64 => NonNeg,
        /// Relative change at T/2, %.
        pub increase_half_pct: f64 => Real,
    }
}

csv_row! {
    /// One row of `flex.csv`: flex angles (rad) at one time, initial and mean learned, and the F1–F2 test.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    pub struct FlexRow {
        /// Time, s.
        pub t: f64 => NonNeg,
        /// Initial F1 flex.
        pub f1_initial: f64 => Real,
        /// Initial F2 flex.
        pub f2_initial: f64 => Real,
        /// Initial F3 flex.
        pub f3_initial: f64 => Real,
        /// Learned F1 flex, mean over sessions.
        pub f1_mean: f64 => Real,
        /// Learned F2 flex, mean over sessions.
        pub f2_mean: f64 => Real,
        /// Learned F3 flex, mean over sessions.
        pub f3_mean: f64 => Real,
        /// Welch's t of F1 vs F2 over the sessions.
        pub welch_t: f64 => RealOrNaN,
        /// Its degrees of freedom.
        pub welch_df: f64 => RealOrNaN,
        /// Its two-sided p-value (NaN when both samples are constant).
        pub p: f64 => RateOrNaN,
        /// p below the significance level.
        pub significant: bool => Bool,
    }
}

/// Fingertip distances of the hand in one posture: thumb to the farther spread finger, m.
struct SpanMeter {
    scene: Scene,
    data: crate::mujoco::Data,
}

impl SpanMeter {
    fn new(scene: Scene) -> Result<Self> {
        let data = scene.new_data().map_err(ExperimentError::SceneState)?;
        Ok(SpanMeter { scene, data })
    }

    fn span(&mut self, posture: &HandPosture) -> Result<f64> {
        let s = &self.scene;
        // What the servos are really commanded to: the DMP's output clamped to their ranges.
        let clamped: HandPosture =
            std::array::from_fn(|i| posture[i].clamp(s.hand.ranges[i][0], s.hand.ranges[i][1]));
        s.hand.set_posture(&s.model, &mut self.data, &clamped)?;
        self.data.kinematics()?;
        let tip = |i: usize| self.data.site_xpos(s.hand.tip_sites[i]);
        let thumb = tip(2);
        Ok((thumb - tip(0)).norm().max((thumb - tip(1)).norm()))
    }
}

fn hand_of(policy: &GraspPolicy) -> Result<Vec<HandPosture>> {
    Ok(policy.movement(&policy.params())?.hand)
}

pub(crate) fn run(ctx: &Ctx, config: &Config, learning: &protocol::Config) -> Result<Vec<String>> {
    ctx.progress.set_total(learning.cost(ctx.opts.seeds.len()));
    let sessions = protocol::sessions(ctx, learning, None)?;
    let first = sessions.first().ok_or(ExperimentError::NoSessions)?;
    let scene = Scene::load(&first.session.config.model).map_err(ExperimentError::SceneFile)?;
    let mut meter = SpanMeter::new(scene)?;
    let dt = first.session.initial.timing.plan_dt;
    let initial = hand_of(&first.session.initial)?;
    let initial_span: Vec<f64> = initial
        .iter()
        .map(|h| meter.span(h))
        .collect::<Result<_>>()?;
    let mut spans = Vec::new();
    let mut summary = Vec::new();
    let mut learned_hands = Vec::new();
    for s in &sessions {
        let hand = hand_of(&s.session.learned)?;
        let span: Vec<f64> = hand.iter().map(|h| meter.span(h)).collect::<Result<_>>()?;
        for (policy, v) in [("initial", &initial_span), ("learned", &span)] {
            spans.extend(v.iter().enumerate().map(|(k, x)| SpanRow {
                alpha_deg: s.alpha_deg,
                seed: s.seed,
                policy: policy.into(),
                t: k as f64 * dt,
                span_mm: x * 1e3,
            }));
        }
        let (mi, ml) = (
            initial_span.iter().copied().fold(f64::NAN, f64::max),
            span.iter().copied().fold(f64::NAN, f64::max),
        );
        // The sample nearest T/2 (the reach ends and the hand starts closing there).
        let half = (first.session.initial.timing.duration / 2.0 / dt).round() as usize;
        let (hi, hl) = (
            initial_span.get(half).copied().unwrap_or(f64::NAN),
            span.get(half).copied().unwrap_or(f64::NAN),
        );
        summary.push(SpanSummaryRow {
            alpha_deg: s.alpha_deg,
            seed: s.seed,
            max_span_initial_mm: mi * 1e3,
            max_span_learned_mm: ml * 1e3,
            increase_pct: (ml / mi - 1.0) * 100.0,
            span_half_initial_mm: hi * 1e3,
            span_half_learned_mm: hl * 1e3,
            increase_half_pct: (hl / hi - 1.0) * 100.0,
        });
        learned_hands.push(hand);
    }
    let n = learned_hands.iter().map(Vec::len).min().unwrap_or(0);
    let flex: Vec<FlexRow> = (0..n.min(initial.len()))
        .map(|k| {
            let col = |j: usize| -> Vec<f64> { learned_hands.iter().map(|h| h[k][j]).collect() };
            let (f1, f2, f3) = (col(1), col(2), col(3));
            let t = welch_t_test(&f1, &f2);
            FlexRow {
                t: k as f64 * dt,
                f1_initial: initial[k][1],
                f2_initial: initial[k][2],
                f3_initial: initial[k][3],
                f1_mean: mean(&f1),
                f2_mean: mean(&f2),
                f3_mean: mean(&f3),
                welch_t: t.t,
                welch_df: t.df,
                p: t.p,
                significant: t.p < config.significance,
            }
        })
        .collect();
    write_csv(&ctx.dir.join("span.csv"), &spans)?;
    write_csv(&ctx.dir.join("span_summary.csv"), &summary)?;
    write_csv(&ctx.dir.join("flex.csv"), &flex)?;
    Ok(Vec::new())
}

/// The summary of a Fig. 5 folder, from `span_summary.csv` and `flex.csv`.
pub(crate) fn summary(dir: &Path) -> Result<Vec<String>> {
    let config = Resolved::<Config>::read(dir)?.config;
    let summary: Vec<SpanSummaryRow> = read_csv(&dir.join("span_summary.csv"))?;
    let flex: Vec<FlexRow> = read_csv(&dir.join("flex.csv"))?;
    let inc: Vec<f64> = summary.iter().map(|r| r.increase_pct).collect();
    let sig: Vec<&FlexRow> = flex.iter().filter(|r| r.significant).collect();
    let sig_text = match (sig.first(), sig.last()) {
        (Some(a), Some(b)) => format!(
            "{} of {} time steps, between t = {:.2} and {:.2} s",
            sig.len(),
            flex.len(),
            a.t,
            b.t
        ),
        _ => format!("none of {} time steps", flex.len()),
    };
    let open: Vec<f64> = flex.iter().map(|r| r.f2_mean - r.f1_mean).collect();
    let more_open = if mean(&open) > 0.0 {
        "F1 (upper) is on average more open than F2 (lower)"
    } else {
        "F2 (lower) is on average more open than F1 (upper)"
    };
    let mut lines = vec![
        "# Fig. 5: hand posture".to_string(),
        String::new(),
        "| α (°) | seed | max span initial (mm) | max span learned (mm) | change | span at T/2 initial (mm) | \
         span at T/2 learned (mm) | change at T/2 |"
            .into(),
        "|---|---|---|---|---|---|---|---|".into(),
    ];
    for r in &summary {
        lines.push(format!(
            "| {} | {} | {:.1} | {:.1} | {:+.1} % | {:.1} | {:.1} | {:+.1} % |",
            r.alpha_deg,
            r.seed,
            r.max_span_initial_mm,
            r.max_span_learned_mm,
            r.increase_pct,
            r.span_half_initial_mm,
            r.span_half_learned_mm,
            r.increase_half_pct
        ));
    }
    lines.extend([
        String::new(),
        format!(
            "Mean change of the maximum finger span: {:+.1} % (paper: +31 %, larger for every α); of the span at \
             T/2: {:+.1} %.",
            mean(&inc),
            mean(&summary.iter().map(|r| r.increase_half_pct).collect::<Vec<_>>())
        ),
        format!(
            "Welch t-test F1 vs F2 over {} sessions, p < {}: {sig_text} (paper: significant around t = 2.0 s).",
            summary.len(),
            config.significance
        ),
        format!("{more_open} (mean F2 − F1 flex {:+.3} rad; paper: the fingers differ, the one grasping lower opening more in its discussion).", mean(&open)),
        "Span: thumb (F3) tip to the farther of the F1/F2 tips, from the commanded posture.".into(),
    ]);
    lines.extend(when(dir, &summary, &flex)?);
    Ok(lines)
}

/// When the span and the finger difference arise, from `span.csv`, `span_summary.csv` and `flex.csv`: the
/// time of each learned policy's maximum span, the span's change at T/2 (the end of the reach), and the mean
/// F2 − F1 during the reach (t < T/2), during the close, and at t = 2.0 s (where the paper's fingers differ).
fn when(dir: &Path, summary: &[SpanSummaryRow], flex: &[FlexRow]) -> Result<Vec<String>> {
    let spans: Vec<SpanRow> = read_csv(&dir.join("span.csv"))?;
    let end = spans.iter().map(|r| r.t).fold(0.0, f64::max);
    let half = end / 2.0;
    let mut keys: Vec<(f64, u64)> = Vec::new();
    for r in &spans {
        if !keys.contains(&(r.alpha_deg, r.seed)) {
            keys.push((r.alpha_deg, r.seed));
        }
    }
    let mut t_max = Vec::new();
    for &k in &keys {
        let learned = spans
            .iter()
            .filter(|r| (r.alpha_deg, r.seed) == k && r.policy == "learned");
        if let Some(m) = learned.max_by(|a, b| a.span_mm.total_cmp(&b.span_mm)) {
            t_max.push(m.t);
        }
    }
    let range = |v: &[f64]| {
        v.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            })
    };
    let (t0, t1) = range(&t_max);
    let diff = |pick: &dyn Fn(f64) -> bool| {
        let v: Vec<f64> = flex
            .iter()
            .filter(|r| pick(r.t))
            .map(|r| r.f2_mean - r.f1_mean)
            .collect();
        mean(&v)
    };
    let at_two = flex
        .iter()
        .min_by(|a, b| (a.t - 2.0).abs().total_cmp(&(b.t - 2.0).abs()))
        .map_or(f64::NAN, |r| r.f2_mean - r.f1_mean);
    Ok(vec![
        format!(
            "When: the learned maximum span is reached at t = {t0:.2} … {t1:.2} s (during the reach, which ends at \
             T/2 = {half:.2} s); at T/2 the span changed by {:+.2} % on average.",
            mean(&summary.iter().map(|r| r.increase_half_pct).collect::<Vec<_>>())
        ),
        format!(
            "Mean F2 − F1 flex: {:+.3} rad during the reach (t < T/2), {:+.3} rad while closing (t ≥ T/2), {at_two:+.3} \
             rad at t = 2.0 s (negative: F2 more open).",
            diff(&|t| t < half),
            diff(&|t| t >= half)
        ),
    ])
}

fn runs(rows: &[FlexRow], value: impl Fn(&FlexRow) -> f64) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut cur: Vec<(f64, f64)> = Vec::new();
    for r in rows {
        if r.significant {
            cur.push((r.t, value(r)));
        } else if !cur.is_empty() {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Redraws `fig5.png` from the CSVs.
pub fn plot(dir: &Path) -> Result<()> {
    let spans: Vec<SpanRow> = read_csv(&dir.join("span.csv"))?;
    let flex: Vec<FlexRow> = read_csv(&dir.join("flex.csv"))?;
    let mut alphas: Vec<f64> = Vec::new();
    let mut keys: Vec<(f64, u64)> = Vec::new();
    for s in &spans {
        if !alphas.contains(&s.alpha_deg) {
            alphas.push(s.alpha_deg);
        }
        if !keys.contains(&(s.alpha_deg, s.seed)) {
            keys.push((s.alpha_deg, s.seed));
        }
    }
    let mut top = Vec::new();
    if let Some(&(a, s)) = keys.first() {
        top.push(Line {
            label: "initial".into(),
            points: spans
                .iter()
                .filter(|r| r.policy == "initial" && r.alpha_deg == a && r.seed == s)
                .map(|r| (r.t, r.span_mm))
                .collect(),
            width: 3,
            ..Line::default()
        });
    }
    for &(a, s) in &keys {
        let ci = alphas.iter().position(|x| *x == a).unwrap_or(0);
        top.push(Line {
            label: if keys.iter().position(|k| k.0 == a) == keys.iter().position(|k| *k == (a, s)) {
                format!("learned, alpha = {a} deg")
            } else {
                String::new()
            },
            points: spans
                .iter()
                .filter(|r| r.policy == "learned" && r.alpha_deg == a && r.seed == s)
                .map(|r| (r.t, r.span_mm))
                .collect(),
            color: Some(ci),
            width: 2,
            ..Line::default()
        });
    }
    let mut bottom = Vec::new();
    type Of = fn(&FlexRow) -> f64;
    let fingers: [(&str, Of, Of); 3] = [
        ("F1 (upper)", |r| r.f1_mean, |r| r.f1_initial),
        ("F2 (lower)", |r| r.f2_mean, |r| r.f2_initial),
        ("F3 (thumb)", |r| r.f3_mean, |r| r.f3_initial),
    ];
    for (i, (name, learned, initial)) in fingers.iter().enumerate() {
        bottom.push(Line {
            label: if i == 0 {
                "initial".into()
            } else {
                String::new()
            },
            points: flex.iter().map(|r| (r.t, initial(r))).collect(),
            width: 1,
            dashed: true,
            ..Line::default()
        });
        bottom.push(Line {
            label: format!("{name}, learned mean"),
            points: flex.iter().map(|r| (r.t, learned(r))).collect(),
            color: Some(i),
            width: 2,
            ..Line::default()
        });
        if i < 2 {
            for seg in runs(&flex, learned) {
                bottom.push(Line {
                    points: seg,
                    color: Some(i),
                    width: 6,
                    ..Line::default()
                });
            }
        }
    }
    let path = dir.join("fig5.png");
    stacked_line_charts(
        &path,
        &[
            LinePanel {
                title: "Fig. 5 (above): finger span, thumb to farther spread finger".into(),
                x_label: "t (s)".into(),
                y_label: "span (mm)".into(),
                lines: top,
                ..LinePanel::default()
            },
            LinePanel {
                title: "Fig. 5 (below): flex joints, mean over sessions (thick: F1 vs F2 p < 0.05)"
                    .into(),
                x_label: "t (s)".into(),
                y_label: "flex (rad)".into(),
                lines: bottom,
                ..LinePanel::default()
            },
        ],
    )
    .map_err(ExperimentError::Chart)
}

/// The CSV files it writes, with their columns (what `pi2grasp plot` checks before it draws).
pub(crate) const CSVS: &[CsvSpec] = &[
    CsvSpec {
        file: "span.csv",
        columns: SpanRow::COLUMNS,
    },
    CsvSpec {
        file: "span_summary.csv",
        columns: SpanSummaryRow::COLUMNS,
    },
    CsvSpec {
        file: "flex.csv",
        columns: FlexRow::COLUMNS,
    },
];

/// This experiment in the registry's terms ([`super::registry`]).
pub(crate) const ABOUT: About = About {
    name: "fig5",
    paper: "Fig. 5",
    what: "finger span and flex joints over time; paired test between the spread fingers",
    files: FILES,
    csv_specs: CSVS,
    plot,
    summary,
    claims: Some(Claims {
        ran: "span_summary.csv",
        rows: claim::fig5_rows,
    }),
};

/// This experiment's rows of the README's summary table: each a claim of the paper (or of an experiment
/// beyond it) with our measurement, its test and the verdict ([`crate::experiments::claims::verdict`]).
pub(crate) mod claim {
    use crate::experiments::claims::*;
    use crate::experiments::common::{read_csv, Result};
    use crate::stats::holm;
    use std::path::Path;

    /// Fig. 5: the span's growth (a one-sample t-test over sessions, its size against the paper's) and the
    /// F1/F2 difference on the same policies (paired).
    pub(crate) fn fig5_rows(dir: &Path) -> Result<Vec<[String; 5]>> {
        use crate::experiments::fig5::{FlexRow, SpanSummaryRow};
        use crate::stats::{mean, two_sided_p, variance};
        let summary: Vec<SpanSummaryRow> = read_csv(&dir.join("span_summary.csv"))?;
        let flex: Vec<FlexRow> = read_csv(&dir.join("flex.csv"))?;
        let inc: Vec<f64> = summary.iter().map(|r| r.increase_pct).collect();
        let n = inc.len() as f64;
        let (m, sd) = (mean(&inc), variance(&inc).sqrt());
        let t_of = |mu: f64| (m - mu) / (sd / n.sqrt());
        let p0 = two_sided_p(t_of(0.0), n - 1.0);
        let p31 = two_sided_p(t_of(PAPER_SPAN_PCT), n - 1.0);
        let d = m / sd;
        let wider = inc.iter().filter(|&&x| x > 0.0).count();
        Ok(vec![
            [
                "Fig. 5: the maximum finger span grows".into(),
                format!("+{PAPER_SPAN_PCT:.0} %"),
                format!(
                    "{m:+.1} % (sd {sd:.1}; {wider} of {} sessions wider); at T/2 {:+.1} %",
                    inc.len(),
                    mean(&summary.iter().map(|r| r.increase_half_pct).collect::<Vec<_>>())
                ),
                format!(
                    "t-test of the change against 0: t = {:.2}, {}, d = {d:.2}; against +{PAPER_SPAN_PCT:.0} %: {}",
                    t_of(0.0),
                    p_text(p0),
                    p_text(p31)
                ),
                verdict_sized(p0, d, m, PAPER_SPAN_PCT).to_string(),
            ],
            fingers_row(dir, &flex)?,
        ])
    }

    /// One policy's F1 and F2 flexion at every time step, rad.
    type Fingers = (Vec<f64>, Vec<f64>);

    /// Fig. 5's F1 and F2 flexion of every learned policy (the Fig. 3 sessions that Fig. 5 analyses, from
    /// their `policy_final.json`: the DMP's hand targets, no simulation), per time step.
    fn finger_flex(dir: &Path) -> Result<Option<Vec<Fingers>>> {
        let sessions = dir.join("..").join("fig3");
        if !sessions.join("sessions").is_dir() {
            return Ok(None);
        }
        let mut out = Vec::new();
        for s in sessions_named(&sessions, "alpha_")? {
            let path = s.join("policy_final.json");
            let text = std::fs::read_to_string(&path)
                .map_err(|e| crate::experiments::common::io(&path, e))?;
            let bad = |message: String| crate::experiments::common::ExperimentError::BadResult {
                path: path.clone(),
                message,
            };
            let policy =
                crate::grasp::GraspPolicy::from_json(&text).map_err(|e| bad(e.to_string()))?;
            let hand = policy
                .movement(&policy.params())
                .map_err(|e| bad(e.to_string()))?
                .hand;
            out.push((
                hand.iter().map(|h| h[1]).collect(),
                hand.iter().map(|h| h[2]).collect(),
            ));
        }
        Ok(Some(out))
    }

    /// Fig. 5: F1 and F2 differ. The same 12 policies give both fingers, so the test is paired: F2 − F1 (positive:
    /// F1, the upper finger, more open, the paper's direction) at the paper's t = 2.0 s, where the paper saw
    /// them differ, and per time step with Holm over the steps.
    fn fingers_row(dir: &Path, flex: &[crate::experiments::fig5::FlexRow]) -> Result<[String; 5]> {
        let claim = "Fig. 5: the spread fingers F1, F2 differ".to_string();
        let paper = "p < 0.05 around t = 2.0 s (F1, the upper finger, more open)".to_string();
        let Some(fingers) = finger_flex(dir)? else {
            let raw = flex.iter().filter(|r| r.p < LEVEL).count();
            return Ok([
                claim,
                paper,
                format!("{raw} of {} steps with Welch p < {LEVEL}", flex.len()),
                "Welch per step (no Fig. 3 sessions to pair)".into(),
                "not judged".into(),
            ]);
        };
        let steps = fingers.iter().map(|f| f.0.len()).min().unwrap_or(0);
        let dt = if flex.len() > 1 {
            flex[1].t - flex[0].t
        } else {
            0.01
        };
        let at = |k: usize| -> (Vec<f64>, Vec<f64>) {
            (
                fingers.iter().map(|f| f.1[k]).collect(),
                fingers.iter().map(|f| f.0[k]).collect(),
            )
        };
        let tests: Vec<(f64, f64)> = (0..steps)
            .map(|k| {
                let (f2, f1) = at(k);
                paired_difference(&f2, &f1)
            })
            .collect();
        let holm_p = holm(
            &tests
                .iter()
                .map(|t| if t.0.is_nan() { 1.0 } else { t.0 })
                .collect::<Vec<_>>(),
        );
        let significant = (0..steps)
            .filter(|&k| holm_p[k] < LEVEL && tests[k].1 > 0.0)
            .count();
        let k2 = ((2.0 / dt).round() as usize).min(steps.saturating_sub(1));
        let (f2, f1) = at(k2);
        let (p2, d2) = tests[k2];
        let positive = f2.iter().zip(&f1).filter(|(a, b)| a > b).count();
        let mean_diff =
            crate::stats::mean(&f2.iter().zip(&f1).map(|(a, b)| a - b).collect::<Vec<_>>());
        Ok([
            claim,
            paper,
            format!(
                "at t = 2.0 s F2 − F1 = {mean_diff:+.3} rad, F1 more open in {positive} of {} policies",
                f1.len()
            ),
            format!(
                "paired t at t = 2.0 s: {}, d = {d2:+.2}; per step (paired, Holm over the {steps} steps): \
                 {significant} with F1 significantly more open",
                p_text(p2)
            ),
            verdict(p2, d2).to_string(),
        ])
    }

    /// The paper's growth of the maximum finger span, % (Fig. 5).
    const PAPER_SPAN_PCT: f64 = 31.0;
}
