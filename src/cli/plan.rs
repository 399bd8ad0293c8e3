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

use pi2grasp::planner::figure::draw_grasps;
use pi2grasp::planner::search::DEFAULT_MIN_ROBUSTNESS;
use pi2grasp::planner::{plan_grasps, save_grasps, PlannerConfig, RankBy};
use pi2grasp::render::draw_grasps_3d;
use pi2grasp::report::lock::OutputLock;
use pi2grasp::report::write_atomic;
use pi2grasp::scene::objects::load_object_scene;

/// The quality that orders the grasps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum RankArg {
    /// Ferrari–Canny ε, then volume.
    Epsilon,
    /// GWS volume, then ε.
    Volume,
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
}

/// Removes the files an earlier `plan` wrote in `out` (grasps.*, grasp_<rank>.json).
fn remove_plan_files(out: &std::path::Path) -> Result<()> {
    let entries = std::fs::read_dir(out).with_context(|| format!("reading {}", out.display()))?;
    for e in entries.filter_map(|e| e.ok()) {
        let name = e.file_name().to_string_lossy().into_owned();
        let ours = ["grasps.csv", "grasps.json", "grasps.png", "grasps_3d.png"]
            .contains(&name.as_str())
            || name
                .strip_prefix("grasp_")
                .and_then(|r| r.strip_suffix(".json"))
                .is_some_and(|r| !r.is_empty() && r.bytes().all(|b| b.is_ascii_digit()));
        if ours && e.path().is_file() {
            std::fs::remove_file(e.path())
                .with_context(|| format!("removing the old {}", e.path().display()))?;
        }
    }
    Ok(())
}

/// Runs the planner and writes its files.
pub fn run(a: PlanArgs) -> Result<()> {
    let config = PlannerConfig {
        top: a.top,
        rank_by: match a.rank_by {
            RankArg::Epsilon => RankBy::Epsilon,
            RankArg::Volume => RankBy::Volume,
        },
        preshape_margin: a.preshape_margin_cm / 100.0,
        validate: !a.no_validate,
        require_lift: a.require_lift,
        min_robustness: a.min_robustness,
        ..if a.fine {
            PlannerConfig::fine()
        } else {
            PlannerConfig::default()
        }
    };
    config.check()?;
    if !(1..=1000).contains(&a.top) {
        anyhow::bail!("--top = {}: expected an integer in 1..=1000", a.top);
    }
    if std::path::Path::new(&a.object).is_file() {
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
    let planned = plan_grasps(&object, &config);
    spinner.finish_and_clear();
    let planned = planned?;
    let seconds = t0.elapsed().as_secs_f64();
    // The old run's files go first, so that fewer grasps than before leave no stale grasp_<rank>.json.
    remove_plan_files(&out)?;

    let defs: Vec<_> = planned.iter().map(|p| p.definition.clone()).collect();
    save_grasps(&out.join("grasps.json"), &defs)?;
    for d in &defs {
        let path = out.join(format!("grasp_{}.json", d.rank));
        let text = serde_json::to_string_pretty(d)
            .with_context(|| format!("writing {}", path.display()))?;
        write_atomic(&path, text.as_bytes())?;
    }

    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record([
        "rank",
        "epsilon",
        "volume",
        "robustness",
        "contacts",
        "links",
        "simulated_contacts",
        "px",
        "py",
        "pz",
        "qw",
        "qx",
        "qy",
        "qz",
        "spread",
        "pre_f1",
        "pre_f2",
        "pre_f3",
        "grasp_f1",
        "grasp_f2",
        "grasp_f3",
        "object_in_palm_x",
        "object_in_palm_y",
        "object_in_palm_z",
        "azimuth_deg",
        "elevation_deg",
        "roll_deg",
        "backoff",
        "validation_error_mm",
        "validation_lift",
    ])?;
    for p in &planned {
        let d = &p.definition;
        let links: Vec<String> = p.touching_links().iter().map(|l| l.label()).collect();
        let opt = |v: Option<String>| v.unwrap_or_default();
        let mut row: Vec<String> = vec![
            d.rank.to_string(),
            format!("{:.6}", d.epsilon),
            format!("{:.6}", d.volume),
            opt(d.robustness.map(|r| format!("{r:.3}"))),
            d.contacts.to_string(),
            links.join("+"),
            p.simulated_contacts.to_string(),
        ];
        row.extend(d.palm_in_object.position.iter().map(|v| format!("{v:.6}")));
        row.extend(
            d.palm_in_object
                .quaternion
                .iter()
                .map(|v| format!("{v:.6}")),
        );
        row.push(format!("{:.6}", d.grasp[0]));
        row.extend(d.preshape[1..].iter().map(|v| format!("{v:.6}")));
        row.extend(d.grasp[1..].iter().map(|v| format!("{v:.6}")));
        row.extend(d.object_in_palm.iter().map(|v| format!("{v:.6}")));
        row.push(format!("{:.1}", p.approach.azimuth_deg));
        row.push(format!("{:.1}", p.approach.elevation_deg));
        row.push(format!("{:.1}", p.approach.roll_deg));
        row.push(format!("{:.4}", p.approach.backoff));
        row.push(opt(p.validation_error_mm.map(|e| format!("{e:.3}"))));
        row.push(opt(p.validation_lift.map(|l| l.to_string())));
        w.write_record(&row)?;
    }
    let csv_path = out.join("grasps.csv");
    let bytes = w
        .into_inner()
        .with_context(|| format!("writing {}", csv_path.display()))?;
    write_atomic(&csv_path, &bytes)?;

    let png = out.join("grasps.png");
    let title = format!(
        "{}: top {} grasps by {}",
        object.name,
        planned.len(),
        match config.rank_by {
            RankBy::Epsilon => "epsilon",
            RankBy::Volume => "volume",
        }
    );
    draw_grasps(&png, &title, &object.shape, &planned)
        .map_err(anyhow::Error::msg)
        .with_context(|| format!("drawing {}", png.display()))?;
    let png_3d = out.join("grasps_3d.png");
    draw_grasps_3d(
        &png_3d,
        &title,
        &object.scene,
        &defs,
        config.timing.duration / 2.0,
    )
    .with_context(|| format!("drawing {}", png_3d.display()))?;

    println!(
        "{}: {} grasps planned in {seconds:.1} s -> {}",
        object.name,
        planned.len(),
        out.display()
    );
    println!(
        "rank  epsilon   volume  robust  contacts  links            approach (az/el/roll, spread, standoff)"
    );
    for p in &planned {
        let d = &p.definition;
        let links: Vec<String> = p.touching_links().iter().map(|l| l.label()).collect();
        println!(
            "{:>4}  {:>7.4}  {:>7.4}  {:>6}  {:>8}  {:<15}  {:>4.0}/{:>2.0}/{:>3.0}, {:.2} rad, {:.1} cm",
            d.rank,
            d.epsilon,
            d.volume,
            d.robustness.map_or("-".to_string(), |r| format!("{r:.2}")),
            d.contacts,
            links.join("+"),
            p.approach.azimuth_deg,
            p.approach.elevation_deg,
            p.approach.roll_deg,
            p.approach.spread,
            p.approach.backoff * 100.0
        );
    }
    if planned.len() < a.top {
        eprintln!(
            "note: only {} of the {} requested grasps passed every filter",
            planned.len(),
            a.top
        );
    }
    Ok(())
}
