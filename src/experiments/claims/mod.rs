//! # The generated tables of results/README.md
//!
//! Each table is a pure function of the experiment folders under a results root (see [`super::analyse`]):
//! `pi2grasp analyse DIR` writes it between the README's `<!-- analyse:KEY begin -->` and
//! `<!-- analyse:KEY end -->` lines, and a test checks that the committed README holds what the committed
//! files give. Verdicts follow one rule ([`verdict`]), written at the top of results/README.md.
//!
//! Tables: `fig4` (Fig. 4B and 4C with tests fit for axial data), `objects` (the object benchmark)
//! (`claims/tables.rs`); the summary table's rows, one claim each, one function per experiment
//! (`claims/rows.rs`).
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

mod rows;
mod tables;

use std::path::Path;

use super::fig4::p_text;
use super::{read_csv, Result};
use crate::stats::{cohen_h, fisher_exact};
use rows::*;
use tables::*;

/// The significance level of every verdict.
pub const LEVEL: f64 = 0.05;

/// The smallest effect that counts as having the paper's direction: a correlation coefficient (or the mean
/// resultant's component along the expected direction) of 0.3, a moderate effect (Cohen 1988).
pub const MIN_EFFECT: f64 = 0.3;

/// A claim's verdict by the rule of results/README.md, from our test's p and its effect in the paper's
/// direction (a correlation, or the mean resultant length along the expected angle): **reproduced** when the
/// test of the same question (the same kind of test, or the one fit for the data where the paper's is not)
/// at a comparable n is significant at [`LEVEL`] with an effect of at least [`MIN_EFFECT`] in the paper's
/// direction; **direction only** when the effect reaches [`MIN_EFFECT`] but is not significant; **not
/// reproduced** otherwise.
pub fn verdict(p: f64, effect: f64) -> &'static str {
    let same_direction = effect >= MIN_EFFECT;
    if same_direction && p < LEVEL {
        "**reproduced**"
    } else if same_direction {
        "direction only"
    } else {
        "not reproduced"
    }
}

/// The tables, by marker key, for the experiment folders under `root` that exist.
pub(crate) fn tables(root: &Path) -> Result<Vec<(String, String)>> {
    let mut out = vec![("summary".to_string(), summary_table(root)?)];
    let fig4 = root.join("fig4");
    if fig4.join("adaptation.csv").is_file() {
        out.push(("fig4".to_string(), fig4_table(&fig4)?));
    }
    let objects = root.join("objects");
    if objects.join("objects.csv").is_file() {
        out.push(("objects".to_string(), objects_table(&objects)?));
    }
    // `table:NAME:K`: the K-th table of experiment NAME's summary, as `summary.md` has it.
    for (name, dir) in super::analyse::experiment_folders(root) {
        for (k, table) in summary_tables(&super::analyse::summary_text(name, &dir)?)
            .into_iter()
            .enumerate()
        {
            out.push((format!("table:{name}:{}", k + 1), table));
        }
    }
    Ok(out)
}

/// The markdown tables of a text (runs of lines that start with `|`), in order.
fn summary_tables(text: &str) -> Vec<String> {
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

/// The success of each evaluation position before learning (update 0) and after it (the last update) in
/// a session's `evaluation.csv`: pairs on the same positions.
fn first_last(session: &Path) -> Result<Vec<(bool, bool)>> {
    let rows: Vec<crate::session::EvaluationRow> = read_csv(&session.join("evaluation.csv"))?;
    let last = rows.iter().map(|r| r.update).max().unwrap_or(0);
    let at = |u: usize| -> Vec<(usize, bool)> {
        rows.iter()
            .filter(|r| r.update == u)
            .map(|r| (r.position, r.success))
            .collect()
    };
    let after = at(last);
    Ok(at(0)
        .into_iter()
        .filter_map(|(i, s)| after.iter().find(|a| a.0 == i).map(|a| (s, a.1)))
        .collect())
}

/// The sessions under `dir/sessions` whose folder name starts with `prefix`, sorted by name.
fn sessions_named(dir: &Path, prefix: &str) -> Result<Vec<std::path::PathBuf>> {
    let root = dir.join("sessions");
    let mut out: Vec<std::path::PathBuf> = std::fs::read_dir(&root)
        .map_err(|e| super::io(&root, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.join("evaluation.csv").is_file()
                && p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with(prefix))
        })
        .collect();
    out.sort();
    Ok(out)
}

/// Paired outcomes before → after: the two rates, McNemar's (b: only before succeeds, c: only after) and
/// Cohen's h of after against before.
struct Paired {
    n: usize,
    before: f64,
    after: f64,
    only_before: u64,
    only_after: u64,
    p: f64,
}

impl Paired {
    fn of(pairs: &[(bool, bool)]) -> Paired {
        let n = pairs.len();
        let rate = |f: fn(&(bool, bool)) -> bool| {
            pairs.iter().filter(|x| f(x)).count() as f64 / n.max(1) as f64
        };
        let (b, c, p) = super::analyse::mcnemar(pairs.iter().copied());
        Paired {
            n,
            before: rate(|x| x.0),
            after: rate(|x| x.1),
            only_before: b,
            only_after: c,
            p,
        }
    }

    /// Cohen's h of the second rate against the first (positive: the second is higher).
    fn h(&self) -> f64 {
        cohen_h(self.after, self.before)
    }

