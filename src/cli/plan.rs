//! `pi2grasp plan`: plan grasps for an object with grasp-wrench-space quality (the paper's use of GraspIt!,
//! Sec. IV and V-E): writes DIR/grasps.csv, DIR/grasps.json (ranked grasp definitions), DIR/grasp_<rank>.json
//! (one definition each, for `learn --grasp`), DIR/grasps.png (side and top views) and DIR/grasps_3d.png
//! (each grasp closed on the object, rendered, as the paper's Fig. 7 top row). Each grasp's `robustness`
//! (the fraction of small object offsets its initial policy survives, see `pi2grasp::planner::search`) is
//! written beside ε and volume.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use clap::{Args, ValueEnum};

use pi2grasp::planner::output::{is_plan_file, write_plan_files};
use pi2grasp::planner::search::DEFAULT_MIN_ROBUSTNESS;
use pi2grasp::planner::stability::StabilityLimits;
use pi2grasp::planner::{plan_grasps_report, PlannerConfig, RankBy};
use pi2grasp::report::lock::{install_set, staging_dir, OutputLock, COMMIT_FILE};
use pi2grasp::scene::objects::load_object_scene;

/// The quality that orders the grasps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RankArg {
    /// Ferrari–Canny ε, then volume.
    Epsilon,
    /// GWS volume, then ε.
    Volume,
    /// The robustness check's success fraction, then ε (3 × top grasps are vetted, the most robust kept).
    Robustness,
    /// The capture rate: the initial policy's pick-ups over --capture-trials draws from the uncertainty
    /// (--alpha-deg, --sigma-major-cm, --sigma-minor-cm), then ε (3 × top grasps are vetted, the `top`
    /// that capture most often kept); grasps.csv gains capture_rate and capture_trials.
    Capture,
}

/// Options of `pi2grasp plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// Object: a shipped name (cylinder, h-shape, t-shape) or the path of an object MJCF fragment.
    #[arg(long)]
    pub object: String,
    /// How many ranked grasps to write.
    #[arg(long, default_value_t = 5)]
    pub top: usize,
    /// Output folder (default results/plan/<object>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The ordering quality.
    #[arg(long, value_enum, default_value_t = RankArg::Epsilon)]
    pub rank_by: RankArg,
    /// Fingertip clearance of the preshape from the object, cm.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub preshape_margin_cm: f64,
    /// Skip the nominal roll-out of each grasp's initial policy (faster; grasps are then not checked in
    /// execution).
    #[arg(long)]
    pub no_validate: bool,
    /// Also require that each grasp's nominal roll-out lifts the object 10 cm.
    #[arg(long, conflicts_with = "no_validate")]
    pub require_lift: bool,
    /// The smallest fraction of the robustness check's object offsets (±0.5 and ±1 cm along and across the
    /// approach) at which a grasp's initial policy must still succeed (0 keeps every grasp).
    #[arg(long, default_value_t = DEFAULT_MIN_ROBUSTNESS, allow_negative_numbers = true, conflicts_with = "no_validate")]
    pub min_robustness: f64,
    /// The finer search grid (azimuths every 15°, rolls every 45°, three spreads; ~4× slower).
    #[arg(long)]
    pub fine: bool,
    /// Only approach directions whose azimuth (degrees about world z, 0 = world +x, away from the robot;
    /// positive to the robot's left) lies in MIN,MAX; the approach from above has azimuth 0.
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_range, allow_hyphen_values = true)]
    pub azimuth_deg: Option<(f64, f64)>,
    /// Only approach directions whose elevation (degrees downward from horizontal; 90 = from above) lies in
    /// MIN,MAX.
    #[arg(long, value_name = "MIN,MAX", value_parser = parse_range, allow_hyphen_values = true)]
    pub elevation_deg: Option<(f64, f64)>,
    /// Stability check: the largest turn of the object in the palm while the hand closes and settles, degrees.
    #[arg(long, default_value_t = StabilityLimits::default().max_close_turn_deg, conflicts_with = "no_validate")]
    pub max_close_turn_deg: f64,
    /// Stability check: the largest turn of the object in the palm during the lift and hold, degrees.
    #[arg(long, default_value_t = StabilityLimits::default().max_lift_turn_deg, conflicts_with = "no_validate")]
    pub max_lift_turn_deg: f64,
    /// Stability check: the largest move of the object's centre in the palm during the lift and hold, mm.
    #[arg(long, default_value_t = StabilityLimits::default().max_lift_shift_mm, conflicts_with = "no_validate")]
    pub max_lift_shift_mm: f64,
    /// With --rank-by capture: draws per grasp.
    #[arg(long, default_value_t = pi2grasp::planner::capture::DEFAULT_CAPTURE_TRIALS)]
    pub capture_trials: usize,
    /// With --rank-by capture: orientation α of the uncertainty's major axis, degrees.
    #[arg(long, default_value_t = 45.0, allow_negative_numbers = true)]
    pub alpha_deg: f64,
    /// With --rank-by capture: σ along the major axis, cm.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub sigma_major_cm: f64,
    /// With --rank-by capture: σ along the minor axis, cm.
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    pub sigma_minor_cm: f64,
    /// Report the stability check's measurements without rejecting unstable grasps.
    #[arg(long, conflicts_with = "no_validate")]
    pub no_stability_check: bool,
}

