//! # Analysis from files
//!
//! Every number an experiment publishes is computed here from the files in its folder: the CSVs the run
//! wrote, its `config.resolved.toml`, the committed session files (`sessions/<key>/evaluation.csv`,
//! `config.resolved.toml`, policies) and `run.toml`, which holds what only the run knew (its wall time, how
//! many sessions it reused, and notes such as whether `panels.png` could be drawn). `reproduce` calls
//! [`write_summary`] after its run; `pi2grasp analyse DIR` calls the same code on folders already written,
//! and rewrites the generated tables of a `README.md` in DIR: only the text between a line
//! `<!-- analyse:KEY begin -->` and the next `<!-- analyse:KEY end -->`, everything else as it was.
//!
//! A number the prose states is an inline value, `<!-- value:NAME -->0.96<!-- /value -->`, which `analyse`
//! rewrites the same way ([`rewrite_values`]; the names and what each one is: `readme::values`). The
//! README and `docs/*.md` of the folder above DIR are rewritten too when they hold a marker
//! ([`companion_texts`]), so that the project's README states its results from the same files.
//! [`hand_typed_numbers`] finds the numbers a prose text states outside them: the prose test
//! (`tests/prose.rs`) fails on any.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::path::Path;

pub use super::common::MarkerError;
use super::common::{io, write_file, ExperimentError, Result};
use super::experiment::Entry;
use super::record::Resolved;
pub use super::record::{RunRecord, RUN_FILE};
use super::registry;
pub use super::registry::experiment_folders;

/// The text of `dir/summary.md` for experiment `name`, from the files in `dir`.
pub fn summary_text(name: &str, dir: &Path) -> Result<String> {
    summary_text_of(
        registry::find(name).ok_or_else(|| registry::unknown(name))?,
        dir,
    )
}

/// The text of `dir/summary.md` for the experiment `entry` (the registry's or a program's own), from the
/// files in `dir`: its own lines, the run's notes, and the scale line.
pub fn summary_text_of(entry: &dyn Entry, dir: &Path) -> Result<String> {
    let mut lines = entry.summary(dir)?;
    let resolved: Resolved<toml::Value> = Resolved::read(dir)?;
    let run = RunRecord::read(dir)?;
    for note in &run.notes {
        lines.push(String::new());
        lines.push(note.clone());
    }
    lines.push(String::new());
    lines.push(format!(
        "Scale: {}; --seeds {:?}; wall time of this run {:.1} s{}.",
        if resolved.quick {
            "`--quick` (smoke test, not the paper's scale)"
        } else {
            "the experiment file's `[scale]`"
        },
        resolved.seeds,
        run.wall_time_s,
        match run.reused_sessions {
            0 => String::new(),
            n => format!(" ({n} learning sessions were already complete and reused)"),
        }
    ));
    Ok(lines.join("\n") + "\n")
}

/// Writes `dir/summary.md` for experiment `name` from the files in `dir`.
pub fn write_summary(name: &str, dir: &Path) -> Result<()> {
    write_summary_of(
        registry::find(name).ok_or_else(|| registry::unknown(name))?,
        dir,
    )
}

/// Writes `dir/summary.md` for the experiment `entry` from the files in `dir`.
pub(crate) fn write_summary_of(entry: &dyn Entry, dir: &Path) -> Result<()> {
    let text = summary_text_of(entry, dir)?;
    write_file(&dir.join("summary.md"), text.as_bytes())
}

/// The claims of the README's summary whose experiment has not run under `root` (as `NAME/FILE`): their
/// rows say "not run", and `analyse` names them.
pub fn missing_claims(root: &Path) -> Vec<String> {
    super::readme::missing_claims(root)
}

