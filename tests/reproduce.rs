//! `pi2grasp reproduce` and `pi2grasp plot` end to end (the quick scale: the suite's shared run,
//! `common::reproduce_all_quick`), and their handling of bad input.

use std::path::Path;
use std::process::{Command, Output};

use pi2grasp::experiments::{files_of, names};

use crate::common::{copy_tree, reproduce_all_quick};

fn pi2grasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_pi2grasp"))
        .args(args)
        .output()
        .expect("spawning pi2grasp")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The header of a CSV file, checking that it has at least one data row and that every row has as many
/// fields as the header.
fn csv_header(path: &Path) -> Vec<String> {
    let mut r = csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows: Vec<csv::StringRecord> = r.records().map(|x| x.unwrap()).collect();
    assert!(!rows.is_empty(), "{} has no rows", path.display());
    assert!(rows.iter().all(|x| x.len() == header.len()));
    header
}

fn has_columns(path: &Path, cols: &[&str]) {
    let h = csv_header(path);
    for c in cols {
        assert!(
            h.iter().any(|x| x == c),
            "{} lacks column {c}: {h:?}",
            path.display()
        );
    }
}

fn check_folder(root: &Path) {
    for name in names() {
        let dir = root.join(name);
        let summary = std::fs::read_to_string(dir.join("summary.md")).unwrap();
        assert!(summary.trim().len() > 20, "{name}: summary.md is empty");
        let resolved = std::fs::read_to_string(dir.join("config.resolved.toml")).unwrap();
        let v: toml::Value = toml::from_str(&resolved).unwrap();
        assert_eq!(v["experiment"].as_str(), Some(name));
        for f in files_of(name) {
            let p = dir.join(f);
            assert!(p.is_file(), "{} is missing", p.display());
            if f.ends_with(".csv") {
                csv_header(&p);
            } else if f.ends_with(".png") {
                let bytes = std::fs::read(&p).unwrap();
                assert!(
                    bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
                    "{} is not a PNG",
                    p.display()
                );
            }
        }
    }
    has_columns(
        &root.join("fig3/learning_curves.csv"),
        &["alpha_deg", "seed", "update", "success_rate"],
    );
    has_columns(
        &root.join("table1/table1.csv"),
        &["sigma_train_cm", "sigma_test_cm", "success_rate"],
    );
    has_columns(
        &root.join("fig4/adaptation.csv"),
        &["alpha_deg", "yaw_rad", "direction_deg"],
    );
    has_columns(
        &root.join("fig5/flex.csv"),
        &["t", "f1_mean", "f2_mean", "p", "significant"],
    );
    has_columns(
        &root.join("finger_swap/failures.csv"),
        &["variant", "trials", "failures"],
    );
    has_columns(
        &root.join("fig6/cells.csv"),
        &["policy", "trials", "failures", "faults"],
    );
    has_columns(
        &root.join("fig7/grasps.csv"),
        &[
            "volume",
            "epsilon",
            "robustness",
            "initial_success",
            "final_success",
            "fresh_initial_success",
            "fresh_final_success",
        ],
    );
    has_columns(
        &root.join("fig7/fresh.csv"),
        &["grasp", "seed", "policy", "index", "success", "lift"],
    );
    has_columns(
        &root.join("fig7/correlations.csv"),
        &["quality", "success", "spearman_rho", "p", "n"],
    );
    // The quick scale: 2 updates, 4 α, 1 seed → 12 curve rows; 3 × 3 table cells.
    assert_eq!(
        csv::Reader::from_path(root.join("fig3/learning_curves.csv"))
            .unwrap()
            .records()
            .count(),
        12
    );
    assert_eq!(
        csv::Reader::from_path(root.join("table1/table1.csv"))
            .unwrap()
            .records()
            .count(),
        9
    );
}