/// Why an option's value is not `MIN,MAX`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
enum RangeError {
    /// No comma.
    #[error("'{0}': expected MIN,MAX (two numbers, degrees)")]
    NoComma(String),
    /// One side is not a number.
    #[error("'{text}': '{part}' is not a number")]
    NotANumber {
        /// The value given.
        text: String,
        /// The side that is no number.
        part: String,
    },
}

/// `MIN,MAX` as two numbers.
fn parse_range(s: &str) -> std::result::Result<(f64, f64), RangeError> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| RangeError::NoComma(s.to_owned()))?;
    let num = |v: &str| {
        v.trim().parse::<f64>().map_err(|_| RangeError::NotANumber {
            text: s.to_owned(),
            part: v.to_owned(),
        })
    };
    Ok((num(a)?, num(b)?))
}

/// The most grasps `plan` draws: `grasps_3d.png` holds one 300 px row per grasp and stays under the
/// picture limit of 20 000 px (checked by a test in `pi2grasp::render::grasps`).
pub const MAX_TOP: usize = pi2grasp::render::grasps::MAX_ROWS;

/// Runs the planner and writes its files: every file is first written into a staging folder beside DIR,
/// and only when all are complete does it take the previous run's set's place, in one exchange of the two
/// folders (`pi2grasp::report::lock::install_set`), so a failure leaves the old set as it was and a
/// reader, or a kill, sees the old set or the new one, never a mix.
pub fn run(a: PlanArgs) -> Result<()> {
    // Every limit first, before the object is loaded or anything is planned.
    if !(1..=MAX_TOP).contains(&a.top) {
        anyhow::bail!(
            "--top = {}: expected an integer in 1..={MAX_TOP} (grasps_3d.png holds at most {MAX_TOP} rows)",
            a.top
        );
    }
    let config = PlannerConfig {
        top: a.top,
        rank_by: match a.rank_by {
            RankArg::Epsilon => RankBy::Epsilon,
            RankArg::Volume => RankBy::Volume,
            RankArg::Robustness => RankBy::Robustness,
            RankArg::Capture => RankBy::Capture,
        },
        capture: pi2grasp::planner::capture::CaptureConfig {
            uncertainty: pi2grasp::grasp::UncertaintySpec::gaussian(
                a.alpha_deg,
                a.sigma_major_cm,
                a.sigma_minor_cm,
            ),
            trials: a.capture_trials,
            ..Default::default()
        },
        preshape_margin: a.preshape_margin_cm / 100.0,
        validate: !a.no_validate,
        require_lift: a.require_lift,
        min_robustness: a.min_robustness,
        check_stability: !a.no_stability_check,
        stability: StabilityLimits {
            max_close_turn_deg: a.max_close_turn_deg,
            max_lift_turn_deg: a.max_lift_turn_deg,
            max_lift_shift_mm: a.max_lift_shift_mm,
        },
        azimuth_range_deg: a.azimuth_deg,
        elevation_range_deg: a.elevation_deg,
        ..if a.fine {
            PlannerConfig::fine()
        } else {
            PlannerConfig::default()
        }
    };
    config.check()?;
    if matches!(a.rank_by, RankArg::Robustness | RankArg::Capture) && a.no_validate {
        anyhow::bail!(
            "--rank-by {} needs the validation roll-outs (drop --no-validate)",
            if a.rank_by == RankArg::Capture {
                "capture"
            } else {
                "robustness"
            }
        );
    }
    if pi2grasp::scene::objects::is_object_path(&a.object)
        && std::path::Path::new(&a.object).is_file()
    {
        pi2grasp::report::check_file_size(
            std::path::Path::new(&a.object),
            pi2grasp::report::MODEL_LIMIT,
        )
        .context("--object")?;
    }
    let t0 = Instant::now();
    let object = load_object_scene(&a.object)?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results/plan").join(&object.name));
    if out.exists() && !out.is_dir() {
        anyhow::bail!("--out {}: exists and is not a folder", out.display());
    }
    // Locked for the whole run: a second planner into the same folder is refused before it plans.
    let _lock = OutputLock::acquire(&out, 0)?;
    super::note_swept(&_lock);
    let spinner = super::conventions::spinner("planning grasps");
    let report = plan_grasps_report(&object, &config);
    spinner.finish_and_clear();
    let report = match report {
        Ok(r) => r,
        Err(pi2grasp::planner::PlanError::NoGraspablePose {
            object: name,
            summary,
            hint,
            rejections,
        }) => {
            // Nothing accepted: the folder's set becomes the account of every candidate, so that the user can
            // see where they died; the error says so.
            let staging = staging_dir(&out, "plan");
            std::fs::create_dir_all(&staging)
                .with_context(|| format!("creating {}", staging.display()))?;
            let written = pi2grasp::planner::output::write_rejections_csv(
                &staging.join("rejections.csv"),
                &rejections,
            )
            .map_err(anyhow::Error::new)
            .and_then(|()| {
                install_set(&out, &staging, &is_plan_file)
                    .with_context(|| format!("moving rejections.csv into {}", out.display()))
            });
            if written.is_err() && !out.join(COMMIT_FILE).exists() {
                let _ = std::fs::remove_dir_all(&staging);
            }
            written?;
            anyhow::bail!(
                "no graspable pose found for object '{name}' ({summary});\n{hint}\nevery candidate and why it \
                 was rejected: {}",
                out.join("rejections.csv").display()
            );
        }
        Err(e) => return Err(e.into()),
    };
    let seconds = t0.elapsed().as_secs_f64();
    let planned = &report.grasps;

    let staging = staging_dir(&out, "plan");
    let written = write_plan_files(&staging, &object, &config, &report);
    if let Err(e) = written {
        let _ = std::fs::remove_dir_all(&staging);
        return Err(anyhow::Error::new(e)
            .context("nothing was replaced: the previous plan's files are as they were"));
    }
    // The old run's files all go, so that fewer grasps than before leave no stale grasp_<rank>.json.
    let installed = install_set(&out, &staging, &is_plan_file)
        .with_context(|| format!("moving the new plan into {}", out.display()));
    if installed.is_err() && !out.join(COMMIT_FILE).exists() {
        let _ = std::fs::remove_dir_all(&staging);
    }
    installed?;

    println!(
        "{}: {} grasps planned in {seconds:.1} s -> {}",
        object.name,
        planned.len(),
        out.display()
    );
    println!("{}", report.summary());
    println!(
        "rank  epsilon   volume  robust  turn°  lift  contacts  links            approach (az/el/roll, spread, standoff)"
    );
    for p in planned {
        let d = &p.definition;
        let links: Vec<String> = p.touching_links().iter().map(|l| l.label()).collect();
        println!(
            "{:>4}  {:>7.4}  {:>7.4}  {:>6}  {:>5}  {:>4}  {:>8}  {:<15}  {:>4.0}/{:>2.0}/{:>3.0}, {:.2} rad, {:.1} cm",
            d.rank,
            d.epsilon,
            d.volume,
            d.robustness.map_or("-".to_string(), |r| format!("{r:.2}")),
            p.stability
                .as_ref()
                .map_or("-".to_string(), |s| format!("{:.1}", s.close_turn_deg)),
            p.validation_lift.map_or("-", |l| if l { "yes" } else { "no" }),
            d.contacts,
            links.join("+"),
            p.approach.azimuth_deg,
            p.approach.elevation_deg,
            p.approach.roll_deg,
            p.approach.spread,
            p.approach.backoff * 100.0
        );
        if let Some(c) = p.capture {
            println!(
                "      capture {:.2}: the initial policy picks the object up in {} of {} draws from the uncertainty",
                c.rate,
                (c.rate * c.trials as f64).round(),
                c.trials
            );
        }
    }
    if planned.len() < a.top {
        eprintln!(
            "note: only {} of the {} requested grasps passed every filter (rejections.csv says why)",
            planned.len(),
            a.top
        );
    }
    Ok(())
}