/// The generated tables of `root/README.md`, by key, from the experiment folders under `root`. A key whose
/// experiment folder is missing is left out (its block in the README is then left as it is).
pub(crate) fn readme_tables(root: &Path) -> Result<Vec<(String, String)>> {
    let mut out = super::readme::tables(root)?;
    // `table:NAME:K`: the K-th table of experiment NAME's summary, as `summary.md` has it.
    for (name, dir) in registry::experiment_folders(root) {
        for (k, table) in super::readme::summary_tables(&summary_text(name, &dir)?)
            .into_iter()
            .enumerate()
        {
            out.push((format!("table:{name}:{}", k + 1), table));
        }
    }
    Ok(out)
}

/// `text` with the block between `<!-- analyse:KEY begin -->` and `<!-- analyse:KEY end -->` replaced by
/// `tables`' text of KEY, for every KEY in `tables` that `text` marks. A begin marker without its end
/// marker, or a key marked twice, is an error naming it.
pub(crate) fn rewrite_marked(
    text: &str,
    tables: &[(String, String)],
) -> std::result::Result<String, MarkerError> {
    let mut out = String::with_capacity(text.len());
    let mut lines = text.split_inclusive('\n');
    let mut seen: Vec<String> = Vec::new();
    while let Some(line) = lines.next() {
        out.push_str(line);
        let Some(key) = marker(line, "begin") else {
            continue;
        };
        if seen.contains(&key) {
            return Err(MarkerError::MarkedTwice { key });
        }
        seen.push(key.clone());
        let mut old = String::new();
        let mut closed = None;
        for inner in lines.by_ref() {
            if marker(inner, "end").as_deref() == Some(key.as_str()) {
                closed = Some(inner);
                break;
            }
            old.push_str(inner);
        }
        let Some(end) = closed else {
            return Err(MarkerError::Unclosed { key });
        };
        match tables.iter().find(|(k, _)| *k == key) {
            Some((_, t)) => {
                out.push_str(t);
                if !t.ends_with('\n') {
                    out.push('\n');
                }
            }
            None => out.push_str(&old),
        }
        out.push_str(end);
    }
    Ok(out)
}

/// The key of a line `<!-- analyse:KEY begin -->` (or `end`).
fn marker(line: &str, which: &str) -> Option<String> {
    let t = line.trim();
    let inner = t.strip_prefix("<!-- analyse:")?.strip_suffix("-->")?.trim();
    let key = inner.strip_suffix(which)?.trim();
    (!key.is_empty() && !key.contains(' ')).then(|| key.to_string())
}

/// The text `root/README.md` should hold: its generated tables and values rewritten from the files under
/// `root`.
pub fn readme_text(root: &Path) -> Result<String> {
    let tables = readme_tables(root)?;
    let values = super::readme::values::values(root)?;
    generated_text(root, &root.join("README.md"), &tables, &values)
}

/// The text of `path` with its generated tables and values rewritten.
fn generated_text(
    root: &Path,
    path: &Path,
    tables: &[(String, String)],
    values: &[(String, String)],
) -> Result<String> {
    let text = crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
        .map_err(|e| io(path, e))?;
    let bad = |source| ExperimentError::Marker {
        path: path.to_path_buf(),
        source,
    };
    let text = rewrite_marked(&text, tables).map_err(bad)?;
    rewrite_values(&text, values, |name| {
        // A value of an experiment whose folder is not under `root` is left as it is.
        let experiment = name.split('.').next().unwrap_or("");
        root.join(experiment).join("config.resolved.toml").is_file()
    })
    .map_err(bad)
}

/// The project's files beside a results root that state its results: `root/../README.md` and
/// `root/../docs/*.md` that hold a generated table or value, each with the text it should hold.
pub fn companion_texts(root: &Path) -> Result<Vec<(std::path::PathBuf, String)>> {
    let up = root.join("..");
    let mut paths = vec![up.join("README.md")];
    if let Ok(entries) = std::fs::read_dir(up.join("docs")) {
        let mut docs: Vec<std::path::PathBuf> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "md"))
            .collect();
        docs.sort();
        paths.extend(docs);
    }
    let tables = readme_tables(root)?;
    let values = super::readme::values::values(root)?;
    let mut out = Vec::new();
    for path in paths {
        let Ok(text) = std::fs::read_to_string(&path) else {
            continue;
        };
        if text.contains(VALUE_OPEN) || text.contains("<!-- analyse:") {
            out.push((path.clone(), generated_text(root, &path, &tables, &values)?));
        }
    }
    Ok(out)
}

