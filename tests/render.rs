//! `pi2grasp render` and the headless renderer (OSMesa): real simulation, real pictures.
//!
//! The pictures are checked for content (pixel variance), geometry (the object's colour mask lies where
//! the camera's projection puts the simulated object), determinism (same bytes twice) and bad input.

use std::path::Path;

use pi2grasp::mujoco::render::{Camera, Image, Renderer};
use pi2grasp::mujoco::ObjType;
use pi2grasp::render::keyframe_times;
use pi2grasp::scene::Scene;
use pi2grasp::session::{initial_policy, LearnConfig};

use crate::common::pi2grasp;

/// The cylinder's initial policy, written as `learn` writes policy_initial.json.
fn write_policy(dir: &Path) -> std::path::PathBuf {
    let config = LearnConfig::default();
    let scene = Scene::load(pi2grasp::scene::models_dir().join("scene_cylinder.xml")).unwrap();
    let policy = initial_policy(&config, &scene).unwrap();
    let path = dir.join("policy_initial.json");
    std::fs::write(&path, policy.to_json().unwrap()).unwrap();
    path
}

fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "RGB PNG");
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn variance(bytes: &[u8]) -> f64 {
    let n = bytes.len() as f64;
    let mean = bytes.iter().map(|&b| b as f64).sum::<f64>() / n;
    bytes
        .iter()
        .map(|&b| (b as f64 - mean).powi(2))
        .sum::<f64>()
        / n
}

/// The cylinder's paint (0.85, 0.2, 0.15) under any light: red well above green and blue. Nothing else
/// in the scene is (the table is 0.62, 0.45, 0.3; sites, the only other red, are hidden).
fn object_mask(img: &Image) -> Vec<(usize, usize)> {
    let mut px = Vec::new();
    for y in 0..img.height {
        for x in 0..img.width {
            let [r, g, b] = img.pixel(x, y).map(|v| v as f64);
            if r > 60.0 && r > 2.2 * g && r > 2.2 * b {
                px.push((x, y));
            }
        }
    }
    px
}

fn centroid(px: &[(usize, usize)]) -> [f64; 2] {
    let n = px.len() as f64;
    [
        px.iter().map(|p| p.0 as f64 + 0.5).sum::<f64>() / n,
        px.iter().map(|p| p.1 as f64 + 0.5).sum::<f64>() / n,
    ]
}

#[test]
fn keyframes_are_approach_contact_closed_lifted() {
    let timing = pi2grasp::grasp::policy::Timing::default();
    let t: Vec<(f64, Option<&str>)> = keyframe_times(&timing, 4)
        .unwrap()
        .iter()
        .map(|k| (k.time, k.name))
        .collect();
    // T = 3 s, settle 0.3 s, lift 0.4 s, hold 0.2 s (Timing::default, SETTLE_TIME).
    let want = [
        (0.75, "approach"),
        (1.5, "contact"),
        (3.3, "closed"),
        (3.9, "lifted"),
    ];
    for ((time, name), (wt, wn)) in t.iter().zip(want) {
        assert!((time - wt).abs() < 1e-9, "{t:?}");
        assert_eq!(*name, Some(wn));
    }
    assert_eq!(keyframe_times(&timing, 1).unwrap()[0].name, Some("lifted"));
    let seven = keyframe_times(&timing, 7).unwrap();
    assert!(seven.windows(2).all(|w| w[0].time < w[1].time));
    assert_eq!(seven.iter().filter(|k| k.name.is_some()).count(), 4);
    assert!(keyframe_times(&timing, 0)
        .unwrap_err()
        .contains("frames = 0"));
}

#[test]
fn the_object_is_drawn_where_the_simulation_puts_it() {
    let scene = Scene::load(pi2grasp::scene::models_dir().join("scene_cylinder.xml")).unwrap();
    let mut renderer = Renderer::new(scene.model.clone(), 320, 240).unwrap();
    let camera = Camera::Model(scene.model.id(ObjType::Camera, "top").unwrap());
    let side = Camera::Model(scene.model.id(ObjType::Camera, "overview").unwrap());
    let mut data = scene.new_data().unwrap();
    let mut seen = Vec::new();
    for (dx, dy) in [(0.0, 0.0), (0.12, -0.1), (-0.1, 0.15)] {
        scene.place_object(&mut data, dx, dy, 0.0);
        data.forward().unwrap();
        let centre = scene.object_pose(&data).translation.vector;
        for cam in [&camera, &side] {
            let img = renderer.render(&mut data, cam).unwrap();
            assert_eq!(
                (img.width, img.height, img.rgb.len()),
                (320, 240, 320 * 240 * 3)
            );
            assert!(variance(&img.rgb) > 100.0, "a blank picture");
            let mask = object_mask(&img);
            assert!(mask.len() > 100, "object not visible: {} px", mask.len());
            let c = centroid(&mask);
            let p = renderer.project(&centre).unwrap();
            let miss = ((c[0] - p[0]).powi(2) + (c[1] - p[1]).powi(2)).sqrt();
            // The silhouette's centroid is not exactly the centre's projection (perspective, the visible
            // top face): measured 0.1-0.9 px apart; within 3 px of 320 (the cylinder is ~20-40 px wide).
            assert!(
                miss < 3.0,
                "object at ({dx}, {dy}): mask centroid {c:?}, projected centre {p:?}, {miss:.1} px apart"
            );
            eprintln!("object at ({dx}, {dy}): {miss:.2} px from its projection");
            seen.push(c);
        }
    }
    // The top camera looks down with image right = -world y and image up = +world x (xyaxes 0 -1 0 1 0 0):
    // the object moved to (+x, -y) is drawn up and right, to (-x, +y) down and left.
    assert!(
        seen[2][0] > seen[0][0] + 20.0 && seen[4][0] < seen[0][0] - 20.0,
        "{seen:?}"
    );
    assert!(
        seen[2][1] < seen[0][1] - 20.0 && seen[4][1] > seen[0][1] + 20.0,
        "{seen:?}"
    );
}

