//! # Configuration errors: one type for every refused setting
//!
//! Every layer checks its own settings (the optimisers' [`crate::optim::OptimizerConfig`], the DMP's
//! parameters, the movement's [`crate::grasp::policy::Timing`], the object's
//! [`crate::grasp::uncertainty::UncertaintySpec`], a session's [`crate::session::LearnConfig`], the
//! experiments' files) and refuses a bad one with a [`ConfigError`] that names it the way the
//! configuration file spells it: `key = value: expected <the accepted range>`. A layer that holds another
//! layer's settings under a table names them by their full key ([`ConfigError::under`]: `dmp.alpha_z`,
//! `optimizer.h`), so that the message a user reads points at the line to change. Checks run once, where
//! the configuration enters (the command line, a `--config` or experiment file), and give a checked type
//! ([`crate::session::ValidLearnConfig`]) to the code that runs it.
//!
//! Other errors (a file that cannot be read or parsed, a simulation fault) have their own types per layer;
//! a configuration error turns into text only where it is shown.

use std::fmt::Display;

/// A refused setting, or settings that contradict each other.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ConfigError {
    /// A value outside its accepted range.
    #[error("{key} = {value}: expected {expected}")]
    Range {
        /// The setting, as the configuration file spells it (`timing.duration`, `optimizer.h`).
        key: String,
        /// The value given, printed.
        value: String,
        /// What is accepted, in words.
        expected: String,
    },
    /// Settings that are each accepted but not together, or a rule that is not a range: one sentence that
    /// names the settings and what to change.
    #[error("{0}")]
    Rule(String),
    /// An error of one part of a configuration (`[learn]`, `[quick]`, `object_file`), under its name.
    #[error("{part}: {source}")]
    In {
        /// The part, as a reader finds it in the file.
        part: String,
        /// The error within it.
        source: Box<ConfigError>,
    },
}

impl ConfigError {
    /// `key = value: expected …`.
    pub fn range(key: impl Into<String>, value: impl Display, expected: impl Into<String>) -> Self {
        ConfigError::Range {
            key: key.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// A rule in a sentence of its own.
    pub fn rule(sentence: impl Into<String>) -> Self {
        ConfigError::Rule(sentence.into())
    }

    /// The error of a setting held under `table`: a range's key becomes `table.key`; a rule or an error
    /// of a part is put in that part.
    pub fn under(self, table: &str) -> Self {
        match self {
            ConfigError::Range {
                key,
                value,
                expected,
            } => ConfigError::Range {
                key: format!("{table}.{key}"),
                value,
                expected,
            },
            other => other.within(table),
        }
    }

    /// The error put in `part` (`[quick]: …`), whatever its kind.
    pub fn within(self, part: impl Into<String>) -> Self {
        ConfigError::In {
            part: part.into(),
            source: Box::new(self),
        }
    }

    /// The key of a refused range (inside any parts), if it is one.
    pub fn key(&self) -> Option<&str> {
        match self {
            ConfigError::Range { key, .. } => Some(key),
            ConfigError::Rule(_) => None,
            ConfigError::In { source, .. } => source.key(),
        }
    }
}

/// Where a configuration error meets code whose errors are still text, it is shown as text.
impl From<ConfigError> for String {
    fn from(e: ConfigError) -> String {
        e.to_string()
    }
}

/// `Ok` when `holds`, else the range error of `key` with `value`.
pub fn require(
    key: &str,
    value: impl Display,
    holds: bool,
    expected: &str,
) -> Result<(), ConfigError> {
    if holds {
        Ok(())
    } else {
        Err(ConfigError::range(key, value, expected))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_range_names_the_key_the_file_spells() {
        let e = ConfigError::range("h", 0, "a number > 0");
        assert_eq!(e.to_string(), "h = 0: expected a number > 0");
        let e = e.under("optimizer");
        assert_eq!(e.key(), Some("optimizer.h"));
        assert_eq!(e.to_string(), "optimizer.h = 0: expected a number > 0");
    }

    #[test]
    fn a_rule_under_a_table_is_put_in_that_part() {
        let e = ConfigError::rule("a and b contradict each other").under("[learn]");
        assert_eq!(e.to_string(), "[learn]: a and b contradict each other");
        assert_eq!(e.key(), None);
        let e = ConfigError::range("k", 1, "0").within("[quick]");
        assert_eq!(e.to_string(), "[quick]: k = 1: expected 0");
        assert_eq!(e.key(), Some("k"));
        assert!(require("k", 1.5, true, "anything").is_ok());
        assert_eq!(
            String::from(require("k", 1.5, false, "at most 1").unwrap_err()),
            "k = 1.5: expected at most 1"
        );
    }
}
