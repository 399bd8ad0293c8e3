//! A new experiment is one file and one TOML (issue 39): an experiment defined here, outside the crate —
//! "success against where the reach starts" in small — with its own experiment file, that `reproduce`'s runner
//! checks, runs and analyses as it does the shipped ones, without a line of the crate or of its registry
//! changed. What it shows a researcher: an [`Own`] of four functions (its sessions, its run, its figures, its
//! summary), its CSV's columns, and its claim rows.

use std::path::Path;

use serde::{Deserialize, Serialize};

use pi2grasp::config::ConfigError;
use pi2grasp::experiments::experiment::no_objects;
use pi2grasp::experiments::{
    analyse, obtain_session, prepare_entries, read_csv, write_csv, About, Claims, Ctx,
    ExperimentConfig, NoProgress, Own, Result, RunOptions, Scale, Sessions,
};
use pi2grasp::report::validate::{check_csv, Col, CsvSpec};
use pi2grasp::session::LearnConfig;

/// `reach.toml`: how far behind the grasp pose each session's reach starts, and the sessions' scale.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ReachConfig {
    behind_cm: Vec<f64>,
    scale: Scale,
}

impl ExperimentConfig for ReachConfig {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        for (i, m) in self.behind_cm.iter().enumerate() {
            pi2grasp::config::require(
                &format!("behind_cm[{i}]"),
                m,
                m.is_finite() && (5.0..=40.0).contains(m),
                "a distance in [5, 40] cm",
            )?;
        }
        Ok(())
    }
}

/// One row of `reach.csv`: a session's evaluation success before and after learning.
#[derive(Debug, Serialize, Deserialize)]
struct ReachRow {
    behind_cm: f64,
    seed: u64,
    initial: f64,
    learned: f64,
}

const CSVS: &[CsvSpec] = &[CsvSpec {
    file: "reach.csv",
    columns: &[
        ("behind_cm", Col::Real),
        ("seed", Col::Count),
        ("initial", Col::Rate),
        ("learned", Col::Rate),
    ],
}];

fn key(behind_cm: f64, seed: u64) -> String {
    format!("behind_{behind_cm}_seed_{seed}")
}

/// The sessions, declared once: `run` obtains each of them by key.
fn sessions(c: &ReachConfig, _dir: &Path, seeds: &[u64]) -> Sessions {
    let mut out = Vec::new();
    for &m in &c.behind_cm {
        for &seed in seeds {
            let mut config = c.scale.learn_config_from(LearnConfig::default(), seed);
            config.timing.approach_distance = m / 100.0;
            out.push((key(m, seed), config));
        }
    }
    out
}

fn run(ctx: &Ctx, c: &ReachConfig) -> Result<Vec<String>> {
    let mut rows = Vec::new();
    for (key, config) in sessions(c, &ctx.dir, &ctx.opts.seeds) {
        let s = obtain_session(ctx, &key, &config, &[])?;
        rows.push(ReachRow {
            behind_cm: config.timing.approach_distance * 100.0,
            seed: config.seed,
            initial: s.rows.first().map_or(f64::NAN, |r| r.success_rate),
            learned: s.rows.last().map_or(f64::NAN, |r| r.success_rate),
        });
    }
    write_csv(&ctx.dir.join("reach.csv"), &rows)?;
    Ok(Vec::new())
}

fn summary(dir: &Path) -> Result<Vec<String>> {
    let rows: Vec<ReachRow> = read_csv(&dir.join("reach.csv"))?;
    let mut lines = vec![
        "# Success against where the reach starts".to_string(),
        String::new(),
    ];
    lines.extend(rows.iter().map(|r| {
        format!(
            "- {} cm behind, seed {}: {:.2} -> {:.2}",
            r.behind_cm, r.seed, r.initial, r.learned
        )
    }));
    Ok(lines)
}

