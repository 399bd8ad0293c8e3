//! The command line's conventions: `--version` with the git commit, `pi2grasp completions SHELL` and
//! `pi2grasp man` generated from the clap definitions, `NO_COLOR` in logs, and progress bars that stay
//! quiet when the output is not a terminal.

use std::io::IsTerminal;

use anyhow::Result;
use clap::{Args, CommandFactory};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// `--version`: the crate's version and the git commit it was built from (`build.rs`; "unknown" outside a
/// git checkout, e.g. from a source tarball).
pub const VERSION: &str = concat!(
    env!("CARGO_PKG_VERSION"),
    " (commit ",
    env!("PI2GRASP_GIT_COMMIT"),
    ")"
);

/// Options of `pi2grasp completions`.
#[derive(Debug, Args)]
pub struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// Prints the completion script of `a.shell` on stdout.
pub fn completions(a: CompletionsArgs) -> Result<()> {
    let mut cmd = super::Cli::command();
    clap_complete::generate(a.shell, &mut cmd, "pi2grasp", &mut std::io::stdout());
    Ok(())
}

/// Prints the man page (roff) on stdout, sub-commands included.
pub fn man() -> Result<()> {
    let cmd = super::Cli::command();
    let mut out = std::io::stdout().lock();
    clap_mangen::Man::new(cmd.clone()).render(&mut out)?;
    // One section per sub-command with its own options, as `man git-…` pages would hold them.
    for sub in cmd.get_subcommands().filter(|s| !s.is_hide_set()) {
        // Printed once and the process ends: leaking the few names is harmless.
        let name: &'static str = Box::leak(format!("pi2grasp-{}", sub.get_name()).into_boxed_str());
        let sub = sub.clone().name(name).version(VERSION);
        clap_mangen::Man::new(sub).render(&mut out)?;
    }
    Ok(())
}

/// Whether log lines on stderr may carry ANSI colours: not when `NO_COLOR` is set to anything non-empty
/// (<https://no-color.org>), nor when stderr is not a terminal.
pub fn colour_on_stderr() -> bool {
    let no_color = std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty());
    !no_color && std::io::stderr().is_terminal()
}

/// Where progress goes: stderr when both stdout and stderr are terminals, else nowhere (piped or
/// redirected output stays free of it).
pub(super) fn progress_target() -> ProgressDrawTarget {
    if std::io::stdout().is_terminal() && std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    }
}

/// A spinner on stderr with `message` for a run of unknown length (`plan`), ticking every 200 ms;
/// hidden when the output is not a terminal.
pub fn spinner(message: &str) -> ProgressBar {
    let s = ProgressBar::with_draw_target(None, progress_target());
    s.set_style(
        ProgressStyle::with_template("{spinner} {msg} [{elapsed}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    s.set_message(message.to_string());
    s.enable_steady_tick(std::time::Duration::from_millis(200));
    s
}

/// A progress bar on stderr of `len` steps with `template`, hidden unless both stdout and stderr are
/// terminals.
pub fn progress_bar(len: u64, template: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(len), progress_target());
    bar.set_style(
        ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar
}
