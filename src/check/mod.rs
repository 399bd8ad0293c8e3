//! # Regression checks of success rates between two result folders
//!
//! `pi2grasp check BASELINE CANDIDATE` asks whether a change (a model, a grasp, an optimiser, the code)
//! lowered any success rate. It reads every success rate both folders hold (`tables`: a `learn`
//! session's evaluation per update, an `eval`, `reproduce` experiments), cell by cell, and tests each for a
//! drop with an exact one-sided test ([`stats`]): McNemar's on the discordant pairs when both runs tried
//! the same positions (the same trial ids with the same object places), Fisher's on the counts otherwise.
//! Holm's correction holds the family-wise false-alarm rate over all cells at α, and an optional margin
//! lets only a drop larger than it alarm. Two runs of the same seed and code give the same trials, so no
//! discordant pair and p = 1 in every cell.
//!
//! [`Check::junit`] gives a JUnit XML report (one test case per cell, a failure for a drop) that CI systems
//! display.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011
//!   (the success rates: the 3 mm criterion on evaluation positions).
//! - The tests' references are in [`stats`].

pub mod stats;
pub(crate) mod tables;

use std::collections::BTreeMap;
use std::path::Path;

use serde::Serialize;

pub use tables::{input_files, read_cells, Cell, FolderCells, Outcomes, Trial};

/// What can go wrong reading the folders (a drop is not an error: it is a result).
#[derive(Debug, thiserror::Error)]
pub enum CheckError {
    /// A folder or file that cannot be read.
    #[error("{path}: {reason}")]
    Folder {
        /// The path.
        path: String,
        /// Why.
        reason: String,
    },
    /// A CSV file that is not what its header says.
    #[error("{file}, line {line}: {reason}")]
    Format {
        /// The file.
        file: String,
        /// Its line (1 = the header).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The two folders share no success rate.
    #[error("{baseline} and {candidate} have no success rate in common (baseline: {nb} cells, candidate: {nc}){empty}; compare folders of the same kind (two learn sessions, two eval folders, two reproduce outputs)")]
    NothingInCommon {
        /// The baseline folder.
        baseline: String,
        /// The candidate folder.
        candidate: String,
        /// Cells of the baseline.
        nb: usize,
        /// Cells of the candidate.
        nc: usize,
        /// The tables with a header and no rows, as "; F holds no trials" (empty when none).
        empty: String,
    },
    /// A bad α or margin.
    #[error("{0}")]
    Option(String),
}

/// What a check expects of the candidate, and so which change fails it (`--expect`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Expect {
    /// A regression test: one-sided tests of a drop; the check fails on any significant drop.
    #[default]
    Drop,
    /// An assertion of improvement: one-sided tests of a gain; the check passes only when at least one
    /// cell gained significantly (and fails otherwise, also when nothing changed).
    Gain,
    /// Two-sided tests; the check fails on any significant change, a drop or a gain.
    Any,
}

impl Expect {
    /// As given on the command line.
    pub fn as_str(self) -> &'static str {
        match self {
            Expect::Drop => "drop",
            Expect::Gain => "gain",
            Expect::Any => "any",
        }
    }

    /// Whether this is the default (`drop`): then the reports are exactly those of a check without
    /// `--expect`.
    pub fn is_drop(&self) -> bool {
        *self == Expect::Drop
    }
}

/// Options of a check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckOptions {
    /// The family-wise false-alarm rate, (0, 1).
    pub alpha: f64,
    /// The practical margin, [0, 1): only a change larger than this can alarm (a drop under `drop`, a
    /// gain under `gain`, either under `any`).
    pub margin: f64,
    /// The direction tested.
    pub expect: Expect,
}

impl Default for CheckOptions {
    fn default() -> Self {
        CheckOptions {
            alpha: 0.05,
            margin: 0.0,
            expect: Expect::Drop,
        }
    }
}

/// Successes of n.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Count {
    /// Successes.
    pub successes: u64,
    /// Trials.
    pub n: u64,
    /// successes / n.
    pub rate: f64,
}

