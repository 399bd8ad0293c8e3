//! # Learning sessions as independent jobs
//!
//! What `pi2grasp reproduce NAME... --emit-jobs FILE` writes: the learning sessions the chosen experiments
//! would run, one per line, each a complete `pi2grasp learn` command that writes the session folder
//! `reproduce` would create itself (`<out>/<experiment>/sessions/<key>/`). The sessions are independent and
//! deterministic (each a pure function of its configuration and seed), so they may run in any order, on
//! any machine, e.g. as the tasks of a Slurm job array (`scripts/slurm/`); a later `reproduce NAME` finds
//! them complete ([`super::obtain_session`]) and only analyses and draws.
//!
//! The list follows the experiments' own rules: Fig. 3's protocol sessions, shared by Fig. 4–6 and the
//! finger swap, are emitted once, into the folder of the first of those that is chosen (the one that would
//! run them), and a session already complete where `reproduce` would look for it is not emitted at all.
//! Each session's configuration is written, before any job runs, as `config.resolved.toml` into its
//! folder (a session folder that holds only that file is what `learn --out` and `reproduce` both accept),
//! and the command reads it with `--config`.

use std::path::{Path, PathBuf};

use super::{complete_session, fig3, io, Plan, Prepared, Result, RunOptions};
use crate::session::LearnConfig;

/// The experiments that share Fig. 3's sessions, in the order `reproduce` runs them.
const FIG3_FAMILY: [&str; 5] = ["fig3", "fig4", "fig5", "finger_swap", "fig6"];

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
    let mut add = |dir: PathBuf, key: String, config: LearnConfig, shared: &[PathBuf]| {
        let done = shared
            .iter()
            .chain([&dir])
            .any(|d| complete_session(&d.join(&key), &config).is_some());
        let dir = dir.join(&key);
        let emitted = jobs
            .iter()
            .any(|j| j.config == config && j.dir.file_name() == dir.file_name());
        if !done && !emitted {
            jobs.push(SessionJob { dir, config });
        }
    };
    for p in prepared {
        let own = opts.out.join(p.name).join("sessions");
        let family: Vec<PathBuf> = FIG3_FAMILY
            .iter()
            .map(|n| opts.out.join(n).join("sessions"))
            .filter(|d| *d != own)
            .collect();
        let protocol = |l: &fig3::Config, only: Option<f64>| {
            let mut out = Vec::new();
            for &alpha in &l.alphas_deg {
                if only.is_some_and(|a| a != alpha) {
                    continue;
                }
                for &seed in &opts.seeds {
                    out.push((fig3::key(alpha, seed), l.learn_config(alpha, seed)));
                }
            }
            out
        };
        let (list, shared) = match &p.plan {
            Plan::Fig3(l) | Plan::Fig4(_, l) | Plan::Fig5(_, l) => (protocol(l, None), family),
            Plan::FingerSwap(c, l) => (protocol(l, Some(c.alpha_deg)), family),
            Plan::Fig6(c, l) => (protocol(l, Some(c.alpha_deg)), family),
            Plan::Table1(c) => {
                let mut out = Vec::new();
                for &sigma in &c.sigmas_cm {
                    for &seed in &opts.seeds {
                        out.push((
                            format!("sigma_{sigma}_seed_{seed}"),
                            c.learn_config(sigma, seed),
                        ));
                    }
                }
                (out, Vec::new())
            }
            Plan::Fig7(c) => {
                let mut out = Vec::new();
                for g in &c.grasps {
                    for &rank in &g.ranks {
                        for &seed in &opts.seeds {
                            let name = crate::scene::objects::object_name(Path::new(&g.object));
                            out.push((
                                format!("{name}_rank{rank}_seed{seed}"),
                                c.learn_config(&opts.out.join(p.name), &g.object, rank, seed),
                            ));
                        }
                    }
                }
                (out, Vec::new())
            }
            Plan::Optimizers(c) => {
                let mut out = Vec::new();
                for seed in c.seeds(&opts.seeds) {
                    for &alpha in &c.alphas_deg {
                        for e in &c.optimizers {
                            out.push((
                                super::optimizers::key(&e.name, alpha, seed),
                                c.learn_config(e, alpha, seed),
                            ));
                        }
                    }
                }
                (out, Vec::new())
            }
            Plan::Uncertainty(c) => {
                let mut out = Vec::new();
                for case in &c.cases {
                    for &seed in &opts.seeds {
                        for (trained_on, gaussian) in [("gaussian", true), ("true", false)] {
                            // The matched Gaussian was checked when the file was read.
                            if let Ok(config) =
                                c.learn_config(&opts.out.join(p.name), case, gaussian, seed)
                            {
                                out.push((
                                    super::uncertainty::key(&case.name, trained_on, seed),
                                    config,
                                ));
                            }
                        }
                    }
                }
                (out, Vec::new())
            }
            Plan::Objects(c) => {
                let dir = opts.out.join(p.name);
                let mut out = Vec::new();
                for object in &c.objects {
                    let grasps = super::plans::grasp_file(&dir, object);
                    for &seed in &opts.seeds {
                        out.push((
                            super::objects::key(object, seed),
                            c.learn_config(object, &grasps, seed),
                        ));
                    }
                }
                (out, Vec::new())
            }
        };
        for (key, config) in list {
            add(own.clone(), key, config, &shared);
        }
    }
    jobs
}

/// Plans the objects whose sessions learn from a planned grasp file (`objects`, `fig7`, `uncertainty`), as a
/// run would, so that the sessions' jobs find their grasp files.
pub fn plan_inputs(prepared: &[Prepared], opts: &RunOptions) -> Result<()> {
    for p in prepared {
        let dir = opts.out.join(p.name);
        let objects: Vec<&String> = match &p.plan {
            Plan::Objects(c) => c.objects.iter().collect(),
            Plan::Fig7(c) => c.grasps.iter().map(|g| &g.object).collect(),
            Plan::Uncertainty(c) => c
                .cases
                .iter()
                .filter(|case| super::uncertainty::plans_object(&case.object))
                .map(|case| &case.object)
                .collect(),
            _ => Vec::new(),
        };
        for object in objects {
            super::plans::ensure_plan(&dir, object)?;
        }
    }
    Ok(())
}

/// A word for a POSIX shell: as it is when it is made of safe characters, else single-quoted.
pub fn shell_word(s: &str) -> String {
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
        super::create_dir(&dir)?;
        let text = j.config.to_toml().map_err(super::ExperimentError::Setup)?;
        super::write_file(&config, text.as_bytes())?;
        // A grasp file named relative to the working directory (an experiment's own plan) is found from there.
        let cd = match &j.config.grasp {
            Some(g) if g.is_relative() => format!("cd {} && ", word(&cwd)),
            _ => String::new(),
        };
        // A checkpoint of another configuration is stale: `reproduce` would start over, and so does --force.
        lines.push(format!(
            "{cd}{} learn --config {} --out {} --threads {threads}{}",
            word(bin),
            word(&config),
            word(&dir),
            if checkpoint { " --force" } else { "" }
        ));
    }
    Ok(lines)
}

#[cfg(test)]
mod tests {
    use super::shell_word;

    #[test]
    fn shell_words_are_quoted_when_needed() {
        assert_eq!(shell_word("/a/b_c-1.toml"), "/a/b_c-1.toml");
        assert_eq!(shell_word("/a b/c"), "'/a b/c'");
        assert_eq!(shell_word("it's"), r"'it'\''s'");
        assert_eq!(shell_word(""), "''");
    }
}
