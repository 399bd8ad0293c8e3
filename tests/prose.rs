//! The prose that states results: no number typed by hand. README.md, results/README.md and every
//! docs/*.md state every result through a generated table or an inline value that `pi2grasp analyse
//! results` writes from the committed files; a number outside them (and outside the settings, defaults and
//! model parameters of SETTINGS) fails here, with its line. No simulation: milliseconds.

use std::path::{Path, PathBuf};

use pi2grasp::experiments::analyse::{companion_texts, hand_typed_numbers, readme_text};

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The files whose prose states results.
const STATING: &[&str] = &[
    "README.md",
    "results/README.md",
    "docs/status.md",
    "docs/ci.md",
    "docs/commands.md",
    "docs/export.md",
    "docs/guarantees.md",
    "docs/install.md",
    "docs/layout.md",
    "docs/objects.md",
    "docs/slurm.md",
    "docs/testing.md",
    "docs/python.md",
];

/// Settings, targets and definitions the prose may state by hand: they are what an experiment file or the
/// task sets, or a goal written before a run, not what a run measured.
const SETTINGS: &[&str] = &[
    // The verdict rule's thresholds and the targets written before the runs.
    "at 0.05",
    "differ at 0.05",
    "0.3 or more",
    "reaches 0.3",
    "half of +31 %",
    "half of 0.998",
    "a level 0.1 lower",
    "≥ 0.95",
    "below 0.95",
    "≥ 0.85",
    "hort of 0.85",
    "≥ 0.15",
    "60 %",
    // The task's and the experiments' settings.
    "1.4 cm / 0.5° / 6.4°",
    "rate 0.5",
    "flex 0.3",
    "0.5, 1, 5 cm",
    "x −0.3 … +0.1, y −0.3 … +0.3 m",
    "±0.5 and ±1 cm",
    "5 of 8 offsets (robustness 0.625)",
    "α_z = 12.5, β_z = 3.125",
    "α_x = 4.17",
    "τ = 0.5 / duration; x(T/2) ≈ 0.125",
    "+1 σ",
    "±1 σ",
    "are ±1 update",
    "±8.66 × ±0.87 cm",
    "the roll-outs to 0.9 / 0.95",
    // Defaults, model parameters, limits and versions the docs state (docs/*.md).
    "default 0.05",
    "default 0.6",
    "default 0.15, 0.03, 0 m",
    "95 % t-interval",
    "95 % interval",
    "roll-outs to 0.9 and 0.95",
    "μ = 0.4",
    "3.5355",
    "J1 ±2.6, J2 ±1.985, J3 ±2.8, J4 −0.9…π, J5 −4.8…1.3, J6 ±1.5707",
    "Tz(0.346)",
    "Tz(0.06)",
    "(0.70, 0, 0.78)",
    "palm friction 0.3",
    "fingers 1.0",
    "table 0.4",
    "below 0.44",
    "default 1 / 1",
    "with 1 % to spare",
    "about 0.3–0.4",
    "the palm 0.3",
    "table plane 0.4",
    "stay below 0.44",
    "pos=\"0 0 0.03\"",
    "pos=\"0 0 -0.0222\"",
    "floor is 0.4 instead of 0.6",
    "three capsules, 3.6",
    "above 80 % of its height",
    "22.05",
    "≥ 99 %",
    // The paper's numbers, quoted.
    "0.40 < 0.60 < 0.80",
    "three ≈ 0.95, two ≈ 0.6",
    "roll-outs to 1.0",
    "reaches 1.0",
    // An example of what 60 positions cannot tell apart.
    "tell 0.82 from 0.85",
];

/// Every number stated by hand in the files that state results, as "file:line: number (context)".
fn hand_typed() -> Vec<String> {
    let mut out = Vec::new();
    for file in STATING {
        let text = std::fs::read_to_string(repo().join(file)).unwrap();
        for h in hand_typed_numbers(&text, SETTINGS) {
            out.push(format!(
                "{file}:{}: {} ({})",
                h.line,
                h.number,
                h.context.trim()
            ));
        }
    }
    out
}

/// The fast test of issue 38: no result number outside a generated table or value.
#[test]
fn no_result_number_is_typed_by_hand() {
    let found = hand_typed();
    assert!(
        found.is_empty(),
        "{} numbers state a result by hand (make each an inline value, `<!-- value:NAME -->…<!-- /value -->`, \
         or a setting of SETTINGS):\n{}",
        found.len(),
        found.join("\n")
    );
}

/// The values and tables of README.md, docs/*.md and results/README.md are what `analyse` writes from the
/// committed files.
#[test]
fn the_stated_values_agree_with_the_files() {
    let results = repo().join("results");
    let mut stale = Vec::new();
    let mut texts = companion_texts(&results).unwrap();
    texts.push((results.join("README.md"), readme_text(&results).unwrap()));
    for (path, text) in &texts {
        if std::fs::read_to_string(path).unwrap() != *text {
            stale.push(path.display().to_string());
        }
    }
    assert!(
        stale.is_empty(),
        "run `pi2grasp analyse results`: {stale:?} differ"
    );
    // Every docs/*.md is read (a new one is not left out).
    let mut docs: Vec<String> = std::fs::read_dir(repo().join("docs"))
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| format!("docs/{}", e.file_name().to_string_lossy()))
        .filter(|n| n.ends_with(".md"))
        .collect();
    docs.sort();
    for d in &docs {
        assert!(
            STATING.contains(&d.as_str()),
            "{d} is not read for hand-typed numbers"
        );
    }
    // README.md and docs/status.md state their results through values.
    let names: Vec<&Path> = texts.iter().map(|(p, _)| p.as_path()).collect();
    for file in ["README.md", "docs/status.md"] {
        assert!(
            names.iter().any(|p| p.ends_with(file)),
            "{file} holds no generated value"
        );
    }
}
