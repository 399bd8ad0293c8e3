//! # Experiment files and output folders
//!
//! Reading an experiment's TOML (shipped in the binary or on disk, size-limited, unknown keys refused, lists
//! that would be silently truncated or repeated refused, then checked and scaled down by `--quick`), writing
//! its resolved configuration, refusing output folders that hold files of others, and the atomic CSV and
//! file writes every experiment uses.

use std::path::Path;

use serde::Serialize;

use crate::config::ConfigError;

use super::common::{ExperimentConfig, ExperimentError, Result, RunOptions};

/// Keys whose lists are coordinates, not sets of values.
const POINT_KEYS: [&str; 1] = ["mean_cm"];

/// The file of session settings every session-running experiment starts from: its keys are merged under
/// the experiment's own `[learn]` table, which wins where both set a key. Which experiments run sessions
/// of their own is the registry's to say (those that do not [reuse Fig. 3's
/// sessions](super::registry::Experiment::reuses_fig3)).
pub const PROTOCOL_FILE: &str = "protocol.toml";

/// Reads an experiment folder's file: shipped in the binary, or on disk up to the text size limit.
fn read_text(path: &Path) -> Result<String> {
    let text = if crate::scene::shipped::is_shipped(path) {
        crate::scene::shipped::read_to_string(path)
    } else {
        crate::report::read_text_limited(path, crate::report::TEXT_LIMIT)
    };
    text.map_err(|source| ExperimentError::ReadConfig {
        path: path.to_path_buf(),
        source,
    })
}

/// The session settings of the experiment folder `dir` (its [`PROTOCOL_FILE`], a partial `pi2grasp learn
/// --config` table), or `None` when the folder has none (the task's defaults then).
pub(super) fn protocol(dir: &Path) -> Result<Option<toml::Table>> {
    let path = dir.join(PROTOCOL_FILE);
    let present = if crate::scene::shipped::is_shipped(dir) {
        crate::scene::shipped::list("experiments").contains(&PROTOCOL_FILE)
    } else {
        path.is_file()
    };
    if !present {
        return Ok(None);
    }
    let table: toml::Table =
        read_text(&path)?
            .parse()
            .map_err(|e: toml::de::Error| ExperimentError::Config {
                path: path.clone(),
                message: e.to_string(),
            })?;
    // Checked as a learn configuration of its own, so that a bad key is named in this file.
    let learn: crate::session::LearnConfig =
        toml::Value::Table(table.clone())
            .try_into()
            .map_err(|e: toml::de::Error| ExperimentError::Config {
                path: path.clone(),
                message: e.to_string(),
            })?;
    learn
        .validate()
        .map_err(|source| ExperimentError::Setting {
            path: path.clone(),
            source,
        })?;
    Ok(Some(table))
}

/// `over` merged onto `base`: tables key by key, recursively; any other value of `over` replaces `base`'s,
/// and so does a table with a `kind` key (one variant of a choice, such as `[dmp.gating]`, whose keys
/// belong to that variant).
fn merge(mut base: toml::Table, over: toml::Table) -> toml::Table {
    for (k, v) in over {
        match (base.remove(&k), v) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) if !o.contains_key("kind") => {
                base.insert(k, toml::Value::Table(merge(b, o)));
            }
            (_, v) => {
                base.insert(k, v);
            }
        }
    }
    base
}

/// Reads and checks experiment `name`'s file and, with `--quick`, returns it with its `[quick]` table
/// merged over it (the same keys as the file's own, by [`merge`]: a smoke test's scale, fewer positions or
/// objects); the `[quick]` values are checked whether or not this run uses them. With `runs_sessions` (an
/// experiment with sessions of its own), the folder's [`PROTOCOL_FILE`] goes under its `[learn]` table.
pub(super) fn load_config<T: ExperimentConfig>(
    opts: &RunOptions,
    name: &str,
    runs_sessions: bool,
) -> Result<T> {
    let path = opts.experiments_dir.join(format!("{name}.toml"));
    let bad = |message: String| ExperimentError::Config {
        path: path.clone(),
        message,
    };
    let mut table: toml::Table = read_text(&path)?
        .parse()
        .map_err(|e: toml::de::Error| bad(e.to_string()))?;
    let quick = match table.remove("quick") {
        Some(toml::Value::Table(t)) => Some(t),
        Some(_) => {
            return Err(bad(
                "quick: expected a table of this file's own keys (the values `--quick` uses)"
                    .into(),
            ))
        }
        None => None,
    };
    let protocol = match runs_sessions {
        true => protocol(&opts.experiments_dir)?,
        false => None,
    };
    let full: T = typed(table.clone(), protocol.clone(), &path, None)?;
    let small: Option<T> = match quick {
        Some(q) => Some(typed(merge(table, q), protocol, &path, Some("[quick]"))?),
        None => None,
    };
    Ok(match (opts.quick, small) {
        (true, Some(small)) => small,
        _ => full,
    })
}

