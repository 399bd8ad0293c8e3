//! A user's own object, end to end (issue 22, part 1): a session, its policies and the planner's grasp files
//! carry the object file itself (MJCF text, meshes, SHA-256 digest), so that `eval`, `render`, `export` and
//! `learn --resume` work from another folder after the object file is gone; a different object under the
//! same name, and a grasp on another object, are refused naming both digests; a mesh object (binary STL)
//! plans, learns and evaluates; a file that breaks the object convention gets an error saying what is
//! expected. Real binary, real simulation, real files (kept small: 1 update, K = E = 2).

use std::path::Path;
use std::process::{Command, Output, Stdio};

use pi2grasp::scene::embedded::object_digest;
use pi2grasp::scene::objects::{load_object_file, load_object_scene, ObjectError};

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");

/// Runs the binary in folder `cwd`.
fn run_in(cwd: &Path, args: &[&str]) -> Output {
    Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .expect("the binary starts")
}

fn text(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned() + &String::from_utf8_lossy(&o.stdout)
}

fn ok(o: Output) -> String {
    assert!(o.status.success(), "{}", text(&o));
    text(&o)
}

fn refused(o: Output) -> String {
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    text(&o)
}

/// A user's box, 6 × 6 × 16 cm (../shared/reference/user-objects/box.xml).
const BOX: &str = r#"<mujoco>
  <geom name="object_geom" type="box" size="0.03 0.03 0.08" mass="0.3" condim="3" friction="0.4 0.005 0.0001"
        solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16" rgba="0.3 0.7 0.3 1"/>
  <site name="object_centre" pos="0 0 0" size="0.005"/>
</mujoco>
"#;

/// Another object under the same file name: a mug (cylinder with a box handle).
const MUG: &str = r#"<mujoco>
  <geom name="object_geom" type="cylinder" size="0.04 0.05" mass="0.27" condim="3" friction="0.4 0.005 0.0001"
        contype="8" conaffinity="16"/>
  <geom name="handle" type="box" size="0.01 0.006 0.03" pos="0.05 0 0" mass="0.03" condim="3"
        friction="0.4 0.005 0.0001" contype="8" conaffinity="16"/>
  <site name="object_centre" pos="0.004 0 0" size="0.005"/>
</mujoco>
"#;

fn digest(xml: &str) -> String {
    object_digest(xml.as_bytes(), &[])
}

/// Plans one grasp of `box.xml` in `dir` (without the execution checks, to keep it short) and learns one
/// update from it: `dir/plan/grasp_1.json`, `dir/session/`.
fn box_session(dir: &Path) {
    std::fs::write(dir.join("box.xml"), BOX).unwrap();
    ok(run_in(
        dir,
        &[
            "plan",
            "--object",
            "box.xml",
            "--top",
            "1",
            "--no-validate",
            "--out",
            "plan",
        ],
    ));
    ok(run_in(
        dir,
        &[
            "learn",
            "--object",
            "box.xml",
            "--grasp",
            "plan/grasp_1.json",
            "--updates",
            "1",
            "--rollouts",
            "2",
            "--eval-positions",
            "2",
            "--threads",
            "2",
            "--out",
            "session",
        ],
    ));
}