impl Count {
    fn new(successes: u64, n: u64) -> Count {
        Count {
            successes,
            n,
            rate: if n == 0 {
                f64::NAN
            } else {
                successes as f64 / n as f64
            },
        }
    }
}

/// A cell's verdict.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// No change beyond the margin in the direction tested.
    Ok,
    /// Lower by more than the margin, but not significantly after the correction (`drop`, `any`).
    Lower,
    /// A significant drop (`drop`, `any`).
    Drop,
    /// Higher by more than the margin, but not significantly after the correction (`gain`, `any`).
    Higher,
    /// A significant gain (`gain`, `any`).
    Gain,
}

impl Verdict {
    /// As printed.
    pub fn as_str(self) -> &'static str {
        match self {
            Verdict::Ok => "ok",
            Verdict::Lower => "lower (n.s.)",
            Verdict::Drop => "DROP",
            Verdict::Higher => "higher (n.s.)",
            Verdict::Gain => "GAIN",
        }
    }
}

/// The test of one cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellResult {
    /// The cell's name (file, key, outcome).
    pub cell: String,
    /// The file, relative to each folder.
    pub file: String,
    /// The key within the file.
    pub key: String,
    /// The outcome column.
    pub outcome: String,
    /// `"mcnemar"` (paired, exact) or `"fisher"` (counts, exact).
    pub test: &'static str,
    /// The baseline's successes.
    pub baseline: Count,
    /// The candidate's.
    pub candidate: Count,
    /// Paired: trials that succeed in the baseline only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub baseline_only: Option<u64>,
    /// Paired: trials that succeed in the candidate only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub candidate_only: Option<u64>,
    /// The successes the margin credited the candidate with (⌈margin·n⌉; under `gain`, the baseline is
    /// credited with as many; under `any`, each side in its own one-sided test).
    pub margin_credit: u64,
    /// The p value of the change tested: one-sided of a drop (`drop`), of a gain (`gain`), two-sided
    /// (`any`: twice the smaller one-sided p, at most 1).
    pub p: f64,
    /// Holm's adjusted p value.
    pub p_holm: f64,
    /// The verdict.
    pub verdict: Verdict,
}

/// A whole check: every common cell's test, and the cells only one folder has.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The baseline folder, as given.
    pub baseline: String,
    /// The candidate folder, as given.
    pub candidate: String,
    /// α.
    pub alpha: f64,
    /// The margin.
    pub margin: f64,
    /// The direction tested (absent for `drop`, the default).
    #[serde(skip_serializing_if = "Expect::is_drop")]
    pub expect: Expect,
    /// The multiple-comparison correction (`"holm"`).
    pub correction: &'static str,
    /// Cells compared, in name order.
    pub cells: Vec<CellResult>,
    /// Cells of the baseline the candidate lacks (reported, not a failure).
    pub only_in_baseline: Vec<String>,
    /// Cells of the candidate the baseline lacks.
    pub only_in_candidate: Vec<String>,
    /// Significant drops.
    pub drops: usize,
    /// Significant gains (absent for `drop`, which does not test them).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gains: Option<usize>,
    /// The check's result: no significant drop (`drop`); at least one significant gain (`gain`); no
    /// significant change (`any`).
    pub passed: bool,
}

/// The paired discordant counts (b: baseline only, c: candidate only) when `a` and `b` hold the same trial
/// ids with the same object places, else `None`. A place that is not a finite number (NaN) matches none,
/// so a cell holding one is tested unpaired.
fn paired(a: &Outcomes, b: &Outcomes) -> Option<(u64, u64, u64)> {
    let (Outcomes::Trials(ta), Outcomes::Trials(tb)) = (a, b) else {
        return None;
    };
    if ta.len() != tb.len() || ta.is_empty() {
        return None;
    }
    let by_id: BTreeMap<&str, &Trial> = tb.iter().map(|t| (t.id.as_str(), t)).collect();
    let (mut only_a, mut only_b) = (0, 0);
    for t in ta {
        let u = by_id.get(t.id.as_str())?;
        if t.place.len() != u.place.len()
            || t.place.iter().chain(&u.place).any(|x| !x.is_finite())
            || t.place
                .iter()
                .zip(&u.place)
                .any(|(x, y)| (x - y).abs() > 1e-9)
        {
            return None;
        }
        match (t.success, u.success) {
            (true, false) => only_a += 1,
            (false, true) => only_b += 1,
            _ => {}
        }
    }
    Some((only_a, only_b, ta.len() as u64))
}

