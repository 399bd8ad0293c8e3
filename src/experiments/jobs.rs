//! # Learning sessions as independent jobs
//!
//! What `pi2grasp reproduce NAME... --emit-jobs FILE` writes: the learning sessions the chosen experiments
//! would run, one per line, each a complete `pi2grasp learn` command that writes the session folder
//! `reproduce` would create itself (`<out>/<experiment>/sessions/<key>/`). The sessions are independent and
//! deterministic (each a pure function of its configuration and seed), so they may run in any order, on
//! any machine, e.g. as the tasks of a Slurm job array (`scripts/slurm/`); a later `reproduce NAME` finds
//! them complete ([`super::sessions::obtain_session`]) and only analyses and draws.
//!
//! The list follows the experiments' own rules: Fig. 3's protocol sessions, shared by Fig. 4–6 and the
//! finger swap, are emitted once, into the folder of the first of those that is chosen (the one that would
//! run them), and a session already complete where `reproduce` would look for it is not emitted at all.
//! Each session's configuration is written, before any job runs, as `config.resolved.toml` into its
//! folder (a session folder that holds only that file is what `learn --out` and `reproduce` both accept),
//! and the command reads it with `--config`. A folder holding a session of another configuration first
//! loses that session's files, as `reproduce` removes them before it runs the session: a configuration is
//! never written beside another's results.

use std::path::{Path, PathBuf};

use super::common::{io, Result, RunOptions};
use super::run::Prepared;
use super::sessions::complete_session;
use crate::session::LearnConfig;

/// One learning session to run.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionJob {
    /// Its folder (`<out>/<experiment>/sessions/<key>`).
    pub dir: PathBuf,
    /// Its configuration.
    pub config: LearnConfig,
}

/// The sessions that running `prepared` would learn, in the order it would learn them, without those
/// already complete.
pub fn session_jobs(prepared: &[Prepared], opts: &RunOptions) -> Vec<SessionJob> {
    let mut jobs: Vec<SessionJob> = Vec::new();
    for p in prepared {
        let own = opts.out.join(p.name).join("sessions");
        let list = p.sessions(&opts.out, &opts.seeds);
        for (key, config) in list.sessions {
            let done = list
                .shared
                .iter()
                .chain([&own])
                .any(|d| complete_session(&d.join(&key), &config).is_some());
            let dir = own.join(&key);
            let emitted = jobs
                .iter()
                .any(|j| j.config == config && j.dir.file_name() == dir.file_name());
            if !done && !emitted {
                jobs.push(SessionJob { dir, config });
            }
        }
    }
    jobs
}

/// Plans the objects whose sessions learn from a planned grasp file (`objects`, `fig7`, `uncertainty`), as a
/// run would, so that the sessions' jobs find their grasp files.
pub fn plan_inputs(prepared: &[Prepared], opts: &RunOptions) -> Result<()> {
    for p in prepared {
        let dir = opts.out.join(p.name);
        for (object, planner) in p.planned_objects() {
            super::plans::ensure_plan(&dir, &object, &planner)?;
        }
    }
    Ok(())
}

/// A word for a POSIX shell: as it is when it is made of safe characters, else single-quoted.
pub(crate) fn shell_word(s: &str) -> String {
    let safe = !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "/._-+=:,@%".contains(c));
    if safe {
        s.to_owned()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

/// Writes each job's configuration into its folder and returns its command line:
/// `BIN learn --config DIR/config.resolved.toml --out DIR --threads T` (paths made absolute against the
/// working directory, so that the line runs from anywhere), or `BIN learn --resume DIR --threads T` for an
/// interrupted session of the same configuration.
pub fn write_job_lines(jobs: &[SessionJob], bin: &Path, threads: usize) -> Result<Vec<String>> {
    let cwd = std::env::current_dir().map_err(|e| io(Path::new("."), e))?;
    let mut lines = Vec::with_capacity(jobs.len());
    let word = |p: &Path| shell_word(&p.to_string_lossy());
    for j in jobs {
        let dir = cwd.join(&j.dir);
        let config = dir.join("config.resolved.toml");
        let checkpoint = dir.join("checkpoint.json").exists();
        let same = LearnConfig::from_toml_file(&config).is_ok_and(|c| c == j.config);
        if checkpoint && same {
            // An interrupted session of this configuration: continue it, as `reproduce` would.
            lines.push(format!(
                "{} learn --resume {} --threads {threads}",
                word(bin),
                word(&dir)
            ));
            continue;
        }
        // A session of another configuration (or an unfinished one without a checkpoint) is stale: its
        // files go before the job's configuration is written, as `reproduce` removes them before it runs
        // the session, so that the folder never pairs one configuration with another's results.
        if dir.exists() {
            crate::session::remove_session_files(&dir).map_err(|e| {
                super::common::ExperimentError::Session {
                    dir: dir.clone(),
                    source: Box::new(e.into()),
                }
            })?;
        }
        super::common::create_dir(&dir)?;
        let text = j.config.to_toml()?;
        super::common::write_file(&config, text.as_bytes())?;
        // A grasp file named relative to the working directory (an experiment's own plan) is found from there.
        let cd = match &j.config.grasp {
            Some(g) if g.is_relative() => format!("cd {} && ", word(&cwd)),
            _ => String::new(),
        };
        lines.push(format!(
            "{cd}{} learn --config {} --out {} --threads {threads}",
            word(bin),
            word(&config),
            word(&dir),
        ));
    }
    Ok(lines)
}

#[cfg(test)]
mod tests {
    use super::{shell_word, write_job_lines, SessionJob};
    use crate::session::LearnConfig;

    #[test]
    fn a_stale_session_is_removed_before_its_job_is_written() {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("sessions").join("alpha_45_seed_1");
        std::fs::create_dir_all(dir.join("rollouts")).unwrap();
        // A complete session of another configuration.
        let old = LearnConfig {
            seed: 9,
            ..LearnConfig::default()
        };
        std::fs::write(dir.join("config.resolved.toml"), old.to_toml().unwrap()).unwrap();
        for f in [
            "learning_curve.csv",
            "evaluation.csv",
            "policy_initial.json",
            "policy_final.json",
        ] {
            std::fs::write(dir.join(f), "old").unwrap();
        }
        std::fs::write(dir.join("rollouts").join("update_001.csv"), "old").unwrap();
        let job = SessionJob {
            dir: dir.clone(),
            config: LearnConfig::default(),
        };
        let lines = write_job_lines(&[job], std::path::Path::new("pi2grasp"), 1).unwrap();
        assert_eq!(lines.len(), 1);
        assert!(
            lines[0].contains("learn --config") && !lines[0].contains("--force"),
            "{}",
            lines[0]
        );
        let written = LearnConfig::from_toml_file(&dir.join("config.resolved.toml")).unwrap();
        assert_eq!(written, LearnConfig::default());
        for f in [
            "learning_curve.csv",
            "evaluation.csv",
            "policy_initial.json",
            "policy_final.json",
            "rollouts",
        ] {
            assert!(
                !dir.join(f).exists(),
                "{f} of the other configuration is left"
            );
        }
    }

    #[test]
    fn shell_words_are_quoted_when_needed() {
        assert_eq!(shell_word("/a/b_c-1.toml"), "/a/b_c-1.toml");
        assert_eq!(shell_word("/a b/c"), "'/a b/c'");
        assert_eq!(shell_word("it's"), r"'it'\''s'");
        assert_eq!(shell_word(""), "''");
    }
}
