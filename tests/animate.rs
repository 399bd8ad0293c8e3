//! `pi2grasp render --animate`: the whole roll-out as a GIF (decoded here: frame count, size, delays),
//! the same bytes twice, sizes refused before any simulation, an MP4 where ffmpeg is installed, and the
//! committed animation of the README.

use std::path::{Path, PathBuf};
use std::time::Instant;

use pi2grasp::grasp::GraspPolicy;
use pi2grasp::render::animate::{animation_times, MAX_ANIMATION_FRAMES};
use pi2grasp::render::{GridLayout, MAX_CAPTION_LINES};

use crate::common::pi2grasp;

fn session() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("results/fig3/sessions/alpha_45_seed_1")
}

/// (frames, width, height, delays in 1/100 s) of a GIF file.
fn decode(path: &Path) -> (usize, u16, u16, Vec<u16>) {
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(path).unwrap()).unwrap();
    let (w, h) = (dec.width(), dec.height());
    let mut delays = Vec::new();
    while let Some(f) = dec.read_next_frame().unwrap() {
        assert!(f.left + f.width <= w && f.top + f.height <= h);
        delays.push(f.delay);
    }
    (delays.len(), w, h, delays)
}

fn timing() -> pi2grasp::grasp::policy::Timing {
    let text = std::fs::read_to_string(session().join("policy_final.json")).unwrap();
    GraspPolicy::from_json(&text).unwrap().timing
}

#[test]
fn an_animation_has_a_frame_per_tick_and_the_same_bytes_twice() {
    let tmp = tempfile::tempdir().unwrap();
    let s = session();
    let run = |name: &str| {
        let file = tmp.path().join(name);
        let (code, text) = pi2grasp(&[
            "render",
            "--policy",
            s.join("policy_initial.json").to_str().unwrap(),
            "--beside",
            s.join("policy_final.json").to_str().unwrap(),
            "--dx-cm",
            "3.5",
            "--dy-cm",
            "3.5",
            "--width",
            "96",
            "--height",
            "72",
            "--fps",
            "5",
            "--animate",
            file.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{text}");
        assert!(
            text.contains("initial at dx = +3.5 cm") && text.contains("final at"),
            "{text}"
        );
        file
    };
    let a = run("a.gif");
    let b = run("b.gif");
    assert_eq!(
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        "deterministic bytes"
    );
    let (frames, w, h, delays) = decode(&a);
    assert_eq!(frames, animation_times(&timing(), 5).unwrap().len());
    let layout = GridLayout::new(&a, (96, 72), 2, 1, MAX_CAPTION_LINES).unwrap();
    assert_eq!((w as usize, h as usize), (layout.width, layout.height));
    assert!(delays[..frames - 1].iter().all(|&d| d == 20), "{delays:?}");
    assert_eq!(delays[frames - 1], 200, "the verdict stays 2 s");
    // An existing file is refused without --force.
    let (code, text) = pi2grasp(&[
        "render",
        "--policy",
        s.join("policy_final.json").to_str().unwrap(),
        "--animate",
        a.to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(text.contains("--force"), "{text}");
}

#[test]
fn animation_sizes_and_formats_are_refused_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    let p = session().join("policy_final.json");
    let p = p.to_str().unwrap();
    let file = tmp.path().join("big.gif");
    let f = file.to_str().unwrap();
    let start = Instant::now();
    let (code, text) = pi2grasp(&[
        "render",
        "--policy",
        p,
        "--animate",
        f,
        "--width",
        "2000",
        "--height",
        "1500",
        "--fps",
        "60",
    ]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("pixels") && text.contains("--fps"), "{text}");
    assert!(
        start.elapsed().as_secs_f64() < 5.0,
        "refused before simulating"
    );
    assert!(!file.exists());
    let (code, text) = pi2grasp(&["render", "--policy", p, "--animate", f, "--fps", "0"]);
    assert_eq!(code, 1);
    assert!(text.contains("fps"), "{text}");
    let (code, text) = pi2grasp(&[
        "render",
        "--policy",
        p,
        "--animate",
        tmp.path().join("x.avi").to_str().unwrap(),
    ]);
    assert_eq!(code, 1);
    assert!(text.contains(".gif or .mp4"), "{text}");
    // --fps without --animate is a usage error.
    let (code, _) = pi2grasp(&["render", "--policy", p, "--fps", "5"]);
    assert_eq!(code, 2);
    const { assert!(MAX_ANIMATION_FRAMES >= 60 * 4) };
}

#[test]
fn an_mp4_where_ffmpeg_is_installed() {
    if !pi2grasp::render::animate::ffmpeg_available() {
        eprintln!("skipped: ffmpeg is not installed (apt-get install ffmpeg)");
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let p = session().join("policy_final.json");
    let file = tmp.path().join("a.mp4");
    let args = |f: &Path| {
        pi2grasp(&[
            "render",
            "--policy",
            p.to_str().unwrap(),
            "--width",
            "96",
            "--height",
            "72",
            "--fps",
            "5",
            "--animate",
            f.to_str().unwrap(),
        ])
    };
    let (code, text) = args(&file);
    assert_eq!(code, 0, "{text}");
    let bytes = std::fs::read(&file).unwrap();
    assert_eq!(&bytes[4..8], b"ftyp", "an MP4 file");
    let again = tmp.path().join("b.mp4");
    assert_eq!(args(&again).0, 0);
    assert_eq!(bytes, std::fs::read(&again).unwrap(), "deterministic bytes");
}

/// The README's animation (results/render/cylinder_initial_vs_learned.gif, made by the command in the
/// README): a frame per 1/10 s of the roll-out, two 320 × 240 tiles, under 2 MB.
#[test]
fn the_committed_animation_has_its_frames_and_size() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("results/render/cylinder_initial_vs_learned.gif");
    let bytes = std::fs::metadata(&path).unwrap().len();
    assert!(bytes < 2 << 20, "{bytes} bytes");
    let (frames, w, h, delays) = decode(&path);
    assert_eq!(frames, animation_times(&timing(), 10).unwrap().len());
    let layout = GridLayout::new(&path, (320, 240), 2, 1, MAX_CAPTION_LINES).unwrap();
    assert_eq!((w as usize, h as usize), (layout.width, layout.height));
    assert_eq!(delays[0], 10);
}
