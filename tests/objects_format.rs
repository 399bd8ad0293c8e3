//! The object format's checks (issue 36 item 6, issue 37 findings 1, 2, 4, 9, 12, 13, 15): angles in
//! radians, `object_centre` at MuJoCo's compiled centre of mass, no file but the mesh files the format
//! allows, a name is a shipped name and a path a path, masses that are masses, one rigid body, exact contact
//! bits, an object the hand can span, empty files, safe names, meshes that face outwards and are used, the
//! robot's name prefixes, and one input limit. Real loader, real MuJoCo, real files in a temporary folder;
//! every shipped object still loads as before.

use std::path::Path;
use std::process::{Command, Output, Stdio};

use pi2grasp::scene::embedded::EmbeddedObject;
use pi2grasp::scene::objects::{load_embedded, load_object_file, ObjectError};

const BIN: &str = env!("CARGO_BIN_EXE_pi2grasp");

/// Runs the binary in folder `cwd`; exit code and stderr + stdout.
fn run_in(cwd: &Path, args: &[&str]) -> (i32, String) {
    let o: Output = Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .stdin(Stdio::null())
        .output()
        .expect("the binary starts");
    let text =
        String::from_utf8_lossy(&o.stderr).into_owned() + &String::from_utf8_lossy(&o.stdout);
    (o.status.code().unwrap_or(-1), text)
}

/// A box object, 6 × 6 × 16 cm, with `geom` (extra attributes of its geom) and `extra` (more elements).
fn box_object(geom: &str, extra: &str) -> String {
    format!(
        r#"<mujoco>
  <geom name="object_geom" type="box" size="0.03 0.03 0.08" mass="0.3" condim="3" friction="0.4 0.005 0.0001"
        contype="8" conaffinity="16" {geom}/>
  {extra}
  <site name="object_centre" pos="0 0 0" size="0.005"/>
</mujoco>
"#
    )
}

/// Writes `text` as `name` in `dir` and loads it; the error's text.
fn refusal(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    match load_object_file(&path) {
        Ok(o) => panic!("{name} was accepted (object '{}'):\n{text}", o.name),
        Err(e) => e.to_string(),
    }
}

/// Loads a carried object; the error's text.
fn embedded_refusal(e: &EmbeddedObject) -> String {
    match load_embedded(e) {
        Ok(o) => panic!("the carried object '{}' was accepted", o.name),
        Err(e) => e.to_string(),
    }
}

fn contains_all(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "expected {p:?} in: {message}");
    }
}

#[test]
fn every_shipped_object_loads() {
    for name in pi2grasp::scene::objects::known_objects().split(", ") {
        let o = pi2grasp::scene::objects::load_object_scene(name)
            .unwrap_or_else(|e| panic!("shipped object {name}: {e}"));
        assert_eq!(o.name, name);
    }
}