/// Tests one cell present in both folders (before the correction: `p_holm` = `p`). A gain is tested as a
/// drop with the folders' roles swapped (the margin then credits the baseline); `any` doubles the smaller
/// one-sided p value.
fn test_cell(name: &str, a: &Cell, b: &Cell, margin: f64, expect: Expect) -> CellResult {
    let (ka, na) = a.data.counts();
    let (kb, nb) = b.data.counts();
    let (test, p_drop, p_gain, credit, bo, co) = match paired(&a.data, &b.data) {
        Some((only_a, only_b, n)) => {
            let credit = stats::margin_credit(margin, n);
            let p_drop = stats::mcnemar_drop(only_a, only_b + credit);
            let p_gain = stats::mcnemar_drop(only_b, only_a + credit);
            (
                "mcnemar",
                p_drop,
                p_gain,
                credit,
                Some(only_a),
                Some(only_b),
            )
        }
        None => {
            let credit = stats::margin_credit(margin, nb);
            let p_drop = stats::fisher_drop(ka, na, (kb + credit).min(nb), nb);
            let credit_a = stats::margin_credit(margin, na);
            let p_gain = stats::fisher_drop(kb, nb, (ka + credit_a).min(na), na);
            ("fisher", p_drop, p_gain, credit, None, None)
        }
    };
    let p = match expect {
        Expect::Drop => p_drop,
        Expect::Gain => p_gain,
        Expect::Any => (2.0 * p_drop.min(p_gain)).min(1.0),
    };
    CellResult {
        cell: name.to_string(),
        file: a.file.clone(),
        key: a.key.clone(),
        outcome: a.outcome.clone(),
        test,
        baseline: Count::new(ka, na),
        candidate: Count::new(kb, nb),
        baseline_only: bo,
        candidate_only: co,
        margin_credit: credit,
        p,
        p_holm: p,
        verdict: Verdict::Ok,
    }
}

/// Compares the cells of two folders already read.
pub(crate) fn compare_cells(
    baseline: &str,
    candidate: &str,
    a: &BTreeMap<String, Cell>,
    b: &BTreeMap<String, Cell>,
    opts: CheckOptions,
) -> Result<Check, CheckError> {
    if !(opts.alpha > 0.0 && opts.alpha < 1.0) {
        return Err(CheckError::Option(format!(
            "--alpha = {}: expected a false-alarm rate in (0, 1)",
            opts.alpha
        )));
    }
    if !(0.0..1.0).contains(&opts.margin) {
        return Err(CheckError::Option(format!(
            "--margin = {}: expected a drop in success rate in [0, 1)",
            opts.margin
        )));
    }
    let mut cells: Vec<CellResult> = a
        .iter()
        .filter_map(|(name, ca)| {
            b.get(name)
                .map(|cb| test_cell(name, ca, cb, opts.margin, opts.expect))
        })
        .collect();
    if cells.is_empty() {
        return Err(CheckError::NothingInCommon {
            baseline: baseline.to_string(),
            candidate: candidate.to_string(),
            nb: a.len(),
            nc: b.len(),
            empty: String::new(),
        });
    }
    let adjusted = stats::holm(&cells.iter().map(|c| c.p).collect::<Vec<_>>());
    for (c, p_holm) in cells.iter_mut().zip(adjusted) {
        c.p_holm = p_holm;
        let drop = c.baseline.rate - c.candidate.rate;
        let significant = p_holm <= opts.alpha;
        let lower = drop > opts.margin + 1e-12;
        let higher = -drop > opts.margin + 1e-12;
        c.verdict = match opts.expect {
            Expect::Drop if significant => Verdict::Drop,
            Expect::Drop if lower => Verdict::Lower,
            Expect::Gain if significant => Verdict::Gain,
            Expect::Gain if higher => Verdict::Higher,
            // Two-sided: the direction of a significant change is that of the smaller one-sided p, which
            // is the side the rates moved to.
            Expect::Any if significant && drop > 0.0 => Verdict::Drop,
            Expect::Any if significant => Verdict::Gain,
            Expect::Any if lower => Verdict::Lower,
            Expect::Any if higher => Verdict::Higher,
            _ => Verdict::Ok,
        };
    }
    let drops = cells.iter().filter(|c| c.verdict == Verdict::Drop).count();
    let gains = cells.iter().filter(|c| c.verdict == Verdict::Gain).count();
    let passed = match opts.expect {
        Expect::Drop => drops == 0,
        Expect::Gain => gains > 0,
        Expect::Any => drops == 0 && gains == 0,
    };
    Ok(Check {
        baseline: baseline.to_string(),
        candidate: candidate.to_string(),
        alpha: opts.alpha,
        margin: opts.margin,
        expect: opts.expect,
        correction: "holm",
        cells,
        only_in_baseline: a.keys().filter(|k| !b.contains_key(*k)).cloned().collect(),
        only_in_candidate: b.keys().filter(|k| !a.contains_key(*k)).cloned().collect(),
        drops,
        gains: (!opts.expect.is_drop()).then_some(gains),
        passed,
    })
}