fn claims(dir: &Path) -> Result<Vec<[String; 5]>> {
    let rows: Vec<ReachRow> = read_csv(&dir.join("reach.csv"))?;
    let mean = rows.iter().map(|r| r.learned).sum::<f64>() / rows.len() as f64;
    Ok(vec![[
        "success does not depend on where the reach starts (beyond the paper)".into(),
        "—".into(),
        format!(
            "mean learned success {mean:.2} over {} sessions",
            rows.len()
        ),
        "—".into(),
        "not tested".into(),
    ]])
}

static REACH: Own<ReachConfig> = Own {
    about: About {
        name: "reach",
        paper: "beyond",
        what: "success against how far behind the grasp the reach starts",
        files: &["reach.csv"],
        csv_specs: CSVS,
        plot: |_| Ok(()),
        summary,
        claims: Some(Claims {
            ran: "reach.csv",
            rows: claims,
        }),
    },
    sessions,
    planned_objects: no_objects,
    run,
    protocol: false,
};

#[test]
fn an_experiment_defined_outside_the_crate_is_checked_run_and_analysed_like_the_shipped_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let experiments = tmp.path().join("experiments");
    std::fs::create_dir_all(&experiments).unwrap();
    let toml = "behind_cm = [15.0, 20.0]\n\
                [scale]\nupdates = 1\nrollouts = 2\neval_positions = 2\n\
                [quick]\nbehind_cm = [15.0]\n";
    std::fs::write(experiments.join("reach.toml"), toml).unwrap();
    let opts = |quick: bool, out: &str| RunOptions {
        out: tmp.path().join(out),
        experiments_dir: experiments.clone(),
        quick,
        seeds: vec![1],
        force: false,
        stop: Default::default(),
    };

    // Checked before anything runs: a bad value names its key and file.
    let bad = opts(false, "bad");
    std::fs::write(
        experiments.join("reach.toml"),
        toml.replace("15.0, 20.0", "15.0, 50.0"),
    )
    .unwrap();
    let e = prepare_entries(&[&REACH], &bad).err().expect("refused");
    assert!(e.to_string().contains("behind_cm[1]") && e.to_string().contains("reach.toml"));
    assert!(!bad.out.exists());
    std::fs::write(experiments.join("reach.toml"), toml).unwrap();

    // Run at full scale and, with its [quick] overlay, at the quick one.
    for (quick, out, sessions) in [(false, "full", 2), (true, "quick", 1)] {
        let o = opts(quick, out);
        let prepared = prepare_entries(&[&REACH], &o).unwrap();
        assert_eq!(
            prepared[0].sessions(&o.out, &o.seeds).sessions.len(),
            sessions
        );
        prepared[0].run(&o, &NoProgress).unwrap();
        let dir = o.out.join("reach");
        check_csv(&dir, &CSVS[0]).unwrap();
        let rows: Vec<ReachRow> = read_csv(&dir.join("reach.csv")).unwrap();
        assert_eq!(rows.len(), sessions);
        for r in &rows {
            assert!(dir
                .join("sessions")
                .join(key(r.behind_cm, 1))
                .join("policy_final.json")
                .is_file());
        }
        // Its summary is its analysis of its files, as for the shipped experiments.
        let written = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        assert_eq!(written, analyse::summary_text_of(&REACH, &dir).unwrap());
        assert!(written.contains("15 cm behind, seed 1") && written.contains("--seeds [1]"));
        assert_eq!(
            written.contains("20 cm behind, seed 1"),
            !quick,
            "{written}"
        );
        let row = (REACH.about.claims.unwrap().rows)(&dir).unwrap();
        assert!(row[0][2].contains(&format!("over {sessions} sessions")));
        let resolved = std::fs::read_to_string(dir.join("config.resolved.toml")).unwrap();
        assert!(resolved.contains("record = 2") && !resolved.contains("[config.quick]"));
    }
    // The same run again reuses its complete sessions.
    let o = opts(true, "quick");
    let e = prepare_entries(&[&REACH], &o).unwrap();
    e[0].run(&o, &NoProgress).unwrap();
    let run = std::fs::read_to_string(o.out.join("reach").join("run.toml")).unwrap();
    assert!(run.contains("reused_sessions = 1"), "{run}");
}