#[test]
fn angles_in_degrees_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let m = refusal(tmp.path(), "deg.xml", &box_object(r#"euler="0 90 0""#, ""));
    contains_all(&m, &["deg.xml", "euler", "object_geom", "radian"]);
    let m = refusal(
        tmp.path(),
        "aa.xml",
        &box_object(r#"axisangle="0 1 0 90""#, ""),
    );
    contains_all(&m, &["axisangle", "radian"]);
    let m = refusal(
        tmp.path(),
        "compiler.xml",
        &box_object("", r#"<compiler angle="degree"/>"#),
    );
    contains_all(&m, &["compiler", "radian"]);
    // Radians are fine.
    std::fs::write(
        tmp.path().join("rad.xml"),
        box_object(r#"euler="0 1.5707963 0""#, ""),
    )
    .unwrap();
    load_object_file(&tmp.path().join("rad.xml")).unwrap();
}

#[test]
fn a_misplaced_object_centre_is_refused_with_the_compiled_centre() {
    let tmp = tempfile::tempdir().unwrap();
    let text = box_object("", "").replace(
        r#"<site name="object_centre" pos="0 0 0""#,
        r#"<site name="object_centre" pos="0 0 0.05""#,
    );
    let m = refusal(tmp.path(), "centre.xml", &text);
    contains_all(
        &m,
        &["centre.xml", "object_centre", "0 0 0.05", "pos=\"0 0 0\""],
    );
    // 8.7 m away (issue 37's case).
    let text = box_object("", "").replace(
        r#"<site name="object_centre" pos="0 0 0""#,
        r#"<site name="object_centre" pos="8.7 0 0""#,
    );
    contains_all(&refusal(tmp.path(), "far.xml", &text), &["object_centre"]);
}

#[test]
fn an_object_file_refers_to_no_other_file() {
    let tmp = tempfile::tempdir().unwrap();
    let other = tmp.path().join("leg.xml");
    std::fs::write(
        &other,
        r#"<mujoco><geom type="box" size="0.01 0.01 0.01" pos="0 0 -0.09" mass="0.01" contype="8" conaffinity="16"/></mujoco>"#,
    )
    .unwrap();
    let inc = format!(r#"<include file="{}"/>"#, other.display());
    let m = refusal(tmp.path(), "inc.xml", &box_object("", &inc));
    contains_all(&m, &["inc.xml", "include", "leg.xml"]);
    let m = refusal(
        tmp.path(),
        "hf.xml",
        &box_object(
            "",
            r#"<hfield name="h" file="leg.png" nrow="0" ncol="0" size="1 1 1 1"/>"#,
        ),
    );
    contains_all(&m, &["hf.xml", "file"]);
}

#[test]
fn a_name_is_a_shipped_name_and_a_path_a_path() {
    let tmp = tempfile::tempdir().unwrap();
    // A broken file named like a shipped object, in the working folder: `--object box` is the shipped box.
    std::fs::write(tmp.path().join("box"), "not an object").unwrap();
    let (code, out) = run_in(
        tmp.path(),
        &[
            "plan",
            "--object",
            "box",
            "--top",
            "1",
            "--no-validate",
            "--out",
            "plan",
        ],
    );
    assert_eq!(code, 0, "{out}");
    // A path is a path: `./box` is that file (and refused).
    let (code, out) = run_in(
        tmp.path(),
        &[
            "plan",
            "--object",
            "./box",
            "--top",
            "1",
            "--no-validate",
            "--out",
            "plan2",
        ],
    );
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("./box"), "{out}");
}

#[test]
fn a_grasp_of_an_object_it_does_not_carry_is_refused_not_found_in_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let grasp = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("results/objects/plans/box/grasp_1.json"),
    )
    .unwrap();
    assert!(grasp.contains("\"object\": \"box\""));
    let grasp = grasp.replace("\"object\": \"box\"", "\"object\": \"mybox\"");
    std::fs::write(tmp.path().join("grasp.json"), grasp).unwrap();
    std::fs::write(
        tmp.path().join("mybox"),
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/box.xml"))
            .unwrap(),
    )
    .unwrap();
    let (code, out) = run_in(
        tmp.path(),
        &[
            "learn",
            "--grasp",
            "grasp.json",
            "--updates",
            "1",
            "--rollouts",
            "2",
            "--eval-positions",
            "2",
            "--threads",
            "1",
            "--out",
            "s",
        ],
    );
    assert_eq!(code, 1, "{out}");
    contains_all(&out, &["mybox", "not one of the shipped objects"]);
    assert!(!tmp.path().join("s/policy_final.json").exists());
}

#[test]
fn masses_must_be_masses() {
    let tmp = tempfile::tempdir().unwrap();
    for (i, bad) in ["nan", "inf", "0", "-0.3", "heavy"].iter().enumerate() {
        let text = box_object("", "").replace("mass=\"0.3\"", &format!("mass=\"{bad}\""));
        let m = refusal(tmp.path(), &format!("m{i}.xml"), &text);
        contains_all(&m, &["mass", "object_geom"]);
    }
    let text = box_object("", "").replace("mass=\"0.3\"", "density=\"nan\"");
    contains_all(&refusal(tmp.path(), "d.xml", &text), &["density"]);
    // A `mass=` anywhere but a geom's (or an <inertial>'s) attribute is no mass.
    let text =
        box_object("", r#"<site name="mass=heavy" pos="0 0 0.01"/>"#).replace(" mass=\"0.3\"", "");
    contains_all(&refusal(tmp.path(), "site.xml", &text), &["no mass"]);
    // Every geom gives its mass (one without it would weigh 1000 kg/m³).
    let text = box_object(
        "",
        r#"<geom name="lid" type="box" size="0.03 0.03 0.005" pos="0 0 0.085" contype="8" conaffinity="16"/>"#,
    );
    contains_all(&refusal(tmp.path(), "lid.xml", &text), &["lid", "mass"]);
}

#[test]
fn an_object_is_one_body_with_exact_contact_bits_the_hand_can_span() {
    let tmp = tempfile::tempdir().unwrap();
    let leg = r#"<body name="leg" pos="0 0 -0.1"><geom type="box" size="0.01 0.01 0.05" mass="0.01" contype="8" conaffinity="16"/></body>"#;
    contains_all(
        &refusal(tmp.path(), "leg.xml", &box_object("", leg)),
        &["<body>", "leg.xml"],
    );
    let text = box_object("", "").replace(
        r#"contype="8" conaffinity="16""#,
        r#"contype="16" conaffinity="1""#,
    );
    contains_all(
        &refusal(tmp.path(), "bits.xml", &text),
        &["object_geom", "contype 16 / conaffinity 1"],
    );
    let text = box_object("", "").replace(r#"size="0.03 0.03 0.08""#, r#"size="1 1 1""#);
    contains_all(
        &refusal(tmp.path(), "cube.xml", &text),
        &["cube.xml", "BarrettHand"],
    );
}

#[test]
fn empty_files_are_refused_with_a_message() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("empty.xml"), "").unwrap();
    let (code, out) = run_in(
        tmp.path(),
        &[
            "plan",
            "--object",
            "empty.xml",
            "--top",
            "1",
            "--no-validate",
            "--out",
            "p",
        ],
    );
    assert_eq!(code, 1, "{out}");
    contains_all(&out, &["empty.xml", "empty"]);
    let mesh = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/bottle-mesh.xml"),
    )
    .unwrap();
    std::fs::write(tmp.path().join("m.xml"), &mesh).unwrap();
    std::fs::write(tmp.path().join("bottle-mesh.stl"), "").unwrap();
    let (code, out) = run_in(
        tmp.path(),
        &[
            "plan",
            "--object",
            "m.xml",
            "--top",
            "1",
            "--no-validate",
            "--out",
            "p",
        ],
    );
    assert_eq!(code, 1, "{out}");
    contains_all(&out, &["bottle-mesh.stl", "empty"]);
    // Carried copies with an empty text or mesh (digest recomputed).
    let e = EmbeddedObject::new("e", "", &[]);
    assert!(embedded_refusal(&e).contains("empty"));
    let e = EmbeddedObject::new("e", &mesh, &[("bottle-mesh.stl".into(), Vec::new())]);
    assert!(embedded_refusal(&e).contains("empty"));
}

#[test]
fn an_object_name_is_never_a_path() {
    let tmp = tempfile::tempdir().unwrap();
    let m = refusal(tmp.path(), "...xml", &box_object("", ""));
    contains_all(&m, &["name"]);
    let e = EmbeddedObject::new("..", &box_object("", ""), &[]);
    assert!(matches!(
        load_embedded(&e),
        Err(ObjectError::InvalidObject { .. })
    ));
    let e = EmbeddedObject::new("a/b", &box_object("", ""), &[]);
    assert!(load_embedded(&e).is_err());
}

/// The shipped bottle's STL with every triangle's vertex order reversed (turned inside out).
fn inside_out_stl() -> Vec<u8> {
    let b =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/bottle-mesh.stl"))
            .unwrap();
    let mut out = b[..84].to_vec();
    for t in b[84..].chunks_exact(50) {
        out.extend_from_slice(&t[..12]);
        out.extend_from_slice(&t[12..24]);
        out.extend_from_slice(&t[36..48]);
        out.extend_from_slice(&t[24..36]);
        out.extend_from_slice(&t[48..50]);
    }
    out
}

#[test]
fn meshes_face_outwards_are_used_and_names_keep_off_the_robots() {
    let tmp = tempfile::tempdir().unwrap();
    let mesh = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/bottle-mesh.xml"),
    )
    .unwrap();
    std::fs::write(tmp.path().join("bottle-mesh.stl"), inside_out_stl()).unwrap();
    contains_all(
        &refusal(tmp.path(), "inside.xml", &mesh),
        &["bottle-mesh.stl", "inside out"],
    );
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/bottle-mesh.stl"),
        tmp.path().join("bottle-mesh.stl"),
    )
    .unwrap();
    let mirrored = mesh.replace(
        r#"file="bottle-mesh.stl"/>"#,
        r#"file="bottle-mesh.stl" scale="-1 1 1"/>"#,
    );
    contains_all(
        &refusal(tmp.path(), "mirrored.xml", &mirrored),
        &["scale", "inside out"],
    );
    std::fs::copy(
        tmp.path().join("bottle-mesh.stl"),
        tmp.path().join("spare.stl"),
    )
    .unwrap();
    let extra = mesh.replace(
        r#"<mesh name="bottle_mesh" file="bottle-mesh.stl"/>"#,
        r#"<mesh name="bottle_mesh" file="bottle-mesh.stl"/><mesh name="spare" file="spare.stl"/>"#,
    );
    contains_all(
        &refusal(tmp.path(), "extra.xml", &extra),
        &["spare", "no geom"],
    );
    // A carried copy with a mesh file its <asset> does not name.
    let bytes = std::fs::read(tmp.path().join("bottle-mesh.stl")).unwrap();
    let e = EmbeddedObject::new(
        "b",
        &mesh,
        &[
            ("bottle-mesh.stl".into(), bytes.clone()),
            ("spare.stl".into(), bytes),
        ],
    );
    assert!(embedded_refusal(&e).contains("spare.stl"));
    let text = box_object(
        "",
        r#"<geom name="bh_pad" type="box" size="0.01 0.01 0.01" mass="0.01" contype="8" conaffinity="16"/>"#,
    );
    contains_all(&refusal(tmp.path(), "bh.xml", &text), &["bh_pad", "bh_"]);
}

