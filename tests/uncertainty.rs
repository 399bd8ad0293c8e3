//! Uncertainty distributions beyond the paper's Gaussian: sample statistics within tolerance (mixture
//! weights, means and covariance; yaw σ; uniform bounds and covariance), the moment-matched Gaussian, and
//! validation of `[uncertainty]` tables that names the bad key.

use pi2grasp::grasp::uncertainty::{gaussian_with_covariance, ObjectOffset};
use pi2grasp::grasp::{PositionDistribution, RotatedGaussian, UncertaintySpec};
use pi2grasp::session::LearnConfig;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 200_000;

fn draws(d: &dyn PositionDistribution, seed: u64) -> Vec<ObjectOffset> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..N).map(|_| d.sample(&mut rng)).collect()
}

/// Mean (x, y) and covariance of the draws.
fn moments(xs: &[ObjectOffset]) -> ([f64; 2], [[f64; 2]; 2]) {
    let n = xs.len() as f64;
    let m = [
        xs.iter().map(|o| o.dx).sum::<f64>() / n,
        xs.iter().map(|o| o.dy).sum::<f64>() / n,
    ];
    let mut c = [[0.0; 2]; 2];
    for o in xs {
        let d = [o.dx - m[0], o.dy - m[1]];
        for i in 0..2 {
            for j in 0..2 {
                c[i][j] += d[i] * d[j] / (n - 1.0);
            }
        }
    }
    (m, c)
}

fn spec(text: &str) -> UncertaintySpec {
    toml::from_str(text).unwrap_or_else(|e| panic!("{text}: {e}"))
}

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} vs {b} (tolerance {tol})");
}

fn close_matrix(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2], tol: f64, what: &str) {
    for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
        close(*x, *y, tol, what);
    }
}

const MIXTURE: &str = r#"
kind = "mixture"
components = [
  { weight = 1.0, mean_cm = [-3.0, 1.0], alpha_deg = 0.0, sigma_major_cm = 1.0, sigma_minor_cm = 0.5 },
  { weight = 3.0, mean_cm = [1.0, -0.3333333333333333], alpha_deg = 90.0, sigma_major_cm = 2.0, sigma_minor_cm = 0.2 },
]
"#;

#[test]
fn mixture_draws_have_its_weights_means_and_covariance() {
    let s = spec(MIXTURE);
    let built = s.build().unwrap();
    let xs = draws(built.distribution.as_ref(), 1);
    let (m, c) = moments(&xs);
    // The weighted mean is the nominal position.
    close(m[0], 0.0, 4e-4, "mean x");
    close(m[1], 0.0, 4e-4, "mean y");
    close_matrix(
        &c,
        &built.covariance,
        0.02 * built.covariance[0][0],
        "covariance",
    );
    // The analytic mixture covariance: Σ w (Σ_i + μ_i μ_iᵀ).
    let xx = 0.25 * (1e-4 + 9e-4) + 0.75 * (0.04e-4 + 1e-4);
    close(built.covariance[0][0], xx, 1e-12, "analytic xx");
    // A quarter of the draws come from the first component (left of x = −1 cm, a 2σ margin).
    let left = xs.iter().filter(|o| o.dx < -0.01).count() as f64 / N as f64;
    close(left, 0.25, 0.01, "weight of the first component");
    assert!(xs.iter().all(|o| o.yaw == 0.0));
}

#[test]
fn pose_draws_have_the_yaw_sigma_and_the_position_covariance() {
    let s = spec(
        "kind = \"pose\"\nalpha_deg = 45.0\nsigma_major_cm = 5.0\nsigma_minor_cm = 0.5\nyaw_sigma_deg = 10.0",
    );
    let built = s.build().unwrap();
    assert!((built.yaw_sigma - 10f64.to_radians()).abs() < 1e-15);
    let xs = draws(built.distribution.as_ref(), 2);
    let yaw_sd = (xs.iter().map(|o| o.yaw * o.yaw).sum::<f64>() / N as f64).sqrt();
    close(yaw_sd.to_degrees(), 10.0, 0.1, "yaw σ (degrees)");
    let (_, c) = moments(&xs);
    let g = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians())
        .unwrap()
        .covariance();
    close_matrix(&c, &g, 0.02 * g[0][0], "position covariance");
    // Yaw and position are independent.
    let cross = xs.iter().map(|o| o.yaw * o.dx).sum::<f64>() / N as f64;
    close(
        cross,
        0.0,
        3.0 * 0.05 * 10f64.to_radians() / (N as f64).sqrt(),
        "yaw–x covariance",
    );
}