#[test]
fn a_session_from_an_object_file_runs_from_another_folder_after_the_file_is_deleted() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    box_session(&a);
    let session = a.join("session");
    let policy = session.join("policy_final.json");
    let p = policy.to_str().unwrap();
    // The session records the object itself, by its name and digest (SHA-256 of the file).
    let config = std::fs::read_to_string(session.join("config.resolved.toml")).unwrap();
    assert!(config.contains("object = \"box\""), "{config}");
    assert!(config.contains(&digest(BOX)), "{config}");
    let policy_text = std::fs::read_to_string(&policy).unwrap();
    assert!(policy_text.contains(&digest(BOX)));
    let eval = ["eval", "--policy", p, "--trials", "3", "--seed", "5"];
    ok(run_in(&a, &[&eval[..], &["--out", "eval"]].concat()));
    let before = std::fs::read(a.join("eval/eval.csv")).unwrap();

    // The object file is gone; the other folder holds a different object under the names `box` and
    // `box.xml`, which the old code would have run the policy on.
    std::fs::remove_file(a.join("box.xml")).unwrap();
    std::fs::write(b.join("box.xml"), MUG).unwrap();
    std::fs::write(b.join("box"), MUG).unwrap();
    ok(run_in(&b, &[&eval[..], &["--out", "eval"]].concat()));
    assert_eq!(
        std::fs::read(b.join("eval/eval.csv")).unwrap(),
        before,
        "eval from another folder ran on another object"
    );
    ok(run_in(
        &b,
        &[
            "render", "--policy", p, "--width", "96", "--height", "72", "--frames", "2", "--out",
            "render",
        ],
    ));
    assert!(b.join("render/filmstrip.png").is_file());
    ok(run_in(
        &b,
        &[
            "export",
            "--policy",
            p,
            "--time-scale",
            "12",
            "--out",
            "export",
        ],
    ));
    assert!(b.join("export/wam_joints.csv").is_file());
    // Resumed from the other folder: the session is extended by one update.
    let toml = session.join("config.resolved.toml");
    std::fs::write(&toml, config.replace("updates = 1\n", "updates = 2\n")).unwrap();
    ok(run_in(
        &b,
        &[
            "learn",
            "--resume",
            session.to_str().unwrap(),
            "--threads",
            "2",
        ],
    ));
    let curve = std::fs::read_to_string(session.join("learning_curve.csv")).unwrap();
    assert_eq!(curve.lines().count(), 4, "{curve}");

    // A grasp file of the box is only executed on the box: given another object under the same name, or
    // the cylinder, it is refused naming both objects' digests ...
    let grasp = a.join("plan/grasp_1.json");
    let g = grasp.to_str().unwrap();
    let short = [
        "--updates",
        "1",
        "--rollouts",
        "2",
        "--eval-positions",
        "2",
        "--force",
    ];
    for (object, other_digest) in [
        ("box.xml", digest(MUG)),
        (
            "cylinder",
            pi2grasp::scene::objects::shipped_digest("cylinder").unwrap(),
        ),
    ] {
        let e = refused(run_in(
            &b,
            &[
                &[
                    "learn", "--grasp", g, "--object", object, "--out", "refused",
                ][..],
                &short[..],
            ]
            .concat(),
        ));
        assert!(e.contains(&digest(BOX)), "{e}");
        assert!(e.contains(&other_digest), "{e}");
        assert!(!b.join("refused/policy_initial.json").exists());
    }
    // ... and without --object the session learns on the grasp's own object (carried by the file).
    ok(run_in(
        &b,
        &[
            &["learn", "--grasp", g, "--out", "own", "--threads", "2"][..],
            &short[..],
        ]
        .concat(),
    ));
    let own = std::fs::read_to_string(b.join("own/config.resolved.toml")).unwrap();
    assert!(
        own.contains("object = \"box\"") && own.contains(&digest(BOX)),
        "{own}"
    );
}

#[test]
fn a_policy_that_names_an_object_it_does_not_carry_is_never_run_on_a_file_of_that_name() {
    // A policy written before objects were embedded names only `crate` (no shipped object): a file `crate`
    // in the working folder (here the mug) is not taken for it.
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::write(d.join("crate"), MUG).unwrap();
    let scene = load_object_scene("cylinder").unwrap().scene;
    let mut grasp = pi2grasp::grasp::GraspDefinition::cylinder_power_grasp();
    grasp.object = "crate".into();
    grasp.rank = 1;
    let policy = pi2grasp::grasp::GraspPolicy::initial(
        &grasp,
        &scene.object_nominal,
        pi2grasp::grasp::policy::Timing::default(),
    )
    .unwrap();
    std::fs::write(d.join("old.json"), policy.to_json().unwrap()).unwrap();
    let e = refused(run_in(
        d,
        &[
            "eval", "--policy", "old.json", "--trials", "2", "--out", "e",
        ],
    ));
    assert!(
        e.contains("'crate' is not one of the shipped objects"),
        "{e}"
    );
}