#[test]
fn an_object_is_no_larger_than_the_files_that_carry_it_read() {
    let tmp = tempfile::tempdir().unwrap();
    // 300 kB of comment: over the 256 KiB an object may take, refused before any work.
    let big = box_object("", &format!("<!-- {} -->", "x".repeat(300_000)));
    contains_all(
        &refusal(tmp.path(), "big.xml", &big),
        &["big.xml", "256 KiB"],
    );
    let e = EmbeddedObject::new("big", &big, &[]);
    contains_all(&embedded_refusal(&e), &["256 KiB"]);
    // The shipped mesh bottle, carried, is well within it.
    let bottle = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/bottle-mesh.xml"),
    )
    .unwrap();
    let stl =
        std::fs::read(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/objects/bottle-mesh.stl"))
            .unwrap();
    load_embedded(&EmbeddedObject::new(
        "bottle-mesh",
        &bottle,
        &[("bottle-mesh.stl".into(), stl)],
    ))
    .unwrap();
}

/// Issue 37, finding 3: `learn --config C --grasp G` where C names another object than G's is refused,
/// naming both objects (before, C's object was silently replaced by G's).
#[test]
fn a_configurations_object_is_never_replaced_by_the_grasps() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let grasp = pi2grasp::grasp::GraspDefinition::cylinder_power_grasp();
    std::fs::write(
        dir.join("grasp.json"),
        serde_json::to_string_pretty(&grasp).unwrap(),
    )
    .unwrap();
    std::fs::write(dir.join("box.toml"), "object = \"box\"\nupdates = 1\n").unwrap();
    let (code, text) = run_in(
        dir,
        &[
            "learn",
            "--config",
            "box.toml",
            "--grasp",
            "grasp.json",
            "--out",
            "s",
        ],
    );
    assert_eq!(code, 1, "{text}");
    contains_all(
        &text,
        &[
            "--grasp grasp.json holds object 'cylinder'",
            "--config box.toml holds object 'box'",
        ],
    );
    assert!(
        !dir.join("s").join("config.resolved.toml").exists(),
        "{text}"
    );
}
