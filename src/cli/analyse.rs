//! `pi2grasp analyse DIR`: rewrites every `summary.md` and the generated tables of `DIR/README.md` from the
//! files of the experiment folders under DIR (or of DIR itself), with the same code `reproduce` runs after
//! its experiments, and the inline values and tables of the README and `docs/*.md` of the folder above DIR
//! that hold any (the project's own, when DIR is its `results/`). Nothing is simulated. Every CSV is checked first (as `plot` does); each folder is locked
//! while it is analysed. `--check` writes nothing and fails, naming the files, if any would change.

use std::path::PathBuf;

use anyhow::{bail, Context, Result};
use clap::Args;

use pi2grasp::experiments::analyse::{
    companion_texts, experiment_folders, missing_claims, readme_text, summary_text,
};
use pi2grasp::experiments::inputs::check_inputs;
use pi2grasp::experiments::names;
use pi2grasp::report::lock::OutputLock;

/// Options of `pi2grasp analyse`.
#[derive(Debug, Args)]
pub struct AnalyseArgs {
    /// A `reproduce` output root (holding fig3/, fig4/, …, and optionally README.md; the README.md and docs/*.md
    /// of the folder above it are rewritten too where they hold generated values) or one experiment folder.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Write nothing; exit 1 naming every file whose text would change.
    #[arg(long)]
    pub check: bool,
}

/// Runs it.
pub fn run(a: AnalyseArgs) -> Result<()> {
    if !a.dir.is_dir() {
        bail!("{} is not a folder", a.dir.display());
    }
    let mut targets = experiment_folders(&a.dir);
    let mut root = Some(a.dir.clone());
    if targets.is_empty() {
        let own = a.dir.file_name().and_then(|n| n.to_str()).unwrap_or("");
        if let Some(n) = names().into_iter().find(|n| *n == own) {
            targets.push((n, a.dir.clone()));
            root = None;
        }
    }
    if targets.is_empty() {
        bail!(
            "{} holds no experiment folder with a config.resolved.toml ({})",
            a.dir.display(),
            names().join(", ")
        );
    }
    let mut locks = Vec::new();
    if !a.check {
        for (_, dir) in &targets {
            let lock = OutputLock::acquire(dir, 2)?;
            super::note_swept(&lock);
            locks.push(lock);
        }
    }
    for (name, dir) in &targets {
        check_inputs(name, dir)
            .with_context(|| format!("{name} in {}: nothing was analysed", dir.display()))?;
    }
    // Everything is computed before anything is written.
    let mut texts: Vec<(PathBuf, String)> = Vec::new();
    for (name, dir) in &targets {
        let text = summary_text(name, dir)
            .with_context(|| format!("analysing {name} in {}", dir.display()))?;
        texts.push((dir.join("summary.md"), text));
    }
    if let Some(root) = root.filter(|r| r.join("README.md").is_file()) {
        let missing = missing_claims(&root);
        if !missing.is_empty() {
            eprintln!(
                "note: {} of the summary's claims have not run in {} (their rows say \"not run\"): no {}",
                missing.len(),
                root.display(),
                missing.join(", ")
            );
        }
        let text = readme_text(&root).context("rewriting the generated tables")?;
        texts.push((root.join("README.md"), text));
        texts.extend(companion_texts(&root).context("rewriting the values beside the results")?);
    }
    let mut changed = Vec::new();
    for (path, text) in &texts {
        let old = std::fs::read_to_string(path).unwrap_or_default();
        if old != *text {
            changed.push(path.display().to_string());
            if !a.check {
                pi2grasp::report::write_atomic(path, text.as_bytes())
                    .with_context(|| format!("writing {}", path.display()))?;
            }
        }
    }
    drop(locks);
    if a.check {
        if !changed.is_empty() {
            bail!(
                "{} of {} files differ from their analysis: {}",
                changed.len(),
                texts.len(),
                changed.join(", ")
            );
        }
        println!("{} files agree with their analysis", texts.len());
    } else {
        println!(
            "analysed {} files, {} changed{}",
            texts.len(),
            changed.len(),
            if changed.is_empty() {
                String::new()
            } else {
                format!(": {}", changed.join(", "))
            }
        );
    }
    Ok(())
}
