//! `pi2grasp bench`: simulation speed (filled in below).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

/// Options of `pi2grasp bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Output directory for bench.csv.
    #[arg(long, default_value = "results/bench")]
    pub out: PathBuf,
}

/// Runs the benchmark.
pub fn run(_a: BenchArgs) -> Result<()> {
    anyhow::bail!("bench: work in progress")
}