/// An experiment file's table, with `protocol` under its `[learn]`, read as `T` and checked; errors name
/// the file (and `within`, the `[quick]` overlay, where it is that which is read).
fn typed<T: ExperimentConfig>(
    mut table: toml::Table,
    protocol: Option<toml::Table>,
    path: &Path,
    within: Option<&str>,
) -> Result<T> {
    let bad = |message: String| ExperimentError::Config {
        path: path.to_path_buf(),
        message: match within {
            Some(w) => format!("{w}: {message}"),
            None => message,
        },
    };
    if let Some(protocol) = protocol {
        let own = match table.remove("learn") {
            Some(toml::Value::Table(t)) => t,
            Some(_) => return Err(bad("learn: expected a table of session settings".into())),
            None => toml::Table::new(),
        };
        table.insert("learn".into(), toml::Value::Table(merge(protocol, own)));
    }
    // Read from text (the table written back) so that an error shows the line, and so the key, it is in.
    let text = toml::to_string(&table).map_err(|e| bad(e.to_string()))?;
    let c: T = toml::from_str(&text).map_err(|e: toml::de::Error| bad(e.to_string()))?;
    let setting = |source: ConfigError| ExperimentError::Setting {
        path: path.to_path_buf(),
        source: match within {
            Some(w) => source.within(w),
            None => source,
        },
    };
    check_lists(&table, &c).map_err(setting)?;
    c.check().map_err(setting)?;
    Ok(c)
}