#[test]
#[ignore = "slow: reads the shared reproduce all --quick (~2 min on 2 cores); full suite: scripts/test.sh"]
fn reproduce_all_quick_writes_every_file_and_plot_redraws_them() {
    // The shared run (`reproduce all --quick --threads 2`), read only; what changes files works on a copy.
    let shared = &reproduce_all_quick().results;
    check_folder(shared);
    // Fig. 4–6 and the finger swap reused fig3's sessions rather than running their own.
    for name in ["fig4", "fig5", "finger_swap", "fig6"] {
        assert!(
            !shared.join(name).join("sessions").exists(),
            "{name} ran its own sessions"
        );
    }
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("results");
    copy_tree(shared, &out);
    // Redraw from the CSVs alone.
    let png = out.join("fig6/fig6.png");
    std::fs::remove_file(&png).unwrap();
    let o = pi2grasp(&["plot", out.to_str().unwrap()]);
    assert!(o.status.success(), "plot failed: {}", stderr(&o));
    assert!(png.is_file());
    // A second run into the same (own) folder is allowed and reuses the complete sessions.
    let o = pi2grasp(&[
        "reproduce",
        "fig4",
        "--quick",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "rerun failed: {}", stderr(&o));
}

#[test]
fn unknown_names_and_usage_errors_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    let o = pi2grasp(&[
        "reproduce",
        "fig3",
        "fig99",
        "--quick",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("unknown experiment 'fig99'"),
        "{}",
        stderr(&o)
    );
    assert!(!out.exists(), "nothing may be written for a refused run");
    // clap usage errors: no name, a malformed seed list.
    assert_eq!(pi2grasp(&["reproduce"]).status.code(), Some(2));
    assert_eq!(
        pi2grasp(&["reproduce", "fig3", "--seeds", "1,x"])
            .status
            .code(),
        Some(2)
    );
    let o = pi2grasp(&[
        "reproduce",
        "fig3",
        "--seeds",
        "1,1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let o = pi2grasp(&["plot", tmp.path().join("missing").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn a_foreign_output_folder_is_refused_without_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("r");
    std::fs::create_dir_all(out.join("fig3")).unwrap();
    std::fs::write(out.join("fig3/thesis.tex"), "mine").unwrap();
    let o = pi2grasp(&[
        "reproduce",
        "fig3",
        "--quick",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("thesis.tex") && e.contains("--force"), "{e}");
    assert!(!out.join("fig3/summary.md").exists());
    assert!(!out.join("fig3/sessions").exists());
    // A foreign file inside a session folder counts too.
    std::fs::remove_file(out.join("fig3/thesis.tex")).unwrap();
    std::fs::create_dir_all(out.join("fig3/sessions/alpha_0_seed_1")).unwrap();
    std::fs::write(out.join("fig3/sessions/alpha_0_seed_1/notes.txt"), "mine").unwrap();
    let o = pi2grasp(&[
        "reproduce",
        "fig3",
        "--quick",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("notes.txt"));
}

#[test]
fn a_malformed_experiment_file_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let exp = tmp.path().join("experiments");
    std::fs::create_dir_all(&exp).unwrap();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("experiments");
    for name in names().into_iter().chain(["protocol"]) {
        std::fs::copy(
            src.join(format!("{name}.toml")),
            exp.join(format!("{name}.toml")),
        )
        .unwrap();
    }
    let out = tmp.path().join("r");
    let run = || {
        pi2grasp(&[
            "reproduce",
            "table1",
            "--quick",
            "--out",
            out.to_str().unwrap(),
            "--experiments",
            exp.to_str().unwrap(),
        ])
    };
    // An unknown key.
    let text = std::fs::read_to_string(exp.join("table1.toml")).unwrap();
    std::fs::write(exp.join("table1.toml"), format!("sigma_cm = 3\n{text}")).unwrap();
    let o = run();
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("table1.toml") && stderr(&o).contains("sigma_cm"),
        "{}",
        stderr(&o)
    );
    // A value out of range.
    std::fs::write(
        exp.join("table1.toml"),
        text.replace("[0.5, 1.0, 5.0]", "[0.5, -1.0]"),
    )
    .unwrap();
    let o = run();
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("sigmas_cm"), "{}", stderr(&o));
    // Not TOML at all.
    std::fs::write(exp.join("table1.toml"), "[[[").unwrap();
    assert_eq!(run().status.code(), Some(1));
    assert!(!out.exists());
    // The shared protocol: an unknown key, and a gated dimension the DMP does not have, are named in it.
    std::fs::write(exp.join("table1.toml"), &text).unwrap();
    let protocol = std::fs::read_to_string(exp.join("protocol.toml")).unwrap();
    for (from, to, needle) in [
        ("[timing]", "[timing]\nreach_speed = 2.0", "reach_speed"),
        (
            "gated_dims = [6, 7, 8, 9]",
            "gated_dims = [6, 7, 8, 99]",
            "99",
        ),
    ] {
        assert!(protocol.contains(from), "protocol.toml has no {from}");
        std::fs::write(exp.join("protocol.toml"), protocol.replace(from, to)).unwrap();
        let o = run();
        assert_eq!(o.status.code(), Some(1));
        assert!(
            stderr(&o).contains("protocol.toml") && stderr(&o).contains(needle),
            "{}",
            stderr(&o)
        );
        assert!(!out.exists());
    }
}
