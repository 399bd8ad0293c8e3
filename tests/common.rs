//! Helpers shared by the test modules.

use std::process::{Command, Stdio};

/// Runs the `pi2grasp` binary with `args` (no standard input); returns its exit code and stderr + stdout.
pub fn pi2grasp(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_pi2grasp"))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    let text =
        String::from_utf8_lossy(&out.stderr).into_owned() + &String::from_utf8_lossy(&out.stdout);
    (out.status.code().unwrap_or(-1), text)
}
