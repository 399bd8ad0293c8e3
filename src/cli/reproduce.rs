//! `pi2grasp reproduce`: the paper's figures and tables (Stulp et al. 2011, Sec. V), one folder each.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use anyhow::{bail, Context, Result};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use pi2grasp::experiments::{experiments_dir, names, prepare, Progress, RunOptions};
use pi2grasp::report::lock::OutputLock;

/// The help line of `reproduce`'s names, from the experiments' registry.
fn names_help() -> String {
    format!("Experiments to run ({}), or `all`", names().join(", "))
}

/// Options of `pi2grasp reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Experiments to run (any of the registry's, listed by `--help`), or `all`.
    #[arg(value_name = "NAME", required = true, help = names_help())]
    pub names: Vec<String>,
    /// Smoke-test scale (each experiment file's [quick] values): minutes for `all`, not the paper's numbers.
    #[arg(long)]
    pub quick: bool,
    /// Master seeds, comma-separated; every session runs once per seed (curves get 95 % bands).
    #[arg(long, value_delimiter = ',', default_value = "1")]
    pub seeds: Vec<u64>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output root: each experiment writes OUT/NAME/.
    #[arg(long, default_value = "results")]
    pub out: PathBuf,
    /// Folder of the experiment files NAME.toml.
    #[arg(long, default_value_os_t = experiments_dir())]
    pub experiments: PathBuf,
    /// Write into experiment folders that hold files `reproduce` did not write (with --emit-jobs: replace
    /// an existing FILE).
    #[arg(long)]
    pub force: bool,
    /// Run nothing: write the learning sessions still to run, one `pi2grasp learn …` command a line, to
    /// FILE (each with `--threads` as given here, default 1); a later `reproduce` reuses them.
    #[arg(long, value_name = "FILE")]
    pub emit_jobs: Option<PathBuf>,
}

struct Bar(ProgressBar);

impl Progress for Bar {
    fn set_total(&self, total: u64) {
        self.0.set_length(total);
    }
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
    fn note(&self, message: &str) {
        self.0.set_message(message.to_string());
    }
}

/// Runs it.
pub fn run(a: ReproduceArgs) -> Result<()> {
    let threads = super::worker_threads(a.threads)?;
    let mut seeds = a.seeds.clone();
    seeds.sort_unstable();
    seeds.dedup();
    if seeds.len() != a.seeds.len() {
        bail!("--seeds {:?}: a seed is given twice", a.seeds);
    }
    if seeds.len() > 100 {
        bail!("--seeds: at most 100 seeds");
    }
    if let Some(s) = seeds.iter().find(|s| **s > i64::MAX as u64) {
        bail!(
            "--seeds: {s} is out of range: expected integers in 0..={} (TOML's integer range: config.resolved.toml must hold them)",
            i64::MAX
        );
    }
    let stop = Arc::new(AtomicBool::new(false));
    let opts = RunOptions {
        out: a.out.clone(),
        experiments_dir: a.experiments.clone(),
        quick: a.quick,
        seeds: a.seeds.clone(),
        force: a.force,
        stop: stop.clone(),
    };
    if a.out.exists() && !a.out.is_dir() {
        bail!("--out {}: exists and is not a folder", a.out.display());
    }
    // Every experiment folder this run writes is locked for the whole run, before it is checked (a second
    // writer is refused at once; unknown names are refused by `prepare`, and folders created only for the
    // lock are removed again when it fails).
    let mut locks = Vec::new();
    for name in names()
        .into_iter()
        .filter(|n| a.names.iter().any(|x| x == "all" || x == n))
    {
        let lock = OutputLock::acquire(&a.out.join(name), 3)?;
        super::note_swept(&lock);
        locks.push(lock);
    }
    // Everything is checked before anything runs: names, experiment files, output folders.
    let plan = prepare(&a.names, &opts)?;
    if let Some(file) = &a.emit_jobs {
        return emit_jobs(file, &plan, &opts, a.threads.unwrap_or(1), a.force);
    }
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || {
            if stop.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\nstopping after the current update (Ctrl-C again to quit now)...");
        });
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("starting worker threads")?;
    eprintln!(
        "pi2grasp reproduce: {} ({} scale), seeds {:?}, {threads} threads -> {}",
        plan.iter().map(|p| p.name).collect::<Vec<_>>().join(", "),
        if a.quick { "quick" } else { "paper" },
        a.seeds,
        a.out.display()
    );
    let style = ProgressStyle::with_template(
        "{prefix:>12} {bar:30} {pos}/{len} roll-outs {msg} [{elapsed} < {eta}]",
    )
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    let total = std::time::Instant::now();
    for p in &plan {
        let bar = ProgressBar::with_draw_target(Some(0), super::conventions::progress_target())
            .with_style(style.clone());
        bar.set_prefix(p.name);
        let start = std::time::Instant::now();
        let result = pool.install(|| p.run(&opts, &Bar(bar.clone())));
        bar.finish_and_clear();
        result.with_context(|| format!("experiment {}", p.name))?;
        println!(
            "{:>12}: done in {:.1} s -> {}/summary.md",
            p.name,
            start.elapsed().as_secs_f64(),
            p.dir.display()
        );
    }
    if plan.len() > 1 {
        println!(
            "{:>12}: {} experiments in {:.1} s",
            "total",
            plan.len(),
            total.elapsed().as_secs_f64()
        );
    }
    drop(locks);
    Ok(())
}

/// `--emit-jobs FILE`: the sessions as command lines.
fn emit_jobs(
    file: &std::path::Path,
    plan: &[pi2grasp::experiments::Prepared],
    opts: &RunOptions,
    threads: usize,
    force: bool,
) -> Result<()> {
    use pi2grasp::experiments::jobs::{plan_inputs, session_jobs, write_job_lines};
    // Everything about FILE and the paths its lines hold is checked before any session's configuration is
    // written.
    if file.is_dir() {
        bail!("--emit-jobs {}: is a folder", file.display());
    }
    if file.symlink_metadata().is_ok() && !force {
        bail!(
            "--emit-jobs {}: exists; choose another file or pass --force to replace it",
            file.display()
        );
    }
    let parent = file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !parent.is_dir() {
        bail!(
            "--emit-jobs {}: its folder {} does not exist",
            file.display(),
            parent.display()
        );
    }
    let bin = std::env::current_exe().context("finding the pi2grasp binary's path")?;
    let cwd = std::env::current_dir().context("finding the working directory")?;
    for (what, path) in [
        ("--out", opts.out.as_path()),
        ("the working directory", cwd.as_path()),
        ("the pi2grasp binary's path", bin.as_path()),
    ] {
        if path.to_string_lossy().chars().any(|c| c.is_control()) {
            bail!(
                "{what} {:?} holds a line break or another control character: the job file holds one \
                 command a line, and such a path would break it; choose another",
                path
            );
        }
    }
    plan_inputs(plan, opts)?;
    let jobs = session_jobs(plan, opts);
    let lines = write_job_lines(&jobs, &bin, threads)?;
    let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
    pi2grasp::report::write_atomic(file, text.as_bytes())?;
    println!(
        "{} learning session(s) to run -> {} (one `pi2grasp learn` a line, {threads} thread(s) each); \
         run them, then the same `pi2grasp reproduce` without --emit-jobs analyses and draws",
        lines.len(),
        file.display()
    );
    Ok(())
}
