//! # Checking the CSV files a figure is drawn from
//!
//! `pi2grasp plot` redraws figures from CSV files that may have been edited, truncated or damaged. Before
//! anything is drawn, every CSV a figure depends on is checked against a [`CsvSpec`]: the exact header,
//! at least one row, the number of fields in every row, and each value against its column's [`Col`] kind
//! (rates in [0, 1], counts non-negative integers, NaN only where the producer writes it on purpose,
//! infinities nowhere). The first problem is reported with the file, the line and the column.

use std::path::Path;

/// What a column may hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Col {
    /// A finite rate in [0, 1].
    Rate,
    /// A rate in [0, 1], or empty (not applicable).
    OptRate,
    /// A rate in [0, 1], or NaN (not available).
    RateOrNaN,
    /// A non-negative integer.
    Count,
    /// A non-negative integer, or empty (never reached).
    OptCount,
    /// Any finite number.
    Real,
    /// A finite number, or NaN (not available).
    RealOrNaN,
    /// A finite number ≥ 0.
    NonNeg,
    /// A finite number ≥ 0, or NaN (not available: a faulted roll-out).
    NonNegOrNaN,
    /// `true` or `false`.
    Bool,
    /// Free text (possibly empty).
    Text,
}

impl Col {
    fn check(self, v: &str) -> Result<(), &'static str> {
        let num = || -> Result<f64, &'static str> {
            let x: f64 = v.trim().parse().map_err(|_| "not a number")?;
            if x.is_infinite() {
                Err("infinite")
            } else {
                Ok(x)
            }
        };
        let finite = || -> Result<f64, &'static str> {
            let x = num()?;
            if x.is_nan() {
                Err("NaN where a number is required")
            } else {
                Ok(x)
            }
        };
        let rate = |x: f64| {
            if (0.0..=1.0).contains(&x) {
                Ok(())
            } else {
                Err("a rate outside [0, 1]")
            }
        };
        let nonneg = |x: f64| if x >= 0.0 { Ok(()) } else { Err("negative") };
        match self {
            Col::Rate => rate(finite()?),
            Col::OptRate if v.is_empty() => Ok(()),
            Col::OptRate => rate(finite()?),
            Col::RateOrNaN => match num()? {
                x if x.is_nan() => Ok(()),
                x => rate(x),
            },
            Col::Count => v
                .trim()
                .parse::<u64>()
                .map(|_| ())
                .map_err(|_| "not a non-negative integer"),
            Col::OptCount if v.trim().is_empty() => Ok(()),
            Col::OptCount => v
                .trim()
                .parse::<u64>()
                .map(|_| ())
                .map_err(|_| "not a non-negative integer or empty"),
            Col::Real => finite().map(|_| ()),
            Col::RealOrNaN => num().map(|_| ()),
            Col::NonNeg => nonneg(finite()?),
            Col::NonNegOrNaN => match num()? {
                x if x.is_nan() => Ok(()),
                x => nonneg(x),
            },
            Col::Bool => match v {
                "true" | "false" => Ok(()),
                _ => Err("not true or false"),
            },
            Col::Text => Ok(()),
        }
    }
}

/// The expected shape of one CSV file.
#[derive(Debug, Clone, Copy)]
pub struct CsvSpec {
    /// The file name inside the experiment folder.
    pub file: &'static str,
    /// The columns, in order, with their kinds.
    pub columns: &'static [(&'static str, Col)],
}

/// A CSV file that does not hold what it should.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}{}: {message}", location(*line, column))]
pub struct CsvProblem {
    /// The file.
    pub path: String,
    /// The 1-based line, if the problem has one.
    pub line: Option<u64>,
    /// The column name, if the problem has one.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

fn location(line: Option<u64>, column: &Option<String>) -> String {
    match (line, column) {
        (Some(l), Some(c)) => format!(", line {l}, column {c}"),
        (Some(l), None) => format!(", line {l}"),
        _ => String::new(),
    }
}

/// At most 40 characters of a value, for messages.
fn clip(v: &str) -> String {
    let mut s: String = v.chars().take(40).collect();
    if s.len() < v.len() {
        s.push('…');
    }
    s
}

/// Checks `dir/spec.file` against `spec`; returns the number of data rows.
pub fn check_csv(dir: &Path, spec: &CsvSpec) -> Result<usize, CsvProblem> {
    let path = dir.join(spec.file);
    let shown = path.display().to_string();
    let problem = |line: Option<u64>, column: Option<String>, message: String| CsvProblem {
        path: shown.clone(),
        line,
        column,
        message,
    };
    let text = super::read_text_limited(&path, super::CSV_LIMIT)
        .map_err(|e| problem(None, None, e.to_string()))?;
    let mut r = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(text.as_bytes());
    let mut records = r.records();
    let header = match records.next() {
        None => return Err(problem(None, None, "empty file (no header)".into())),
        Some(Err(e)) => return Err(problem(Some(1), None, e.to_string())),
        Some(Ok(h)) => h,
    };
    let want: Vec<&str> = spec.columns.iter().map(|c| c.0).collect();
    let got: Vec<&str> = header.iter().collect();
    if got != want {
        return Err(problem(
            Some(1),
            None,
            format!(
                "header is `{}`, expected `{}`",
                clip(&got.join(",")),
                want.join(",")
            ),
        ));
    }
    let mut n = 0;
    for rec in records {
        let rec = rec.map_err(|e| {
            let line = e.position().map(|p| p.line());
            problem(line, None, e.to_string())
        })?;
        let line = rec.position().map(|p| p.line());
        n += 1;
        for ((name, kind), v) in spec.columns.iter().zip(rec.iter()) {
            kind.check(v).map_err(|why| {
                problem(
                    line,
                    Some((*name).into()),
                    format!("'{}' is {why}", clip(v)),
                )
            })?;
        }
    }
    if n == 0 {
        return Err(problem(None, None, "no rows after the header".into()));
    }
    Ok(n)
}