#[test]
fn uniform_draws_stay_in_the_rectangle_and_fill_it() {
    let s = spec("kind = \"uniform\"\nalpha_deg = 30.0\nhalf_major_cm = 6.0\nhalf_minor_cm = 1.0");
    let built = s.build().unwrap();
    let xs = draws(built.distribution.as_ref(), 3);
    let (sn, cs) = 30f64.to_radians().sin_cos();
    let uv: Vec<(f64, f64)> = xs
        .iter()
        .map(|o| (o.dx * cs + o.dy * sn, -o.dx * sn + o.dy * cs))
        .collect();
    assert!(uv
        .iter()
        .all(|(u, v)| u.abs() <= 0.06 + 1e-12 && v.abs() <= 0.01 + 1e-12));
    // Every tenth of the long side gets a tenth of the draws.
    for k in 0..10 {
        let lo = -0.06 + 0.012 * k as f64;
        let share = uv
            .iter()
            .filter(|(u, _)| *u >= lo && *u < lo + 0.012)
            .count() as f64
            / N as f64;
        close(share, 0.1, 0.005, "share of a tenth of the side");
    }
    let (_, c) = moments(&xs);
    close_matrix(
        &c,
        &built.covariance,
        0.02 * built.covariance[0][0],
        "covariance",
    );
    // A half-side a has σ = a/√3.
    let g = s.matched_gaussian().unwrap();
    close(g.sigma_major, 0.06 / 3f64.sqrt(), 1e-12, "matched σ major");
    close(g.sigma_minor, 0.01 / 3f64.sqrt(), 1e-12, "matched σ minor");
    close(g.alpha.to_degrees(), 30.0, 1e-9, "matched α");
}

#[test]
fn the_matched_gaussian_has_the_same_covariance() {
    for (a, b, alpha) in [
        (0.05, 0.005, 0.3),
        (0.02, 0.02, 0.0),
        (0.03, 0.0, -1.2),
        (0.01, 0.04, 2.0),
    ] {
        let g = RotatedGaussian::new(a, b, alpha).unwrap();
        let m = gaussian_with_covariance(g.covariance()).unwrap();
        let (c1, c2) = (g.covariance(), m.covariance());
        close_matrix(&c1, &c2, 1e-15, "covariance");
        assert!(m.sigma_major >= m.sigma_minor);
    }
    // The mixture of the shipped experiment: two 1 × 0.5 cm hypotheses 8 cm apart along 45°.
    let s = spec(
        r#"kind = "mixture"
components = [
  { weight = 0.5, mean_cm = [-2.8284271247461903, -2.8284271247461903], alpha_deg = 45.0, sigma_major_cm = 1.0, sigma_minor_cm = 0.5 },
  { weight = 0.5, mean_cm = [2.8284271247461903, 2.8284271247461903], alpha_deg = 45.0, sigma_major_cm = 1.0, sigma_minor_cm = 0.5 },
]"#,
    );
    let g = s.matched_gaussian().unwrap();
    close(
        g.sigma_major,
        0.17f64.sqrt() / 10.0,
        1e-12,
        "σ major = √(4² + 1²) cm",
    );
    close(g.sigma_minor, 0.005, 1e-12, "σ minor");
    close(g.alpha.to_degrees(), 45.0, 1e-9, "α");
}

