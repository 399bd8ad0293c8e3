//! The I/O pieces behind issue 14, through the library: JSON with non-finite numbers, CSV round trips of the
//! session rows, the output-folder lock, temporary files, bounded reads and CSV checks.

use pi2grasp::report::lock::{LockError, OutputLock, LOCK_FILE};
use pi2grasp::report::validate::{check_csv, Col, CsvSpec};
use pi2grasp::report::{json, read_text_limited, sweep_temporaries, temp_path, write_atomic};
use pi2grasp::session::{CurveRow, EvaluationRow};
use serde::{Deserialize, Serialize};

#[derive(Debug, PartialEq, Serialize, Deserialize)]
enum Kind {
    Unit,
    Scale(f64),
    Pair { a: f64, b: Option<f64> },
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct Nested {
    x: f64,
    xs: Vec<f64>,
    maybe: Option<f64>,
    kinds: Vec<Kind>,
    tuple: (f32, u128),
    name: String,
}

fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn json_keeps_nan_and_infinities_everywhere_and_finite_numbers_unchanged() {
    let v = Nested {
        x: f64::NAN,
        xs: vec![1.0, f64::INFINITY, -0.1, f64::NEG_INFINITY, 1e-300],
        maybe: Some(f64::NAN),
        kinds: vec![
            Kind::Unit,
            Kind::Scale(f64::INFINITY),
            Kind::Pair {
                a: f64::NEG_INFINITY,
                b: Some(f64::NAN),
            },
        ],
        tuple: (f32::NAN, u128::MAX),
        name: "NaN".into(),
    };
    for text in [
        json::to_string(&v).unwrap(),
        json::to_string_pretty(&v).unwrap(),
    ] {
        assert!(!text.contains("null"), "{text}");
        let back: Nested = json::from_str(&text).unwrap();
        assert!(same_bits(back.x, v.x));
        assert_eq!(back.xs.len(), v.xs.len());
        for (a, b) in back.xs.iter().zip(&v.xs) {
            assert!(same_bits(*a, *b), "{a} vs {b}");
        }
        assert!(back.maybe.unwrap().is_nan());
        assert_eq!(back.kinds[0], Kind::Unit);
        assert_eq!(back.kinds[1], Kind::Scale(f64::INFINITY));
        match &back.kinds[2] {
            Kind::Pair { a, b } => assert!(*a == f64::NEG_INFINITY && b.unwrap().is_nan()),
            other => panic!("{other:?}"),
        }
        assert!(back.tuple.0.is_nan() && back.tuple.1 == u128::MAX);
        // A string field holding "NaN" stays a string.
        assert_eq!(back.name, "NaN");
    }
    // Without non-finite values the bytes are serde_json's.
    let finite = Nested {
        x: 0.1 + 0.2,
        xs: vec![1.0, 2.5e-17],
        maybe: None,
        kinds: vec![Kind::Scale(3.0)],
        tuple: (1.5, 7),
        name: "x".into(),
    };
    assert_eq!(
        json::to_string_pretty(&finite).unwrap(),
        serde_json::to_string_pretty(&finite).unwrap()
    );
    // A string where a float is expected is refused unless it is one of the three.
    let bad = json::to_string(&finite)
        .unwrap()
        .replace("0.30000000000000004", "\"nan\"");
    let err = json::from_str::<Nested>(&bad).unwrap_err().to_string();
    assert!(err.contains("NaN"), "{err}");
    // Trailing garbage is refused, as by serde_json.
    assert!(json::from_str::<Nested>(&(json::to_string(&finite).unwrap() + "x")).is_err());
}

#[test]
fn session_csv_rows_round_trip_non_finite_values() {
    let rows = [CurveRow {
        update: 0,
        rollouts: 0,
        success_rate: 0.0,
        exploration_success_rate: None,
        exploration_lift_success_rate: None,
        lift_success_rate: 0.0,
        mean_error_mm: f64::NAN,
        faulted_rollouts: 2,
        skipped_updates: 1,
        lift_faults: None,
    }];
    let evals = vec![EvaluationRow {
        update: 0,
        position: 0,
        object_x: 0.7,
        object_y: f64::NEG_INFINITY,
        success: false,
        relative_error_mm: f64::INFINITY,
        lift: false,
        fault: "ik, \"quoted\"".into(),
    }];
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(&rows[0]).unwrap();
    let bytes = w.into_inner().unwrap();
    let back: Vec<CurveRow> = csv::Reader::from_reader(&bytes[..])
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap();
    assert!(back[0].mean_error_mm.is_nan());
    assert_eq!(back[0].exploration_success_rate, None);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.serialize(&evals[0]).unwrap();
    let bytes = w.into_inner().unwrap();
    let back: Vec<EvaluationRow> = csv::Reader::from_reader(&bytes[..])
        .deserialize()
        .collect::<Result<_, _>>()
        .unwrap();
    assert_eq!(back, evals);
}

#[test]
fn the_lock_refuses_a_second_holder_and_cleans_up_after_itself() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("a").join("b");
    let first = OutputLock::acquire(&dir, 0).unwrap();
    assert!(dir.join(LOCK_FILE).exists());
    let pid = std::process::id().to_string();
    match OutputLock::acquire(&dir, 0) {
        Err(e @ LockError::Busy { .. }) => {
            let text = e.to_string();
            assert!(text.contains(&pid) && text.contains("in use"), "{text}");
        }
        other => panic!("a second lock was granted: {other:?}"),
    }
    // The refused attempt removed nothing.
    assert!(dir.join(LOCK_FILE).exists());
    drop(first);
    // Nothing was written: the folders the lock created are gone again.
    assert!(!tmp.path().join("a").exists());
    // A folder that holds results stays, without the lock file.
    let second = OutputLock::acquire(&dir, 0).unwrap();
    std::fs::write(dir.join("result.csv"), "x\n").unwrap();
    drop(second);
    assert!(dir.join("result.csv").exists());
    assert!(!dir.join(LOCK_FILE).exists());
    // A file in the way is a named error.
    let file = tmp.path().join("file");
    std::fs::write(&file, "x").unwrap();
    let text = OutputLock::acquire(&file, 0).unwrap_err().to_string();
    assert!(
        text.contains("not a folder") && text.contains("file"),
        "{text}"
    );
}