/// Refuses lists in an experiment file that would otherwise be silently truncated or repeated: a list
/// with more entries than its setting takes (a range `[low, high]` with a third value: the typed value,
/// written back, is shorter than what the file says), a list of values holding one twice, and a list of
/// tables (`[[grasps]]`) holding the same table, or two with the same `name` (or, without names, the same
/// `object`). The coordinates of a point ([`POINT_KEYS`]) may repeat.
fn check_lists<T: Serialize>(
    original: &toml::Table,
    typed: &T,
) -> std::result::Result<(), ConfigError> {
    use toml::Value;
    let round = Value::try_from(typed).map_err(|e| ConfigError::rule(e.to_string()))?;
    fn show(v: &Value) -> String {
        let t = v.to_string();
        if t.chars().count() > 40 {
            t.chars().take(40).collect::<String>() + "…"
        } else {
            t
        }
    }
    fn walk(key: &str, v: &Value, round: Option<&Value>) -> std::result::Result<(), ConfigError> {
        match v {
            Value::Table(t) => {
                for (k, x) in t {
                    let path = if key.is_empty() {
                        k.clone()
                    } else {
                        format!("{key}.{k}")
                    };
                    walk(&path, x, round.and_then(|r| r.get(k)))?;
                }
                Ok(())
            }
            Value::Array(items) => {
                if let Some(Value::Array(r)) = round {
                    if r.len() < items.len() {
                        return Err(ConfigError::rule(format!(
                            "{key} has {} entries, but the setting takes {}",
                            items.len(),
                            r.len()
                        )));
                    }
                }
                // A point's coordinates may repeat (`mean_cm = [3, 3]`).
                let is_point = POINT_KEYS.iter().any(|k| key.ends_with(k));
                for (i, a) in items.iter().enumerate() {
                    if !is_point && items[..i].contains(a) {
                        return Err(ConfigError::rule(format!(
                            "{key}: {} is listed twice",
                            show(a)
                        )));
                    }
                    if let Value::Table(t) = a {
                        // A table's identity is its `name` when it has one, else its `object`.
                        let id = if t.contains_key("name") {
                            "name"
                        } else {
                            "object"
                        };
                        {
                            if let Some(x) = t.get(id) {
                                let twice = items[..i].iter().any(|b| b.get(id) == Some(x));
                                if twice {
                                    return Err(ConfigError::rule(format!(
                                        "{key}: two entries with {id} = {}",
                                        show(x)
                                    )));
                                }
                            }
                        }
                    }
                    let r = match round {
                        Some(Value::Array(r)) => r.get(i),
                        _ => None,
                    };
                    walk(&format!("{key}[{i}]"), a, r)?;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }
    walk("", &Value::Table(original.clone()), Some(&round))
}

#[cfg(test)]
mod tests {
    use super::merge;

    fn table(text: &str) -> toml::Table {
        text.parse().unwrap()
    }

    #[test]
    fn a_merge_keeps_the_base_where_over_is_silent_and_replaces_a_chosen_variant_whole() {
        let base = table(
            "parameters = \"all\"\n[dmp]\ngated_dims = [6]\nalpha_z = 25.0\n\
             [dmp.gating]\nkind = \"sigmoid\"\ncentre = 0.9\n[timing]\napproach_distance = 0.3\n",
        );
        let over = table(
            "parameters = \"shape\"\n[dmp]\nalpha_z = 12.5\n[dmp.gating]\nkind = \"phase\"\n",
        );
        let want = table(
            "parameters = \"shape\"\n[dmp]\ngated_dims = [6]\nalpha_z = 12.5\n\
             [dmp.gating]\nkind = \"phase\"\n[timing]\napproach_distance = 0.3\n",
        );
        assert_eq!(merge(base.clone(), over), want);
        assert_eq!(merge(base.clone(), toml::Table::new()), base);
    }

    /// A small experiment file's contents: a count and a scale.
    #[derive(Debug, PartialEq, serde::Serialize, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Small {
        n: usize,
        scale: crate::experiments::Scale,
    }

    impl crate::experiments::ExperimentConfig for Small {
        fn check(&self) -> Result<(), crate::config::ConfigError> {
            crate::config::require("n", self.n, (1..=100).contains(&self.n), "1..=100")?;
            super::super::common::check_scale(&self.scale)
        }
    }

    fn load(text: &str, quick: bool) -> Result<Small, crate::experiments::ExperimentError> {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("small.toml"), text).unwrap();
        let opts = crate::experiments::RunOptions {
            out: dir.path().join("out"),
            experiments_dir: dir.path().to_path_buf(),
            quick,
            seeds: vec![1],
            force: false,
            stop: Default::default(),
        };
        super::load_config::<Small>(&opts, "small", false)
    }

    const SMALL: &str = "n = 10\n[scale]\nupdates = 30\nrollouts = 20\neval_positions = 20\n";

    #[test]
    fn a_quick_table_replaces_the_files_own_keys_and_is_checked_on_every_run() {
        let text = format!("{SMALL}[quick]\nn = 2\n[quick.scale]\nupdates = 2\n");
        let full = load(&text, false).unwrap();
        assert_eq!(
            (full.n, full.scale.updates, full.scale.rollouts),
            (10, 30, 20)
        );
        let quick = load(&text, true).unwrap();
        // Key by key: the quick scale keeps the file's rollouts and evaluation positions.
        assert_eq!(
            (quick.n, quick.scale.updates, quick.scale.rollouts),
            (2, 2, 20)
        );
        // Without a [quick] table, --quick runs the file as it is.
        assert_eq!(load(SMALL, true).unwrap(), full);
        // A bad or unknown [quick] value is refused on a full-scale run too, naming [quick] and the key.
        for (bad, key) in [("[quick]\nn = 0\n", "n"), ("[quick]\nnn = 2\n", "nn")] {
            let e = load(&format!("{SMALL}{bad}"), false)
                .unwrap_err()
                .to_string();
            assert!(e.contains("[quick]") && e.contains(key), "{e}");
        }
        let e = load(&format!("quick = 3\n{SMALL}"), false)
            .unwrap_err()
            .to_string();
        assert!(e.contains("quick: expected a table"), "{e}");
    }
}
