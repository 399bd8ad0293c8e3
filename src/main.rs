//! The `pi2grasp` command line: parses arguments and hands over to `cli/`.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// At most this many characters of any one line of an error message: an error never echoes a huge input.
const MAX_LINE: usize = 400;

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

fn main() -> ExitCode {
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
            eprintln!("error: {}", clipped(&format!("{e:#}")));
            ExitCode::from(1)
        }
    }
}