#[test]
fn a_mesh_object_plans_learns_and_evaluates_from_a_copy_that_is_then_deleted() {
    // The shipped mesh bottle: a mesh geom read back with its compiled vertices, resting on the table.
    let shipped = load_object_scene("bottle-mesh").unwrap();
    let g = &shipped.shape.geoms;
    assert_eq!(g.len(), 1);
    assert_eq!(g[0].kind, pi2grasp::mujoco::GeomKind::Mesh);
    assert!(g[0].vertices.len() >= 300, "{}", g[0].vertices.len());
    let z = shipped.scene.object_nominal.translation.z;
    assert!((z - 0.80).abs() < 1e-3, "the 20 cm bottle's centre at {z}");
    assert!(shipped.embedded.is_none());
    // A copy in a temporary folder is carried with its STL into the session and the policy.
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects");
    for f in ["bottle-mesh.xml", "bottle-mesh.stl"] {
        std::fs::copy(root.join(f), a.join(f)).unwrap();
    }
    ok(run_in(
        &a,
        &[
            "learn",
            "--object",
            "bottle-mesh.xml",
            "--updates",
            "1",
            "--rollouts",
            "2",
            "--eval-positions",
            "2",
            "--threads",
            "2",
            "--out",
            "session",
        ],
    ));
    let policy = a.join("session/policy_final.json");
    let text = std::fs::read_to_string(&policy).unwrap();
    assert!(text.contains("\"file\": \"bottle-mesh.stl\""));
    assert!(
        text.contains(&shipped.digest),
        "the copy's digest is the shipped one's"
    );
    for f in ["bottle-mesh.xml", "bottle-mesh.stl"] {
        std::fs::remove_file(a.join(f)).unwrap();
    }
    let out = ok(run_in(
        &b,
        &[
            "eval",
            "--policy",
            policy.to_str().unwrap(),
            "--trials",
            "3",
            "--out",
            "eval",
        ],
    ));
    assert!(out.contains("success rate"), "{out}");
}

#[test]
fn an_object_file_that_breaks_the_convention_says_what_is_expected() {
    let tmp = tempfile::tempdir().unwrap();
    let check = |name: &str, xml: &str, expected: &str| {
        let p = tmp.path().join(name);
        std::fs::write(&p, xml).unwrap();
        let e = load_object_file(&p).err().unwrap();
        assert!(
            matches!(e, ObjectError::InvalidObject { .. }),
            "{name}: {e}"
        );
        assert!(e.to_string().contains(expected), "{name}: {e}");
    };
    // MuJoCo's default contact bits.
    check(
        "default_bits.xml",
        &BOX.replace(" contype=\"8\" conaffinity=\"16\"", ""),
        "contype 1 / conaffinity 1 (MuJoCo's default",
    );
    // An <asset> in a primitive object.
    check(
        "asset.xml",
        &BOX.replace(
            "<mujoco>",
            "<mujoco><asset><material name=\"green\" rgba=\"0 1 0 1\"/></asset>",
        ),
        "may hold only the <mesh> elements",
    );
    // No mass.
    check(
        "no_mass.xml",
        &BOX.replace(" mass=\"0.3\"", ""),
        "gives no mass",
    );
    // No object_centre.
    check(
        "no_centre.xml",
        &BOX.replace("object_centre", "centre"),
        "object_centre",
    );
    // A mesh file named with a folder.
    check(
        "mesh_path.xml",
        r#"<mujoco><asset><mesh name="m" file="../meshes/m.stl"/></asset>
           <geom type="mesh" mesh="m" mass="0.3" contype="8" conaffinity="16"/>
           <site name="object_centre"/></mujoco>"#,
        "bare name of a binary STL file",
    );
    // The planner (and learn) give the same message through the binary, with exit code 1.
    let e = refused(run_in(
        tmp.path(),
        &["plan", "--object", "default_bits.xml", "--out", "plan"],
    ));
    assert!(
        e.contains("expected contype=\"8\" conaffinity=\"16\""),
        "{e}"
    );
}