#[test]
fn bad_uncertainty_tables_are_refused_naming_the_key() {
    let bad: [(&str, &str); 9] = [
        ("kind = \"banana\"", "banana"),
        (
            "kind = \"uniform\"\nalpha_deg = 0.0\nhalf_major_cm = -1.0\nhalf_minor_cm = 1.0",
            "uncertainty.half_major_cm",
        ),
        (
            "kind = \"pose\"\nalpha_deg = 0.0\nsigma_major_cm = 1.0\nsigma_minor_cm = 1.0\nyaw_sigma_deg = 120.0",
            "uncertainty.yaw_sigma_deg",
        ),
        (
            "kind = \"gaussian\"\nalpha_deg = 0.0\nsigma_major_cm = 80.0\nsigma_minor_cm = 1.0",
            "uncertainty.sigma_major_cm",
        ),
        ("kind = \"mixture\"\ncomponents = []", "uncertainty.components"),
        (
            "kind = \"mixture\"\ncomponents = [{ weight = 0.0, mean_cm = [0.0, 0.0], alpha_deg = 0.0, sigma_major_cm = 1.0, sigma_minor_cm = 1.0 }]",
            "uncertainty.components[0].weight",
        ),
        (
            "kind = \"mixture\"\ncomponents = [{ weight = 1.0, mean_cm = [0.0, 0.0], alpha_deg = 0.0, sigma_major_cm = 1.0, sigma_minor_cm = -2.0 }]",
            "uncertainty.components[0].sigma_minor_cm",
        ),
        (
            "kind = \"mixture\"\ncomponents = [{ weight = 1.0, mean_cm = [4.0, 0.0], alpha_deg = 0.0, sigma_major_cm = 1.0, sigma_minor_cm = 1.0 }]",
            "weighted mean",
        ),
        (
            "kind = \"uniform\"\nalpha_deg = 0.0\nhalf_major_cm = 1.0\nhalf_minor_cm = 1.0\nsigma_cm = 2.0",
            "sigma_cm",
        ),
    ];
    for (text, key) in bad {
        let msg = match toml::from_str::<UncertaintySpec>(text) {
            Err(e) => e.to_string(),
            Ok(s) => s.check().unwrap_err().to_string(),
        };
        assert!(msg.contains(key), "{text:?}: {msg}");
    }
}

#[test]
fn a_learn_config_takes_an_uncertainty_table_and_checks_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("c.toml");
    std::fs::write(
        &path,
        "seed = 4\n[uncertainty]\nkind = \"uniform\"\nalpha_deg = 45.0\nhalf_major_cm = 8.0\nhalf_minor_cm = 1.0\n",
    )
    .unwrap();
    let c = LearnConfig::from_toml_file(&path).unwrap().check().unwrap();
    assert_eq!(c.uncertainty.kind(), "uniform");
    // The analyses defined on the paper's Gaussian refuse it rather than use the unused α, σ.
    assert!(c
        .distribution()
        .unwrap_err()
        .to_string()
        .contains("uniform"));
    c.position_distribution().unwrap();
    // It survives config.resolved.toml.
    let back: LearnConfig = toml::from_str(&c.to_toml().unwrap()).unwrap();
    assert_eq!(back, *c);
    // Without the table, the resolved configuration is as before (no `uncertainty` key).
    assert!(!LearnConfig::default()
        .to_toml()
        .unwrap()
        .contains("uncertainty"));
    std::fs::write(
        &path,
        "[uncertainty]\nkind = \"uniform\"\nalpha_deg = 45.0\nhalf_major_cm = 8.0\nhalf_minor_cm = 1000.0\n",
    )
    .unwrap();
    let e = LearnConfig::from_toml_file(&path)
        .unwrap()
        .check()
        .unwrap_err();
    assert_eq!(e.key(), Some("uncertainty.half_minor_cm"), "{e}");
    // The uncertainty is one setting: a table of kind "gaussian" is the paper's Gaussian of the flat keys,
    // and is written as those keys.
    let table = LearnConfig::from_toml_str(
        "[uncertainty]\nkind = \"gaussian\"\nalpha_deg = 90.0\nsigma_major_cm = 3.0\nsigma_minor_cm = 1.0\n",
    )
    .unwrap();
    let flat = LearnConfig::from_toml_str(
        "alpha_deg = 90.0\nsigma_major_cm = 3.0\nsigma_minor_cm = 1.0\n",
    )
    .unwrap();
    assert_eq!(table, flat);
    assert_eq!(flat.uncertainty, UncertaintySpec::gaussian(90.0, 3.0, 1.0));
    let text = table.to_toml().unwrap();
    assert!(
        text.contains("alpha_deg = 90.0\n") && !text.contains("[uncertainty]"),
        "{text}"
    );
    assert_eq!(LearnConfig::default().uncertainty, UncertaintySpec::PAPER);
    // A flat key beside a table would not be used: refused, naming it.
    let e = LearnConfig::from_toml_str(
        "sigma_major_cm = 2.0\n[uncertainty]\nkind = \"uniform\"\nalpha_deg = 45.0\nhalf_major_cm = 8.0\nhalf_minor_cm = 1.0\n",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("sigma_major_cm = 2 beside an [uncertainty] table"),
        "{e}"
    );
}