/// Reads both folders and compares them.
pub fn check_folders(
    baseline: &Path,
    candidate: &Path,
    opts: CheckOptions,
) -> Result<Check, CheckError> {
    let a = read_cells(baseline)?;
    let b = read_cells(candidate)?;
    let compared = compare_cells(
        &baseline.display().to_string(),
        &candidate.display().to_string(),
        &a.cells,
        &b.cells,
        opts,
    );
    match compared {
        Err(CheckError::NothingInCommon {
            baseline: bn,
            candidate: cn,
            nb,
            nc,
            ..
        }) => {
            // Name the tables that were written without a row: the likely cause.
            let empty: Vec<String> = [(baseline, &a.empty), (candidate, &b.empty)]
                .iter()
                .flat_map(|(root, files)| files.iter().map(|f| root.join(f).display().to_string()))
                .collect();
            let empty = if empty.is_empty() {
                String::new()
            } else {
                format!(
                    "; {} {} a header and no rows (nothing was evaluated)",
                    empty.join(", "),
                    if empty.len() == 1 { "holds" } else { "hold" }
                )
            };
            Err(CheckError::NothingInCommon {
                baseline: bn,
                candidate: cn,
                nb,
                nc,
                empty,
            })
        }
        other => other,
    }
}

/// `text` with XML's five special characters escaped (for attributes and text alike).
fn xml_escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\'' => s.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => {}
            c => s.push(c),
        }
    }
    s
}

fn rate_text(c: &Count) -> String {
    format!("{}/{} = {:.3}", c.successes, c.n, c.rate)
}

impl Check {
    /// One line per cell: what was compared and how.
    pub fn describe(c: &CellResult) -> String {
        let pairs = match (c.baseline_only, c.candidate_only) {
            (Some(b), Some(k)) => format!(", discordant {b} baseline-only / {k} candidate-only"),
            _ => String::new(),
        };
        format!(
            "baseline {}, candidate {} ({}{pairs}, margin credit {}): p = {:.3e}, Holm p = {:.3e}",
            rate_text(&c.baseline),
            rate_text(&c.candidate),
            c.test,
            c.margin_credit,
            c.p,
            c.p_holm
        )
    }