/// The opening of an inline value: `<!-- value:NAME -->`.
const VALUE_OPEN: &str = "<!-- value:";

/// The closing of an inline value.
const VALUE_CLOSE: &str = "<!-- /value -->";

/// `text` with every inline value `<!-- value:NAME -->OLD<!-- /value -->` holding `values`' text of NAME.
/// A NAME not in `values` is an error naming it while `folder_exists(NAME)` (the experiment before its first
/// `.` has its folder); else OLD stays. A value not closed on its own line is an error.
pub fn rewrite_values(
    text: &str,
    values: &[(String, String)],
    folder_exists: impl Fn(&str) -> bool,
) -> std::result::Result<String, MarkerError> {
    let mut out = String::with_capacity(text.len());
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let mut rest = line;
        while let Some(at) = rest.find(VALUE_OPEN) {
            out.push_str(&rest[..at]);
            let after = &rest[at + VALUE_OPEN.len()..];
            let Some(name_end) = after.find("-->") else {
                return Err(MarkerError::UnclosedValue { line: i + 1 });
            };
            let name = after[..name_end].trim();
            let body = &after[name_end + 3..];
            let Some(close) = body.find(VALUE_CLOSE) else {
                return Err(MarkerError::ValueNotClosed {
                    line: i + 1,
                    name: name.to_string(),
                });
            };
            let new = match values.iter().find(|(k, _)| k == name) {
                Some((_, v)) => v.as_str(),
                None if !folder_exists(name) => &body[..close],
                None => {
                    return Err(MarkerError::UnknownValue {
                        line: i + 1,
                        name: name.to_string(),
                    })
                }
            };
            out.push_str(&format!("{VALUE_OPEN}{name} -->{new}{VALUE_CLOSE}"));
            rest = &body[close + VALUE_CLOSE.len()..];
        }
        out.push_str(rest);
    }
    Ok(out)
}

/// A number a prose text states outside its generated tables and values ([`hand_typed_numbers`]).
#[derive(Debug, Clone, PartialEq)]
pub struct HandNumber {
    /// The line, from 1.
    pub line: usize,
    /// The number as written (with its sign or `%`).
    pub number: String,
    /// The text around it.
    pub context: String,
}

/// Words after which a number names something rather than states a result (a figure, an issue, a
/// version, a setting's symbol), compared with the end of the lower-cased text before the number.
const NAMING: &[&str] = &[
    "fig. ",
    "figs. ",
    "table ",
    "sec. ",
    "issue ",
    "issues ",
    "icra ",
    "iros ",
    "t-ro ",
    "commit ",
    "rust ≥ ",
    "mujoco ",
    "debian ",
    "k = ",
    "e = ",
    "h = ",
    "σ ",
    "t = ",
    "α = ",
    "α ∈ {",
    "bh8-",
    "updates ",
    "seeds ",
    "seed ",
    "wam ",
    "× ",
    "x(t/2) = ",
];

/// Units after which a number is a setting or a length, angle or time the text defines (not a rate, a
/// p-value, a correlation or a count).
const UNITS: &[&str] = &[
    "cm",
    "mm",
    "m",
    "s",
    "ms",
    "µs",
    "°",
    "rad/s",
    "rad",
    "kg",
    "hz",
    "mb",
    "gb",
    "n",
    "min",
    "h",
    "updates",
    "roll-outs",
    "seeds",
    "positions",
    "cores",
    "core",
    "dof",
    "×",
];