#[test]
fn render_writes_the_same_filmstrip_twice() {
    let dir = tempfile::tempdir().unwrap();
    let policy = write_policy(dir.path());
    let mut bytes = Vec::new();
    for run in ["a", "b"] {
        let out = dir.path().join(run);
        let (code, text) = pi2grasp(&[
            "render",
            "--policy",
            policy.to_str().unwrap(),
            "--trials",
            "2",
            "--seed",
            "1",
            "--frames",
            "3",
            "--width",
            "200",
            "--height",
            "150",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{text}");
        let png = out.join("filmstrip.png");
        let (w, h, rgb) = decode(&png);
        // 3 tiles of 200 px with 6 px gaps and 10 px margins; 2 rows of 150 px under a title.
        assert_eq!(w, 2 * 10 + 3 * 200 + 2 * 6);
        assert!(h > 2 * 150, "{h}");
        assert!(variance(&rgb) > 100.0, "a blank filmstrip");
        let csv = std::fs::read_to_string(out.join("filmstrip.csv")).unwrap();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(
            lines[0],
            "trial,object_x,object_y,success,relative_error_mm,lift,fault,frame_times"
        );
        assert_eq!(lines.len(), 3, "{csv}");
        bytes.push((std::fs::read(&png).unwrap(), csv));
    }
    assert!(bytes[0] == bytes[1], "two runs gave different files");
    // Its rows are eval's first trials of the same seed.
    let eval_out = dir.path().join("eval");
    let (code, text) = pi2grasp(&[
        "eval",
        "--policy",
        policy.to_str().unwrap(),
        "--trials",
        "2",
        "--seed",
        "1",
        "--out",
        eval_out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    let eval = std::fs::read_to_string(eval_out.join("eval.csv")).unwrap();
    for (e, r) in eval.lines().skip(1).zip(bytes[0].1.lines().skip(1)) {
        let e: Vec<&str> = e.split(',').collect();
        let r: Vec<&str> = r.split(',').collect();
        assert_eq!(e[..6], r[..6], "render's roll-out differs from eval's");
    }
    // A second run into the same folder is refused without --force.
    let (code, text) = pi2grasp(&[
        "render",
        "--policy",
        policy.to_str().unwrap(),
        "--frames",
        "1",
        "--width",
        "64",
        "--height",
        "48",
        "--out",
        dir.path().join("a").to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("filmstrip") && text.contains("--force"),
        "{text}"
    );
}

#[test]
fn render_refuses_bad_input_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let policy = write_policy(dir.path());
    let p = policy.to_str().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let missing = dir.path().join("nope.json");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["render", "--policy", missing.to_str().unwrap(), "--out", o],
            "nope.json",
        ),
        (
            vec!["render", "--policy", p, "--frames", "0", "--out", o],
            "frames = 0",
        ),
        (
            vec!["render", "--policy", p, "--frames", "13", "--out", o],
            "frames = 13",
        ),
        (
            vec!["render", "--policy", p, "--width", "100000", "--out", o],
            "--width = 100000",
        ),
        (
            vec!["render", "--policy", p, "--height", "3", "--out", o],
            "--height = 3",
        ),
        (
            vec!["render", "--policy", p, "--trials", "0", "--out", o],
            "--trials = 0",
        ),
        (
            vec!["render", "--policy", p, "--dx-cm", "nan", "--out", o],
            "--dx-cm",
        ),
        (
            vec!["render", "--policy", p, "--camera", "nosuch", "--out", o],
            "grasp_closeup",
        ),
    ];
    for (args, needle) in cases {
        let (code, text) = pi2grasp(&args);
        assert_eq!(code, 1, "{args:?}: {text}");
        assert!(
            text.contains(needle),
            "{args:?}: expected {needle:?} in {text}"
        );
        assert!(!text.contains("panicked"), "{args:?}: {text}");
    }
    // Nothing was written by any of them.
    assert!(!out.join("filmstrip.png").exists());
    let (code, text) = pi2grasp(&["render", "--policy", p, "--dx-cm", "1", "--trials", "2"]);
    assert_eq!(code, 2, "usage error: {text}");
}

#[test]
fn a_grasp_is_drawn_closed_on_its_object() {
    let scene = Scene::load(pi2grasp::scene::models_dir().join("scene_cylinder.xml")).unwrap();
    let config = LearnConfig::default();
    let grasp = initial_policy(&config, &scene).unwrap().grasp;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("grasps_3d.png");
    pi2grasp::render::draw_grasps_3d(&path, "cylinder", &scene, &[grasp], 1.5).unwrap();
    let (w, h, rgb) = decode(&path);
    assert_eq!(w, 2 * 10 + 2 * 400 + 6);
    assert!(h > 300, "{h}");
    assert!(variance(&rgb) > 100.0, "a blank picture");
    let img = Image {
        width: w as usize,
        height: h as usize,
        rgb,
    };
    // The cylinder is seen in both views, though the fingers wrap it.
    let mask = object_mask(&img);
    let left = mask.iter().filter(|p| p.0 < 10 + 400).count();
    let right = mask.len() - left;
    assert!(left > 500 && right > 500, "object pixels {left} / {right}");
}
