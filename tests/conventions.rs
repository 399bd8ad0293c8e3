//! The command line's conventions: `--version` with the git commit, completions and the man page from the
//! clap definitions, no colour codes in logs when `NO_COLOR` is set or stderr is not a terminal, no
//! progress bar when the output is piped, and `--help` as the option reference that docs/commands.md
//! cannot contradict.

use std::process::{Command, Stdio};

use crate::common::pi2grasp;

#[test]
fn version_names_the_commit() {
    let (code, text) = pi2grasp(&["--version"]);
    assert_eq!(code, 0);
    let line = text.trim();
    assert!(
        line.starts_with(&format!("pi2grasp {} (commit ", env!("CARGO_PKG_VERSION"))),
        "{line}"
    );
    // In a git checkout (CI's fresh clone is one) the commit is HEAD's, else "unknown".
    let head = Command::new("git")
        .args(["rev-parse", "--short=12", "HEAD"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    match head {
        // The binary was built from some commit of this checkout; after a new commit without a rebuild
        // it may be the one before, so check the form and that git knows it.
        Some(_) => {
            let commit = line.rsplit("commit ").next().unwrap().trim_end_matches(')');
            assert_eq!(commit.len(), 12, "{line}");
            let known = Command::new("git")
                .args(["cat-file", "-e", &format!("{commit}^{{commit}}")])
                .current_dir(env!("CARGO_MANIFEST_DIR"))
                .status()
                .unwrap();
            assert!(known.success(), "{commit} is not a commit of this checkout");
        }
        None => assert!(line.ends_with("(commit unknown)"), "{line}"),
    }
}

#[test]
fn completions_and_man_page_cover_every_subcommand() {
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let (code, text) = pi2grasp(&["completions", shell]);
        assert_eq!(code, 0, "{shell}: {text}");
        for sub in ["learn", "eval", "render", "check", "reproduce", "man"] {
            assert!(text.contains(sub), "{shell} completions lack {sub}");
        }
    }
    let (code, text) = pi2grasp(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(
        text.contains("--animate") && text.contains("--junit"),
        "options complete too"
    );
    let (code, _) = pi2grasp(&["completions", "tcsh"]);
    assert_eq!(code, 2, "an unknown shell is a usage error");
    let (code, man) = pi2grasp(&["man"]);
    assert_eq!(code, 0);
    assert!(man.contains(".TH pi2grasp 1"), "roff title");
    for sub in ["learn", "check", "render"] {
        assert!(
            man.contains(&format!(".TH pi2grasp-{sub} 1")),
            "man section of {sub}"
        );
    }
    assert!(
        man.contains("\\-\\-margin"),
        "check's options are documented"
    );
}

/// stderr (and stdout) of `pi2grasp -v plan …`, a short run that logs at info level; under a pseudo-terminal
/// (util-linux's `script`) when `tty`.
fn logged_plan(dir: &std::path::Path, tty: bool, no_color: bool) -> String {
    let bin = env!("CARGO_BIN_EXE_pi2grasp");
    let out_dir = dir.join(format!("p{}{}", u8::from(tty), u8::from(no_color)));
    let args = format!(
        "{bin} -v plan --object cylinder --top 1 --no-validate --out {}",
        out_dir.display()
    );
    let mut cmd = if tty {
        let mut c = Command::new("script");
        c.args(["-qec", &args, "/dev/null"]);
        c
    } else {
        let mut c = Command::new("sh");
        c.args(["-c", &args]);
        c
    };
    if no_color {
        cmd.env("NO_COLOR", "1");
    } else {
        cmd.env_remove("NO_COLOR");
    }
    let out = cmd
        .env_remove("RUST_LOG")
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout)
}

#[test]
fn logs_have_colour_only_on_a_terminal_without_no_color() {
    let tmp = tempfile::tempdir().unwrap();
    // tracing's colour codes: dimmed timestamps, a green INFO.
    let coloured = |t: &str| t.contains("\u{1b}[2m") || t.contains("\u{1b}[32m");
    let piped = logged_plan(tmp.path(), false, false);
    assert!(piped.contains("INFO"), "{piped}");
    assert!(
        !piped.contains('\u{1b}'),
        "escape codes in piped output: {piped:?}"
    );
    assert!(
        !piped.contains('\r'),
        "a progress spinner in piped output: {piped:?}"
    );
    if Command::new("script").arg("--version").output().is_err() {
        eprintln!("skipped the terminal half: util-linux's script is not installed");
        return;
    }
    let tty = logged_plan(tmp.path(), true, false);
    assert!(
        tty.contains("INFO") && coloured(&tty),
        "a terminal gets colour: {tty:?}"
    );
    let plain = logged_plan(tmp.path(), true, true);
    assert!(plain.contains("INFO"), "{plain}");
    assert!(!coloured(&plain), "NO_COLOR=1 on a terminal: {plain:?}");
}

/// The option tokens (`--name`) of `text`.
fn options_in(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while let Some(k) = text[i..].find("--") {
        let start = i + k;
        let before_ok =
            start == 0 || !(b[start - 1].is_ascii_alphanumeric() || b[start - 1] == b'-');
        let mut end = start + 2;
        while end < b.len()
            && (b[end].is_ascii_lowercase() || b[end].is_ascii_digit() || b[end] == b'-')
        {
            end += 1;
        }
        if before_ok && end > start + 2 && b[start + 2].is_ascii_lowercase() {
            out.push(text[start..end].to_string());
        }
        i = end.max(start + 2);
    }
    out
}

/// `--help` is the option reference (docs/commands.md says so); the page that says what each subcommand
/// does names options too, and every one it names is an option of the subcommand it is written for: the
/// row's own, or, inside a span `` `learn --grasp` `` or `` `pi2grasp learn --config …` ``, that span's.
/// So the page cannot keep an option that was renamed or removed.
#[test]
fn every_option_docs_commands_names_is_in_its_subcommands_help() {
    let page =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/commands.md")).unwrap();
    let (code, top) = pi2grasp(&["--help"]);
    assert_eq!(code, 0);
    let mut helps = std::collections::BTreeMap::new();
    let mut help_of = |sub: &str| -> String {
        helps
            .entry(sub.to_string())
            .or_insert_with(|| {
                let (code, text) = pi2grasp(&[sub, "--help"]);
                assert_eq!(code, 0, "pi2grasp {sub} --help: {text}");
                options_in(&text).join(" ") + " "
            })
            .clone()
    };
    let is_sub = |w: &str| top.lines().any(|l| l.split_whitespace().next() == Some(w));
    let mut checked = 0;
    for row in page.lines().filter(|l| l.starts_with("| `pi2grasp ")) {
        let own = row["| `pi2grasp ".len()..]
            .split(|c: char| c.is_whitespace() || c == '`')
            .next()
            .unwrap();
        assert!(
            is_sub(own),
            "docs/commands.md names `{own}`, which `pi2grasp --help` does not list"
        );
        // Backtick spans alternate with text: odd pieces are spans.
        for (k, piece) in row.split('`').enumerate() {
            let mut words = piece.split_whitespace();
            let first = words.next().unwrap_or("");
            let span_sub = match first {
                "pi2grasp" => words.next().filter(|w| is_sub(w)),
                w if k % 2 == 1 && is_sub(w) && w != "check" => Some(w),
                _ => None,
            };
            let sub = span_sub.unwrap_or(own);
            for opt in options_in(piece) {
                assert!(
                    help_of(sub).contains(&format!("{opt} ")),
                    "docs/commands.md names {opt} for `pi2grasp {sub}`, which its --help does not list"
                );
                checked += 1;
            }
        }
    }
    assert!(
        checked > 80,
        "only {checked} options found in docs/commands.md"
    );
}