    /// The JUnit XML report: a test suite of one test case per cell (class name: the file, name: key and
    /// outcome), a `<failure>` for a cell that fails the check (a significant drop under `drop`; a
    /// significant drop or gain under `any`), `<skipped>` for a baseline cell the candidate lacks. Under
    /// `gain` the cells do not fail one by one: one more test case, `expect gain`, fails when no cell
    /// gained significantly.
    pub fn junit(&self) -> String {
        let failing = |v: Verdict| match self.expect {
            Expect::Drop => v == Verdict::Drop,
            Expect::Gain => false,
            Expect::Any => v == Verdict::Drop || v == Verdict::Gain,
        };
        let summary = self.expect == Expect::Gain;
        let failures = self.cells.iter().filter(|c| failing(c.verdict)).count()
            + usize::from(summary && !self.passed);
        let tests = self.cells.len() + self.only_in_baseline.len() + usize::from(summary);
        let mut x = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        x.push_str(&format!(
            "<testsuites name=\"pi2grasp check\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\">\n"
        ));
        x.push_str(&format!(
            "  <testsuite name=\"{}\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\" skipped=\"{}\">\n",
            xml_escape(&format!("check {} vs {}", self.baseline, self.candidate)),
            self.only_in_baseline.len()
        ));
        let expect = if self.expect.is_drop() {
            String::new()
        } else {
            format!(
                "<property name=\"expect\" value=\"{}\"/>",
                self.expect.as_str()
            )
        };
        x.push_str(&format!(
            "    <properties><property name=\"alpha\" value=\"{}\"/><property name=\"margin\" value=\"{}\"/><property name=\"correction\" value=\"holm\"/>{expect}</properties>\n",
            self.alpha, self.margin
        ));
        for c in &self.cells {
            let name = if c.key.is_empty() {
                c.outcome.clone()
            } else {
                format!("{} {}", c.key, c.outcome)
            };
            x.push_str(&format!(
                "    <testcase classname=\"{}\" name=\"{}\" time=\"0\">",
                xml_escape(&c.file),
                xml_escape(&name)
            ));
            if failing(c.verdict) {
                let (kind, moved) = if c.verdict == Verdict::Drop {
                    ("drop", "dropped")
                } else {
                    ("gain", "rose")
                };
                x.push_str(&format!(
                    "\n      <failure type=\"{kind}\" message=\"{}\">{}</failure>\n    ",
                    xml_escape(&format!(
                        "success rate {moved} from {:.3} to {:.3} (Holm p = {:.3e} ≤ α = {})",
                        c.baseline.rate, c.candidate.rate, c.p_holm, self.alpha
                    )),
                    xml_escape(&Check::describe(c))
                ));
            } else {
                x.push_str(&format!(
                    "<system-out>{}</system-out>",
                    xml_escape(&Check::describe(c))
                ));
            }
            x.push_str("</testcase>\n");
        }
        if summary {
            x.push_str("    <testcase classname=\"check\" name=\"expect gain\" time=\"0\">");
            if self.passed {
                x.push_str(&format!(
                    "<system-out>{} of {} cells gained significantly</system-out>",
                    self.gains.unwrap_or(0),
                    self.cells.len()
                ));
            } else {
                x.push_str(&format!(
                    "\n      <failure type=\"no-gain\" message=\"{}\"/>\n    ",
                    xml_escape(&format!(
                        "no cell of {} gained significantly (one-sided exact tests, Holm α = {})",
                        self.cells.len(),
                        self.alpha
                    ))
                ));
            }
            x.push_str("</testcase>\n");
        }
        for name in &self.only_in_baseline {
            x.push_str(&format!(
                "    <testcase classname=\"missing\" name=\"{}\" time=\"0\"><skipped message=\"the candidate has no such cell\"/></testcase>\n",
                xml_escape(name)
            ));
        }
        x.push_str("  </testsuite>\n</testsuites>\n");
        x
    }