/// `eval --uncertainty FILE` draws its trials from the file's `[uncertainty]` table: the Gaussian kind gives
/// exactly the trials of the α/σ options, a uniform rectangle stays inside its bounds, position + yaw
/// turns the object (`object_yaw_deg`), and a file without the table, a bad kind or α/σ options beside it
/// are refused.
#[test]
fn eval_draws_from_an_uncertainty_table() {
    use crate::common::pi2grasp;
    use pi2grasp::grasp::policy::Timing;
    use pi2grasp::grasp::{GraspDefinition, GraspPolicy};
    use pi2grasp::scene::{models_dir, Scene};

    let tmp = tempfile::tempdir().unwrap();
    let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
    let policy = GraspPolicy::initial(
        &GraspDefinition::cylinder_power_grasp(),
        &scene.object_nominal,
        Timing::default(),
    )
    .unwrap();
    let pfile = tmp.path().join("policy.json");
    std::fs::write(&pfile, policy.to_json().unwrap()).unwrap();
    let p = pfile.to_str().unwrap();
    let nominal = scene.object_nominal.translation.vector;
    let eval = |name: &str, extra: &[&str]| -> (i32, String, Vec<Vec<String>>) {
        let out = tmp.path().join(name);
        let o = out.to_str().unwrap();
        let mut args = vec![
            "eval", "--policy", p, "--trials", "3", "--seed", "4", "--out", o,
        ];
        args.extend_from_slice(extra);
        let (code, text) = pi2grasp(&args);
        let rows = std::fs::read_to_string(out.join("eval.csv"))
            .map(|t| {
                t.lines()
                    .map(|l| l.split(',').map(str::to_string).collect())
                    .collect()
            })
            .unwrap_or_default();
        (code, text, rows)
    };
    let write = |name: &str, text: &str| {
        let f = tmp.path().join(name);
        std::fs::write(&f, text).unwrap();
        f.to_str().unwrap().to_string()
    };

    let g = write(
        "g.toml",
        "[uncertainty]\nkind = \"gaussian\"\nalpha_deg = 30.0\nsigma_major_cm = 4.0\nsigma_minor_cm = 1.0\n",
    );
    let (code, text, from_file) = eval("g", &["--uncertainty", &g]);
    assert_eq!(code, 0, "{text}");
    let (code, text, from_args) = eval(
        "a",
        &[
            "--alpha-deg",
            "30",
            "--sigma-major-cm",
            "4",
            "--sigma-minor-cm",
            "1",
        ],
    );
    assert_eq!(code, 0, "{text}");
    assert_eq!(
        from_file, from_args,
        "the Gaussian kind draws as the options do"
    );
    assert_eq!(
        from_file[0].last().map(String::as_str),
        Some("object_yaw_deg")
    );
    assert_eq!(from_file.len(), 4);

    let u = write(
        "u.toml",
        "[uncertainty]\nkind = \"uniform\"\nalpha_deg = 0.0\nhalf_major_cm = 2.0\nhalf_minor_cm = 1.0\n",
    );
    let (code, text, rows) = eval("u", &["--uncertainty", &u]);
    assert_eq!(code, 0, "{text}");
    for r in &rows[1..] {
        let x: f64 = r[1].parse().unwrap();
        let y: f64 = r[2].parse().unwrap();
        assert!((x - nominal.x).abs() <= 0.02 + 1e-12, "{r:?}");
        assert!((y - nominal.y).abs() <= 0.01 + 1e-12, "{r:?}");
        assert_eq!(r[7].parse::<f64>().unwrap(), 0.0, "{r:?}");
    }

    let pose = write(
        "pose.toml",
        "[uncertainty]\nkind = \"pose\"\nalpha_deg = 0.0\nsigma_major_cm = 0.0\nsigma_minor_cm = 0.0\n\
         yaw_sigma_deg = 10.0\n",
    );
    let (code, text, rows) = eval("pose", &["--uncertainty", &pose]);
    assert_eq!(code, 0, "{text}");
    let yaws: Vec<f64> = rows[1..].iter().map(|r| r[7].parse().unwrap()).collect();
    assert!(
        yaws.iter().all(|y| y.abs() < 60.0) && yaws.iter().any(|y| y.abs() > 0.1),
        "{yaws:?}"
    );

    let none = write("none.toml", "updates = 3\n");
    let (code, text, _) = eval("n", &["--uncertainty", &none]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("no [uncertainty] table"), "{text}");
    let bad = write("bad.toml", "[uncertainty]\nkind = \"cauchy\"\n");
    let (code, text, _) = eval("b", &["--uncertainty", &bad]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("cauchy") && !text.contains("panicked"),
        "{text}"
    );
    let (code, text, _) = eval("c", &["--uncertainty", &g, "--alpha-deg", "10"]);
    assert_eq!(code, 2, "α beside --uncertainty is a usage error: {text}");
}
