//! The `pi2grasp` command line: parses arguments and hands over to `cli/`.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// At most this many characters of any one line of an error message: an error never echoes a huge input.
const MAX_LINE: usize = 600;

/// `text` with every line clipped to [`MAX_LINE`] characters.
fn clipped(text: &str) -> String {
    text.lines()
        .map(|l| {
            let n = l.chars().count();
            if n > MAX_LINE {
                let head: String = l.chars().take(MAX_LINE).collect();
                format!("{head}… ({} more characters)", n - MAX_LINE)
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// An error and its causes, `: `-separated, each cause once: a cause whose text the message already
/// holds (an error that prints its source, as `{part}: {source}` does) is not repeated.
fn chain_text(e: &anyhow::Error) -> String {
    let mut out = e.to_string();
    for cause in e.chain().skip(1) {
        let t = cause.to_string();
        if !out.contains(&t) {
            out.push_str(": ");
            out.push_str(&t);
        }
    }
    out
}

/// Gives SIGPIPE back its default action. Rust ignores it, so a write to a pipe whose reader has gone
/// (`pi2grasp grasp … | head`) fails with EPIPE and `println!` panics; with the default action the process
/// ends quietly, as any Unix filter does.
fn restore_sigpipe() {
    // SAFETY: `signal` with a valid signal number and SIG_DFL has no memory-safety preconditions; it runs
    // first thing in `main`, before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    restore_sigpipe();
    let args = match cli::Cli::try_parse() {
        Ok(a) => a,
        Err(e) => {
            let code = e.exit_code();
            let text = e.render().to_string();
            if e.use_stderr() {
                eprintln!("{}", clipped(&text));
            } else {
                print!("{text}");
            }
            return ExitCode::from(u8::try_from(code).unwrap_or(2));
        }
    };
    cli::init_logging(args.verbose);
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", clipped(&chain_text(&e)));
            ExitCode::from(1)
        }
    }
}