/// The numbers that `text` (markdown) states as results outside its generated parts: a decimal, a signed
/// number, a percentage or a count `k of n` / `a / b` not followed by a unit, in a prose paragraph or a
/// hand-written table. Left out: `analyse:KEY` blocks, inline values, fenced and inline code, link
/// targets, headings, comments, a number after a word that names (a figure, issue, version or setting
/// symbol: [`NAMING`]) or after "paper" (the paper's own numbers), numbers with two dots (versions), and
/// any inside a phrase of `allowed` (the settings a text may state, such as "30 updates").
pub fn hand_typed_numbers(text: &str, allowed: &[&str]) -> Vec<HandNumber> {
    let mut out = Vec::new();
    let mut block: Option<String> = None;
    let mut fenced = false;
    for (i, raw) in text.lines().enumerate() {
        let t = raw.trim();
        if t.starts_with("```") {
            fenced = !fenced;
            continue;
        }
        if fenced {
            continue;
        }
        if let Some(key) = &block {
            if marker(t, "end").as_deref() == Some(key.as_str()) {
                block = None;
            }
            continue;
        }
        if let Some(key) = marker(t, "begin") {
            block = Some(key);
            continue;
        }
        if t.starts_with('#') {
            continue;
        }
        let line = prose_only(raw);
        let chars: Vec<char> = line.chars().collect();
        let mut j = 0;
        while j < chars.len() {
            let starts = chars[j].is_ascii_digit()
                && (j == 0
                    || !(chars[j - 1].is_alphanumeric()
                        || chars[j - 1] == '.'
                        || chars[j - 1] == '_'));
            if !starts {
                j += 1;
                continue;
            }
            let begin = j;
            let mut dots = 0;
            while j < chars.len() {
                let c = chars[j];
                let digit_next = chars.get(j + 1).is_some_and(|d| d.is_ascii_digit());
                if c.is_ascii_digit() {
                    j += 1;
                } else if c == '.' && digit_next {
                    dots += 1;
                    j += 1;
                } else if c == ' '
                    && j + 3 < chars.len()
                    && chars[j + 1..j + 4].iter().all(|d| d.is_ascii_digit())
                    && !chars
                        .get(j + 4)
                        .is_some_and(|d| d.is_ascii_digit() || *d == '.')
                    && chars[begin..j].iter().all(|d| d.is_ascii_digit())
                    && j - begin <= 3
                {
                    // "2 100": a thousands separator.
                    j += 4;
                } else {
                    break;
                }
            }
            // A sign, not a hyphen: "+0.29", "−0.22", "±1", but not "BH8-280".
            let signed = begin > 0
                && matches!(chars[begin - 1], '+' | '−' | '-' | '±')
                && (begin < 2 || !chars[begin - 2].is_alphanumeric());
            let start = if signed { begin - 1 } else { begin };
            let before: String = chars[..start].iter().collect::<String>().to_lowercase();
            let after: String = chars[j..].iter().collect::<String>();
            let after_l = after.to_lowercase();
            let after_t = after_l.trim_start();
            let percent = after_t.starts_with('%');
            let unit = UNITS.iter().any(|u| {
                after_t.starts_with(u)
                    && !after_t[u.len()..]
                        .chars()
                        .next()
                        .is_some_and(|c| c.is_alphanumeric())
            }) && after_l.len() - after_t.len() <= 1;
            let count = after.starts_with(" of ")
                && after[4..].starts_with(|c: char| c.is_ascii_digit())
                || after.starts_with(" / ") && after[3..].starts_with(|c: char| c.is_ascii_digit());
            let result = percent || (!unit && (dots == 1 || signed || count));
            let naming = dots > 1
                || NAMING.iter().any(|w| before.ends_with(w))
                || before
                    .chars()
                    .rev()
                    .take(24)
                    .collect::<String>()
                    .contains("repap");
            let inside_allowed = allowed.iter().any(|phrase| {
                line.match_indices(phrase).any(|(at, _)| {
                    let (s, e) = (
                        line[..at].chars().count(),
                        line[..at].chars().count() + phrase.chars().count(),
                    );
                    s <= start && j <= e
                })
            });
            if result && !naming && !inside_allowed {
                let number: String =
                    chars[start..j].iter().collect::<String>() + if percent { " %" } else { "" };
                let lo = start.saturating_sub(30);
                let hi = (j + 20).min(chars.len());
                out.push(HandNumber {
                    line: i + 1,
                    number,
                    context: chars[lo..hi].iter().collect(),
                });
            }
        }
    }
    out
}