    /// The table printed by `pi2grasp check`: cell, baseline, candidate, test, p, Holm p, verdict.
    pub fn table(&self) -> String {
        let rows: Vec<[String; 6]> = self
            .cells
            .iter()
            .map(|c| {
                [
                    c.cell.clone(),
                    format!("{}/{}", c.baseline.successes, c.baseline.n),
                    format!("{}/{}", c.candidate.successes, c.candidate.n),
                    c.test.to_string(),
                    format!("{:.3e} / {:.3e}", c.p, c.p_holm),
                    c.verdict.as_str().to_string(),
                ]
            })
            .collect();
        let head = [
            "cell",
            "baseline",
            "candidate",
            "test",
            "p / Holm p",
            "verdict",
        ];
        let mut w: Vec<usize> = head.iter().map(|h| h.chars().count()).collect();
        for r in &rows {
            for (i, v) in r.iter().enumerate() {
                w[i] = w[i].max(v.chars().count());
            }
        }
        let line = |r: &[String]| {
            r.iter()
                .enumerate()
                .map(|(i, v)| format!("{v:<width$}", width = w[i]))
                .collect::<Vec<_>>()
                .join("  ")
                .trim_end()
                .to_string()
        };
        let mut out = line(&head.map(String::from));
        out.push('\n');
        for r in &rows {
            out.push_str(&line(r));
            out.push('\n');
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trials(succ: &[bool], shift: f64) -> Cell {
        Cell {
            file: "eval.csv".into(),
            key: String::new(),
            outcome: "success".into(),
            data: Outcomes::Trials(
                succ.iter()
                    .enumerate()
                    .map(|(i, &s)| Trial {
                        id: i.to_string(),
                        place: vec![0.5 + shift + i as f64 * 1e-3, 0.0],
                        success: s,
                    })
                    .collect(),
            ),
        }
    }

    fn one(c: Cell) -> BTreeMap<String, Cell> {
        BTreeMap::from([(c.name(), c)])
    }

    #[test]
    fn identical_cells_never_alarm_and_a_clear_drop_does() {
        let good: Vec<bool> = (0..40).map(|i| i % 10 != 0).collect();
        let bad: Vec<bool> = (0..40).map(|i| i % 2 == 0 && i % 10 != 0).collect();
        let a = one(trials(&good, 0.0));
        let same = compare_cells("a", "b", &a, &a, CheckOptions::default()).unwrap();
        assert!(same.passed);
        assert_eq!(same.cells[0].test, "mcnemar");
        assert_eq!(same.cells[0].p, 1.0);
        let worse = compare_cells(
            "a",
            "b",
            &a,
            &one(trials(&bad, 0.0)),
            CheckOptions::default(),
        );
        let worse = worse.unwrap();
        assert!(!worse.passed);
        assert_eq!(worse.cells[0].baseline_only, Some(20));
        assert_eq!(worse.cells[0].candidate_only, Some(0));
        // Positions moved: unpaired, Fisher on 36/40 vs 16/40.
        let moved = compare_cells(
            "a",
            "b",
            &a,
            &one(trials(&bad, 0.01)),
            CheckOptions::default(),
        );
        let moved = moved.unwrap();
        assert_eq!(moved.cells[0].test, "fisher");
        assert!((moved.cells[0].p - stats::fisher_drop(36, 40, 16, 40)).abs() < 1e-15);
        // A margin larger than the drop (0.5) cannot alarm.
        let lenient = CheckOptions {
            alpha: 0.05,
            margin: 0.55,
            expect: Expect::Drop,
        };
        let m = compare_cells("a", "b", &a, &one(trials(&bad, 0.0)), lenient).unwrap();
        assert!(m.passed);
        assert_eq!(m.cells[0].verdict, Verdict::Ok);
        assert_eq!(m.cells[0].margin_credit, 22);
    }

    #[test]
    fn expect_gain_passes_only_on_a_gain_and_any_fails_on_either_change() {
        let good: Vec<bool> = (0..40).map(|i| i % 10 != 0).collect();
        let bad: Vec<bool> = (0..40).map(|i| i % 2 == 0 && i % 10 != 0).collect();
        let (good, bad) = (one(trials(&good, 0.0)), one(trials(&bad, 0.0)));
        let with = |expect| CheckOptions {
            expect,
            ..CheckOptions::default()
        };
        let gain = compare_cells("a", "b", &bad, &good, with(Expect::Gain)).unwrap();
        assert!(gain.passed);
        assert_eq!(gain.cells[0].verdict, Verdict::Gain);
        assert_eq!(gain.gains, Some(1));
        // The same p as a drop with the folders swapped.
        let swapped = compare_cells("b", "a", &good, &bad, CheckOptions::default()).unwrap();
        assert_eq!(gain.cells[0].p, swapped.cells[0].p);
        // No change, and a drop, are not gains.
        assert!(
            !compare_cells("a", "a", &good, &good, with(Expect::Gain))
                .unwrap()
                .passed
        );
        let dropped = compare_cells("a", "b", &good, &bad, with(Expect::Gain)).unwrap();
        assert!(!dropped.passed);
        assert_eq!(dropped.cells[0].verdict, Verdict::Ok);
        assert!(!dropped.junit().contains("type=\"drop\""));
        assert_eq!(dropped.junit().matches("type=\"no-gain\"").count(), 1);
        // Two-sided: twice the one-sided p, both directions fail, no change passes.
        let any_gain = compare_cells("a", "b", &bad, &good, with(Expect::Any)).unwrap();
        assert!(!any_gain.passed);
        assert_eq!(any_gain.cells[0].verdict, Verdict::Gain);
        assert_eq!(any_gain.cells[0].p, (2.0 * gain.cells[0].p).min(1.0));
        let any_drop = compare_cells("a", "b", &good, &bad, with(Expect::Any)).unwrap();
        assert_eq!(any_drop.cells[0].verdict, Verdict::Drop);
        assert_eq!(
            any_drop.junit().matches("<failure type=\"drop\"").count(),
            1
        );
        assert!(
            compare_cells("a", "a", &good, &good, with(Expect::Any))
                .unwrap()
                .passed
        );
        // Unpaired (positions moved): Fisher's test with the roles swapped.
        let moved = one(trials(
            &(0..40).map(|i| i % 10 != 0).collect::<Vec<_>>(),
            0.01,
        ));
        let f = compare_cells("a", "b", &bad, &moved, with(Expect::Gain)).unwrap();
        assert_eq!(f.cells[0].test, "fisher");
        assert!((f.cells[0].p - stats::fisher_drop(36, 40, 16, 40)).abs() < 1e-15);
        // A margin larger than the gain (0.5) cannot pass it.
        let lenient = CheckOptions {
            margin: 0.55,
            ..with(Expect::Gain)
        };
        assert!(
            !compare_cells("a", "b", &bad, &good, lenient)
                .unwrap()
                .passed
        );
    }

    #[test]
    fn the_default_expectation_writes_what_a_check_without_it_wrote() {
        let good: Vec<bool> = (0..40).map(|i| i % 10 != 0).collect();
        let r = compare_cells(
            "a",
            "b",
            &one(trials(&good, 0.0)),
            &one(trials(&good, 0.0)),
            CheckOptions::default(),
        )
        .unwrap();
        let json = crate::report::json::to_string_pretty(&r).unwrap();
        assert!(
            !json.contains("expect") && !json.contains("gains"),
            "{json}"
        );
        assert!(!r.junit().contains("expect"));
    }

    #[test]
    fn junit_has_a_failure_per_drop_and_escapes_names() {
        let good: Vec<bool> = vec![true; 30];
        let bad: Vec<bool> = vec![false; 30];
        let mut c = trials(&good, 0.0);
        c.key = "case=<a&b>".into();
        let mut d = trials(&bad, 0.0);
        d.key = c.key.clone();
        let r = compare_cells("x", "y", &one(c), &one(d), CheckOptions::default()).unwrap();
        let x = r.junit();
        assert_eq!(x.matches("<failure").count(), 1);
        assert!(x.contains("case=&lt;a&amp;b&gt; success"));
        assert!(r.table().contains("DROP"));
    }

    #[test]
    fn bad_options_and_disjoint_folders_are_errors() {
        let a = one(trials(&[true], 0.0));
        let bad_alpha = CheckOptions {
            alpha: 0.0,
            margin: 0.0,
            expect: Expect::Drop,
        };
        assert!(compare_cells("a", "b", &a, &a, bad_alpha).is_err());
        let e = compare_cells("a", "b", &a, &BTreeMap::new(), CheckOptions::default());
        assert!(matches!(e, Err(CheckError::NothingInCommon { .. })));
    }
}