    /// "b only `first`, c only `second`, McNemar p, h".
    fn text(&self, first: &str, second: &str) -> String {
        format!(
            "{} only {first}, {} only {second}, McNemar {}, h = {:+.2}",
            self.only_before,
            self.only_after,
            p_text(self.p),
            self.h()
        )
    }
}

/// A level the paper reports (a rate of `paper_n` trials) against ours (`k` of `n`): Fisher's exact test at
/// the paper's n. **consistent** when the two do not differ at [`LEVEL`]; else higher or lower.
fn level_word(k: u64, n: u64, paper_rate: f64, paper_n: u64) -> String {
    let paper_k = (paper_rate * paper_n as f64).round() as u64;
    let p = fisher_exact(k, n, paper_k, paper_n);
    let ours = k as f64 / n.max(1) as f64;
    let word = if p >= LEVEL {
        "consistent with the paper's level"
    } else if ours > paper_rate {
        "higher than the paper's"
    } else {
        "lower than the paper's"
    };
    format!(
        "{word} ({k}/{n} vs {paper_k}/{paper_n}, Fisher {})",
        p_text(p)
    )
}

/// `k` of `n` as "0.97".
fn rate_of(pairs: &[(bool, bool)], after: bool) -> (u64, u64) {
    let k = pairs
        .iter()
        .filter(|x| if after { x.1 } else { x.0 })
        .count() as u64;
    (k, pairs.len() as u64)
}

/// The Summary table: one row per claim of the paper (and our own "beyond" rows) for which the experiment
/// folders exist, each number from the files, each verdict by the rules of results/README.md.
fn summary_table(root: &Path) -> Result<String> {
    let mut s =
        String::from("| claim (paper) | paper | ours | test | verdict |\n|---|---|---|---|---|\n");
    let mut push = |cells: [String; 5]| {
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    };
    type Rows = fn(&Path) -> Result<Vec<[String; 5]>>;
    fn one(row: fn(&Path) -> Result<[String; 5]>, dir: &Path) -> Result<Vec<[String; 5]>> {
        Ok(vec![row(dir)?])
    }
    // Each claim's folder, the file that says it ran, and its rows, in the order of the paper.
    let claims: [(&str, &str, Rows); 11] = [
        ("fig3", "learning_curves.csv", |d| fig3_rows(d, false)),
        ("fig3_literal", "learning_curves.csv", |d| {
            fig3_rows(d, true)
        }),
        ("fig4", "adaptation.csv", |d| one(fig4_row, d)),
        ("fig5", "span_summary.csv", fig5_rows),
        ("finger_swap", "trials.csv", |d| one(finger_swap_row, d)),
        ("fig6", "cells.csv", |d| one(fig6_row, d)),
        ("table1", "table1_per_seed.csv", table1_rows),
        ("fig7", "grasps.csv", |d| one(fig7_row, d)),
        ("optimizers", "comparison.csv", |d| one(optimizers_row, d)),
        ("uncertainty", "positions.csv", |d| one(uncertainty_row, d)),
        ("objects", "objects.csv", |d| one(objects_row, d)),
    ];
    for (name, file, rows) in claims {
        let dir = root.join(name);
        if dir.join(file).is_file() {
            for row in rows(&dir)? {
                push(row);
            }
        }
    }
    Ok(s)
}

/// Fig. 3 (or its literal ablation): initial level, learned level with the paired test, fresh positions.
#[cfg(test)]
mod tests {
    use super::{level_word, verdict, Paired};

    #[test]
    fn the_verdict_rule() {
        assert_eq!(verdict(0.01, 0.9), "**reproduced**");
        assert_eq!(verdict(0.2, 0.5), "direction only");
        assert_eq!(verdict(0.01, -0.9), "not reproduced");
        assert_eq!(verdict(0.01, 0.1), "not reproduced", "too small an effect");
        assert_eq!(verdict(f64::NAN, 0.5), "direction only");
    }

    #[test]
    fn a_level_is_judged_at_the_papers_n() {
        // 233 of 240 against the paper's 20 of 20: not distinguishable; 120 of 240 is.
        assert!(level_word(233, 240, 1.0, 20).starts_with("consistent"));
        assert!(level_word(120, 240, 1.0, 20).starts_with("lower"));
        assert!(level_word(240, 240, 0.5, 20).starts_with("higher"));
    }

    #[test]
    fn the_paired_test_finds_learning_and_not_shuffled_labels() {
        // 60 positions: 40 grasped before, 58 after, the 18 gained ones among the 20 missed before.
        let pairs: Vec<(bool, bool)> = (0..60).map(|i| (i < 40, i < 58)).collect();
        let learned = Paired::of(&pairs);
        assert!(learned.p < 1e-4 && learned.h() > 0.3);
        assert_eq!(verdict(learned.p, learned.h()), "**reproduced**");
        // The same outcomes with before/after swapped at random for each position: no direction left.
        let mut state = 12345u64;
        let shuffled: Vec<(bool, bool)> = pairs
            .iter()
            .map(|&(a, b)| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                if state >> 63 == 1 {
                    (b, a)
                } else {
                    (a, b)
                }
            })
            .collect();
        let s = Paired::of(&shuffled);
        assert!(s.p > 0.05, "shuffled labels: p = {}", s.p);
        assert_ne!(verdict(s.p, s.h()), "**reproduced**");
    }
}