#[test]
fn temporaries_are_hidden_removed_on_errors_and_swept() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    assert_eq!(temp_path(&d.join("a.json")), d.join(".a.json.tmp"));
    assert_eq!(temp_path(&d.join("f.png")), d.join(".f.png.tmp.png"));
    // A failed write (the target is a folder) names the file and leaves no temporary file.
    std::fs::create_dir(d.join("taken.csv")).unwrap();
    let err = write_atomic(&d.join("taken.csv"), b"x")
        .unwrap_err()
        .to_string();
    assert!(err.contains("taken.csv"), "{err}");
    assert!(!d.join(".taken.csv.tmp").exists());
    write_atomic(&d.join("ok.csv"), b"y").unwrap();
    assert_eq!(std::fs::read(d.join("ok.csv")).unwrap(), b"y");
    // Leftovers, also one level down; other files stay.
    std::fs::create_dir(d.join("sub")).unwrap();
    for f in [
        ".x.json.tmp",
        "fig.tmp.png",
        ".fig.png.tmp.png",
        "sub/.y.csv.tmp",
    ] {
        std::fs::write(d.join(f), b"").unwrap();
    }
    std::fs::write(d.join(".hidden"), b"").unwrap();
    let swept = sweep_temporaries(d, 1);
    assert_eq!(swept.len(), 4, "{swept:?}");
    assert!(d.join(".hidden").exists() && d.join("ok.csv").exists());
}

#[test]
fn bounded_reads_refuse_endless_and_oversized_inputs() {
    let tmp = tempfile::tempdir().unwrap();
    let err = read_text_limited(std::path::Path::new("/dev/zero"), 1 << 20)
        .unwrap_err()
        .to_string();
    assert!(err.contains("/dev/zero") && err.contains("limit"), "{err}");
    let f = tmp.path().join("f.toml");
    std::fs::write(&f, vec![b'#'; 2 << 20]).unwrap();
    assert!(read_text_limited(&f, 1 << 20).is_err());
    assert_eq!(read_text_limited(&f, 2 << 20).unwrap().len(), 2 << 20);
    std::fs::write(&f, [0xff, 0xfe]).unwrap();
    let err = read_text_limited(&f, 1 << 20).unwrap_err().to_string();
    assert!(err.contains("UTF-8"), "{err}");
}

#[test]
fn csv_checks_name_file_line_and_column() {
    let tmp = tempfile::tempdir().unwrap();
    let spec = CsvSpec {
        file: "t.csv",
        columns: &[
            ("n", Col::Count),
            ("rate", Col::Rate),
            ("e", Col::NonNegOrNaN),
        ],
    };
    let check = |body: &str| {
        std::fs::write(tmp.path().join("t.csv"), body).unwrap();
        check_csv(tmp.path(), &spec).map_err(|e| e.to_string())
    };
    assert_eq!(check("n,rate,e\n1,0.5,NaN\n2,1,0\n"), Ok(2));
    for (body, needle) in [
        ("", "empty"),
        ("n,rate,e\n", "no rows"),
        ("n,rate\n1,0.5\n", "header"),
        ("n,rate,e\n1,0.5,1\n-1,0.5,1\n", "line 3, column n"),
        ("n,rate,e\n1,1.5,1\n", "line 2, column rate"),
        ("n,rate,e\n1,NaN,1\n", "column rate"),
        ("n,rate,e\n1,0.5,inf\n", "column e"),
        ("n,rate,e\n1,0.5,-2\n", "column e"),
        ("n,rate,e\n1,0.5\n", "line 2"),
    ] {
        let err = check(body).unwrap_err();
        assert!(
            err.contains("t.csv") && err.contains(needle),
            "{body:?}: {err}"
        );
    }
}
