//! `pi2grasp plot DIR`: redraws every figure from the CSVs of the experiment folders under DIR.
//!
//! Every CSV of every experiment folder found is checked first (columns, values: see
//! `pi2grasp::experiments::inputs`); if anything is wrong, nothing is drawn and every existing PNG stays as
//! it was. Each folder is locked while it is checked and redrawn.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use pi2grasp::experiments::inputs::check_inputs;
use pi2grasp::experiments::{names, plot};
use pi2grasp::report::lock::OutputLock;

/// Options of `pi2grasp plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A `reproduce` output root (holding fig3/, fig4/, …) or one experiment folder.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
}

/// Runs it.
pub fn run(a: PlotArgs) -> Result<()> {
    if !a.dir.is_dir() {
        bail!("{} is not a folder", a.dir.display());
    }
    let mut targets: Vec<(&str, PathBuf)> = names()
        .into_iter()
        .map(|n| (n, a.dir.join(n)))
        .filter(|(_, d)| d.is_dir())
        .collect();
    if targets.is_empty() {
        let own = a.dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(n) = names().into_iter().find(|n| *n == own) {
            targets.push((n, a.dir.clone()));
        }
    }
    if targets.is_empty() {
        bail!(
            "{} holds no experiment folder ({})",
            a.dir.display(),
            names().join(", ")
        );
    }
    let mut locks = Vec::new();
    for (_, dir) in &targets {
        let lock = OutputLock::acquire(dir, 2)?;
        super::note_swept(&lock);
        locks.push(lock);
    }
    for (name, dir) in &targets {
        check_inputs(name, dir)
            .with_context(|| format!("{name} in {}: nothing was redrawn", dir.display()))?;
    }
    for (name, dir) in &targets {
        plot(name, dir).with_context(|| format!("redrawing {name} in {}", dir.display()))?;
        println!("redrew {}", dir.display());
    }
    drop(locks);
    Ok(())
}
