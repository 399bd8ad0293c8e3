//! Subcommands, one file each. Usage errors exit 2 (clap), run-time errors exit 1 (main).

mod analyse;
mod animate;
mod bench;
mod check;
mod conventions;
mod eval;
mod export;
mod grasp;
mod learn;
mod plan;
mod plot;
mod render;
mod reproduce;
mod rescore;

use anyhow::{bail, Result};
use clap::{Parser, Subcommand};

/// The `--threads` option: 1..=1024 worker threads, or all available cores when not given.
fn worker_threads(requested: Option<usize>) -> Result<usize> {
    match requested {
        Some(0) => bail!("--threads must be at least 1"),
        Some(t) if t > 1024 => bail!("--threads = {t}: expected at most 1024"),
        Some(t) => Ok(t),
        None => Ok(std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)),
    }
}

/// Notes on stderr the leftover temporary files removed when an output folder was locked.
fn note_swept(lock: &pi2grasp::report::lock::OutputLock) {
    for p in lock.swept() {
        note_swept_path(p);
    }
}

/// The note for one temporary file that taking a folder's lock removed.
fn note_swept_path(p: &std::path::Path) {
    eprintln!(
        "note: removed {}, a temporary file left by an interrupted run",
        p.display()
    );
}

/// The folder rule of `learn`, for a command that writes the files `ours` into `out` (`eval`, `render`):
/// other files there (hidden ones aside) are refused without `--force`, and so is an existing one of
/// `ours`; with `--force` the old ones of `ours` are removed before anything runs, so that a failed run
/// cannot leave an old result beside a new one.
fn check_out_folder(
    out: &std::path::Path,
    command: &str,
    ours: &[&str],
    force: bool,
) -> Result<()> {
    use anyhow::Context;
    let entries = std::fs::read_dir(out).with_context(|| format!("reading {}", out.display()))?;
    let mut foreign: Vec<String> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| !ours.contains(&n.as_str()) && !n.starts_with('.'))
        .collect();
    foreign.sort();
    if !foreign.is_empty() && !force {
        let mut shown: Vec<String> = foreign.iter().take(5).cloned().collect();
        if foreign.len() > 5 {
            shown.push(format!("and {} more", foreign.len() - 5));
        }
        bail!(
            "output folder {} holds files that are not {command}'s ({}); choose another --out or pass --force",
            out.display(),
            shown.join(", ")
        );
    }
    for name in ours {
        let old = out.join(name);
        if old.exists() {
            if !force {
                bail!(
                    "{} exists; choose another --out or pass --force to replace it",
                    old.display()
                );
            }
            std::fs::remove_file(&old)
                .with_context(|| format!("removing the old {} (--force)", old.display()))?;
        }
    }
    Ok(())
}

/// The paper's rotated Gaussian (Sec. V) from the `--alpha-deg`, `--sigma-major-cm` and `--sigma-minor-cm`
/// options of `eval` and `render`, each checked by name.
fn gaussian_from_args(
    alpha_deg: f64,
    sigma_major_cm: f64,
    sigma_minor_cm: f64,
) -> Result<pi2grasp::grasp::RotatedGaussian> {
    use pi2grasp::grasp::uncertainty::{check_alpha_deg, check_sigma_cm};
    check_sigma_cm("--sigma-major-cm", sigma_major_cm)?;
    check_sigma_cm("--sigma-minor-cm", sigma_minor_cm)?;
    check_alpha_deg("--alpha-deg", alpha_deg)?;
    Ok(pi2grasp::grasp::RotatedGaussian::new(
        sigma_major_cm / 100.0,
        sigma_minor_cm / 100.0,
        alpha_deg.to_radians(),
    )?)
}

/// Learning to grasp under uncertainty: a simulated Barrett WAM + BarrettHand learns, with PI², reach-and-grasp
/// motions that succeed although the object's position is uncertain (Stulp et al., ICRA 2011).
#[derive(Debug, Parser)]
#[command(name = "pi2grasp", version = conventions::VERSION, about, long_about = None)]
pub struct Cli {
    /// More log output on stderr (-v info, -vv debug).
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    pub verbose: u8,
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a PI² learning session (the paper's Sec. V-A/B): writes DIR/learning_curve.csv, policies, checkpoint.
    Learn(learn::LearnArgs),
    /// Evaluate a saved policy on sampled object positions: writes DIR/eval.csv.
    Eval(eval::EvalArgs),
    /// Export a policy's joint trajectory at the WAM's 500 Hz, checked against its joint limits.
    Export(export::ExportArgs),
    /// Measure simulation speed: writes DIR/bench.csv.
    Bench(bench::BenchArgs),
    /// Plan grasps for an object with grasp-wrench-space quality: writes DIR/grasps.csv, grasps.json, grasps.png,
    /// grasps_3d.png.
    Plan(plan::PlanArgs),
    /// Reproduce the paper's figures and tables: writes OUT/NAME/ (config, CSV, PNG, summary.md) per experiment.
    Reproduce(reproduce::ReproduceArgs),
    /// Execute a saved policy and draw a filmstrip of keyframes: writes DIR/filmstrip.png, filmstrip.csv.
    Render(render::RenderArgs),
    /// Redraw every figure from the CSVs of the experiment folders under DIR.
    Plot(plot::PlotArgs),
    /// Rewrite every summary.md and README.md's generated tables from the files under DIR (no simulation).
    Analyse(analyse::AnalyseArgs),
    /// Replay a session from its recorded roll-outs (no simulation) and re-score it with another success
    /// criterion; --out writes the per-update table as CSV.
    Rescore(rescore::RescoreArgs),
    /// Run the scripted grasp of the cylinder (reach, close, lift 10 cm, hold 2 s) and print its result.
    Grasp(grasp::GraspArgs),
    /// Compare every success rate of two result folders for a significant drop (CI regression): writes
    /// check.json, a JUnit file with --junit; exit 1 on a drop.
    Check(check::CheckArgs),
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) on stdout.
    Completions(conventions::CompletionsArgs),
    /// Print the man page (roff) on stdout.
    Man,
}

/// Sets up `tracing` on stderr.
pub fn init_logging(verbose: u8) {
    let level = match verbose {
        0 => "warn",
        1 => "info",
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(conventions::colour_on_stderr())
        .with_writer(std::io::stderr)
        .try_init();
}

/// Runs the parsed command.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Bench(a) => bench::run(a),
        Command::Grasp(a) => grasp::run(a),
        Command::Learn(a) => learn::run(a),
        Command::Eval(a) => eval::run(a),
        Command::Export(a) => export::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Analyse(a) => analyse::run(a),
        Command::Rescore(a) => rescore::run(a),
        // `render --animate FILE` is the animation (cli/animate.rs), else the filmstrip.
        Command::Render(a) => match a.animate.clone() {
            Some(file) => animate::run(&a, &file),
            None => render::run(a),
        },
        Command::Check(a) => check::run(a),
        Command::Completions(a) => conventions::completions(a),
        Command::Man => conventions::man(),
    }
}