/// A line of markdown without the parts that are not prose: inline values, inline code, link targets and
/// HTML comments (each replaced by a space).
fn prose_only(line: &str) -> String {
    let mut s = line.to_string();
    let cut = |s: &mut String, open: &str, close: &str| {
        while let Some(a) = s.find(open) {
            let Some(b) = s[a + open.len()..].find(close) else {
                break;
            };
            s.replace_range(a..a + open.len() + b + close.len(), " ");
        }
    };
    cut(&mut s, VALUE_OPEN, VALUE_CLOSE);
    cut(&mut s, "<!--", "-->");
    cut(&mut s, "`", "`");
    cut(&mut s, "](", ")");
    s
}

#[cfg(test)]
mod tests {
    use super::{hand_typed_numbers, rewrite_marked, rewrite_values};

    #[test]
    fn values_are_rewritten_and_unknown_names_refused() {
        let values = [("fig3.x".to_string(), "0.97".to_string())];
        let text =
            "a <!-- value:fig3.x -->0.5<!-- /value --> b <!-- value:fig9.y -->1<!-- /value -->\n";
        let new = rewrite_values(text, &values, |n| n.starts_with("fig3")).unwrap();
        assert_eq!(
            new,
            "a <!-- value:fig3.x -->0.97<!-- /value --> b <!-- value:fig9.y -->1<!-- /value -->\n"
        );
        assert_eq!(
            rewrite_values(&new, &values, |n| n.starts_with("fig3")).unwrap(),
            new
        );
        assert!(
            rewrite_values("<!-- value:fig3.z -->1<!-- /value -->", &values, |_| true).is_err()
        );
        assert!(
            rewrite_values("<!-- value:fig3.x -->1\n<!-- /value -->", &values, |_| true).is_err()
        );
    }

    #[test]
    fn hand_typed_numbers_are_found_and_settings_are_not() {
        let text = "Learning raises success from 0.67 to 0.96 (+0.29, 6 of 9, 43 %).\n\
                    Settings: 30 updates, σ 5 × 0.5 cm, K = 20, 3 seeds, T = 3 s, Fig. 5, MuJoCo 2.2.2.\n\
                    The paper's 0.80; ours <!-- value:fig3.x -->0.97<!-- /value -->, `--trials 100 0.5`.\n\
                    <!-- analyse:t begin -->\n| 0.99 |\n<!-- analyse:t end -->\n\
                    A default of 0.05 is a setting.\n";
        let found: Vec<String> = hand_typed_numbers(text, &["default of 0.05"])
            .into_iter()
            .map(|h| h.number)
            .collect();
        assert_eq!(found, ["0.67", "0.96", "+0.29", "6", "43 %"]);
    }

    #[test]
    fn only_marked_blocks_change() {
        let text = "prose 1\n<!-- analyse:a begin -->\nold a\n<!-- analyse:a end -->\nprose 2\n\
                    <!-- analyse:b begin -->\nold b\n<!-- analyse:b end -->\n";
        let new = rewrite_marked(text, &[("a".into(), "new a\nline 2\n".into())]).unwrap();
        assert_eq!(
            new,
            "prose 1\n<!-- analyse:a begin -->\nnew a\nline 2\n<!-- analyse:a end -->\nprose 2\n\
             <!-- analyse:b begin -->\nold b\n<!-- analyse:b end -->\n"
        );
        assert!(rewrite_marked("<!-- analyse:a begin -->\nx\n", &[]).is_err());
        assert!(rewrite_marked(
            "<!-- analyse:a begin -->\n<!-- analyse:a end -->\n<!-- analyse:a begin -->\n<!-- analyse:a end -->\n",
            &[]
        )
        .is_err());
    }
}
