//! # The generated tables of results/README.md
//!
//! Each table is a pure function of the experiment folders under a results root (see [`super::analyse`]):
//! `pi2grasp analyse DIR` writes it between the README's `<!-- analyse:KEY begin -->` and
//! `<!-- analyse:KEY end -->` lines, and a test checks that the committed README holds what the committed
//! files give. Tables: `experiments` (the registry's experiments, what each reproduces and writes; it
//! needs no folder), `summary` (one row per claim, each experiment's own rows in the registry's claim
//! order, judged by [`super::claims::verdict`]), `fig4` (Fig. 4B and 4C with tests fit for axial data) and
//! `objects` (the object benchmark) ([`tables`]), `protocol` (each experiment's gate and start, from its
//! resolved file) and `runtime` (each run's wall time), with the prose's inline values ([`values`]).

pub(crate) mod tables;
pub(crate) mod values;

use std::path::Path;

use super::common::Result;
use super::registry;
use tables::{fig4_table, objects_table};
use values::{protocol_table, runtime_table};

/// The tables, by marker key, for the experiment folders under `root` that exist.
pub(crate) fn tables(root: &Path) -> Result<Vec<(String, String)>> {
    let mut out = vec![
        ("experiments".to_string(), experiments_table()),
        ("summary".to_string(), summary_table(root)?),
        ("protocol".to_string(), protocol_table(root)?),
        ("runtime".to_string(), runtime_table(root)?),
    ];
    let fig4 = root.join("fig4");
    if fig4.join("adaptation.csv").is_file() {
        out.push(("fig4".to_string(), fig4_table(&fig4)?));
    }
    let objects = root.join("objects");
    if objects.join("objects.csv").is_file() {
        out.push(("objects".to_string(), objects_table(&objects)?));
    }
    Ok(out)
}

/// The markdown tables of a text (runs of lines that start with `|`), in order.
pub(crate) fn summary_tables(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    let mut current = String::new();
    for line in text.lines() {
        if line.starts_with('|') {
            current.push_str(line);
            current.push('\n');
        } else if !current.is_empty() {
            out.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        out.push(current);
    }
    out
}

/// The summary table: every claim-bearing experiment's rows, in the registry's order (the paper's, then
/// beyond it); an experiment that has not run under `root` says so in its row, never dropped silently.
fn summary_table(root: &Path) -> Result<String> {
    let mut s =
        String::from("| claim (paper) | paper | ours | test | verdict |\n|---|---|---|---|---|\n");
    for e in registry::REGISTRY {
        let Some(claims) = e.claims() else { continue };
        let (name, dir) = (e.name(), root.join(e.name()));
        let rows = if dir.join(claims.ran).is_file() {
            (claims.rows)(&dir)?
        } else {
            vec![[
                format!("{name} (`reproduce {name}`)"),
                "—".into(),
                format!("not run: no {name}/{} in this folder", claims.ran),
                "—".into(),
                "not run".into(),
            ]]
        };
        for row in rows {
            s.push_str(&format!("| {} |\n", row.join(" | ")));
        }
    }
    Ok(s)
}

/// The claims of the summary whose experiment has not run under `root` (as `NAME/FILE`): their rows say
/// "not run", and `analyse` names them.
pub(crate) fn missing_claims(root: &Path) -> Vec<String> {
    registry::REGISTRY
        .iter()
        .filter_map(|e| e.claims().map(|c| (e.name(), c.ran)))
        .filter(|(name, file)| !root.join(name).join(file).is_file())
        .map(|(name, file)| format!("{name}/{file}"))
        .collect()
}

/// The experiments of the registry, in its order: name, what of the paper, what it measures, its files.
fn experiments_table() -> String {
    let mut s = String::from("| experiment | paper | what | files |\n|---|---|---|---|\n");
    for e in registry::REGISTRY {
        let (paper, what) = e.describe();
        let files: Vec<String> = e.files().iter().map(|f| format!("`{f}`")).collect();
        s.push_str(&format!(
            "| `{}` | {paper} | {what} | {} |\n",
            e.name(),
            files.join(", ")
        ));
    }
    s
}
