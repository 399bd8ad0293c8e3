//! The grasp planner (`pi2grasp::planner`): object scenes, the objects standing on the table, the cylinder's
//! top grasp (the power grasp at the centre that GraspIt! gave Stulp et al. 2011, Sec. V-A), execution of
//! every planned grasp of the three objects with the learning task's initial policy, the robustness check
//! (knife-edge grasps rejected), files, speed, `eval` in the policy's own scene, and bad input.

use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

use crate::common::pi2grasp;
use nalgebra::Vector3;
use pi2grasp::grasp::policy::Timing;
use pi2grasp::grasp::{
    closed_grasp_reference, GraspDefinition, GraspPolicy, GraspTask, ObjectOffset, RotatedGaussian,
};
use pi2grasp::planner::contacts::HandLink;
use pi2grasp::planner::search::palm_rotation;
use pi2grasp::planner::search::DEFAULT_MIN_ROBUSTNESS;
use pi2grasp::planner::{
    load_grasps, plan_grasps, plan_object, robustness_fraction, robustness_trials, save_grasps,
    select_rank, PlanError, PlannedGrasp, PlannerConfig,
};
use pi2grasp::robot::{ArmController, ArmGains};
use pi2grasp::scene::objects::{load_object_file, load_object_scene, ObjectError};
use pi2grasp::scene::sim::{run_plan, JointPlan};
use pi2grasp::scene::{models_dir, Scene};

/// Planning one object must take less than this (wall time) on the 2-core test machine (release build),
/// with the other tests running beside it: a guard against runaway planning, not a benchmark. Measured on
/// a shared machine: t-shape 15 s and h-shape 26 s alone; the cylinder 304 s inside the full suite at a load
/// average of about 10 on 2 cores. The robustness check costs 8 roll-outs of 3 s simulated time per grasp
/// that reaches it.
const PLAN_TIME_LIMIT_S: f64 = 480.0;

fn plan_timed(name: &str) -> (Vec<PlannedGrasp>, f64) {
    let t0 = Instant::now();
    let object = load_object_scene(name).unwrap();
    let planned = plan_grasps(&object, &PlannerConfig::default()).unwrap();
    (planned, t0.elapsed().as_secs_f64())
}

/// Each object is planned once per test process (default settings: top 5, validated).
fn planned(name: &str) -> &'static (Vec<PlannedGrasp>, f64) {
    static CYLINDER: OnceLock<(Vec<PlannedGrasp>, f64)> = OnceLock::new();
    static H: OnceLock<(Vec<PlannedGrasp>, f64)> = OnceLock::new();
    static T: OnceLock<(Vec<PlannedGrasp>, f64)> = OnceLock::new();
    let cell = match name {
        "cylinder" => &CYLINDER,
        "h-shape" => &H,
        "t-shape" => &T,
        _ => panic!("no cache for {name}"),
    };
    cell.get_or_init(|| plan_timed(name))
}

#[test]
fn planner_object_scenes_rest_on_the_table() {
    // Lowest points at the support plane z = 0.70: cylinder half-height 8 cm, the H's bounding box (25 cm
    // tall) 12.5 cm, the T's (20 cm tall) 10 cm.
    for (name, z) in [("cylinder", 0.78), ("h-shape", 0.825), ("t-shape", 0.80)] {
        let o = load_object_scene(name).unwrap();
        let p = o.scene.object_nominal.translation.vector;
        assert!(
            (p - Vector3::new(0.70, 0.0, z)).norm() < 1e-9,
            "{name}: {p:?}"
        );
        // The keyframes carry the same nominal pose: the object starts at rest on the table.
        let mut d = o.scene.new_data().unwrap();
        d.kinematics().unwrap();
        let at = o.scene.object_pose(&d).translation.vector;
        assert!(
            (at - p).norm() < 1e-9,
            "{name}: home keyframe puts it at {at:?}"
        );
    }
}

/// The object's tilt from upright (rad) and its displacement from `start` (m).
fn tilt_and_shift(
    scene: &Scene,
    data: &pi2grasp::mujoco::Data,
    start: &Vector3<f64>,
) -> (f64, f64) {
    let pose = scene.object_pose(data);
    let up = pose.rotation * Vector3::z();
    (
        up.z.clamp(-1.0, 1.0).acos(),
        (pose.translation.vector - start).norm(),
    )
}

/// Each shipped object, placed at its nominal pose with the arm held at its home posture, settles and stays
/// upright; pushed off at 0.3 m/s along the usual approach (world +x) and across it (+y), it slides and
/// stops upright (its base is deep enough: the MJCF comments give the rule), as a hand's push would move it.
#[test]
fn planner_objects_stand_and_stay_upright() {
    for name in ["cylinder", "h-shape", "t-shape"] {
        for push in [[0.0, 0.0], [0.3, 0.0], [0.0, 0.3]] {
            let o = load_object_scene(name).unwrap();
            let scene = &o.scene;
            let mut data = scene.new_data().unwrap();
            scene.place_object(&mut data, 0.0, 0.0, 0.0);
            let dof = scene.object_joint.dof_adr;
            data.qvel_mut()[dof] = push[0];
            data.qvel_mut()[dof + 1] = push[1];
            data.forward().unwrap();
            let start = scene.object_pose(&data).translation.vector;
            let plan = JointPlan {
                dt: 0.01,
                arm: vec![scene.wam.q(&data)],
                hand: vec![[0.0; 4]],
            };
            let arm = ArmController::new(ArmGains::default());
            let mut worst_tilt: f64 = 0.0;
            run_plan(scene, &arm, &mut data, &plan, 3.0, |d| {
                worst_tilt = worst_tilt.max(tilt_and_shift(scene, d, &start).0);
            })
            .unwrap();
            let (tilt, shift) = tilt_and_shift(scene, &data, &start);
            let pose = scene.object_pose(&data);
            let v: f64 = data.qvel()[dof..dof + 6]
                .iter()
                .map(|x| x * x)
                .sum::<f64>()
                .sqrt();
            eprintln!(
                "{name} pushed {push:?}: tilt {:.2} deg (worst {:.2}), moved {:.1} mm, z {:.4}, speed {v:.2e}",
                tilt.to_degrees(),
                worst_tilt.to_degrees(),
                shift * 1000.0,
                pose.translation.z
            );
            assert!(
                worst_tilt.to_degrees() < 5.0,
                "{name} {push:?}: tilted {:.1} deg",
                worst_tilt.to_degrees()
            );
            assert!(
                tilt.to_degrees() < 0.5,
                "{name} {push:?}: ends tilted {:.2} deg",
                tilt.to_degrees()
            );
            assert!(
                (pose.translation.z - scene.object_nominal.translation.z).abs() < 0.002,
                "{name} {push:?}: rests at z {}",
                pose.translation.z
            );
            assert!(v < 0.01, "{name} {push:?}: still moving at {v} after 3 s");
            if push == [0.0, 0.0] {
                assert!(shift < 0.002, "{name}: drifted {shift} m at rest");
            } else {
                assert!(shift > 0.005, "{name} {push:?}: did not slide ({shift} m)");
            }
        }
    }
}

#[test]
fn planner_palm_rotation_at_roll_zero_is_the_hand_made_power_grasp() {
    // Azimuth 0, elevation 0, roll 0: approach along world +x, palm x down, F3 on +y.
    let hand_made = GraspDefinition::cylinder_power_grasp()
        .palm_in_object
        .to_isometry()
        .rotation;
    let r = palm_rotation(0.0, 0.0, 0.0);
    assert!(r.angle_to(&hand_made) < 1e-9);
    // From above (elevation 90): approach straight down, palm x towards the robot (world -x).
    let top = palm_rotation(0.0, 90.0, 0.0);
    assert!((top * Vector3::z() + Vector3::z()).norm() < 1e-9);
    assert!((top * Vector3::x() + Vector3::x()).norm() < 1e-9);
    // Roll turns the palm about the approach axis.
    let rolled = palm_rotation(30.0, 45.0, 90.0);
    let base = palm_rotation(30.0, 45.0, 0.0);
    assert!((rolled * Vector3::z() - base * Vector3::z()).norm() < 1e-9);
    assert!(((rolled * Vector3::x()).dot(&(base * Vector3::y())) - 1.0).abs() < 1e-9);
}

#[test]
fn planner_cylinder_top_grasp_is_the_power_grasp_at_the_centre() {
    let (grasps, seconds) = planned("cylinder");
    eprintln!("cylinder planned in {seconds:.1} s");
    let top = &grasps[0];
    let d = &top.definition;
    assert_eq!(d.rank, 1);
    let palm = d.palm_in_object.to_isometry();
    let approach = palm.rotation * Vector3::z();
    let p = palm.translation.vector;
    // Horizontal approach, at mid-height, palm facing the axis (the object frame is the cylinder's centre,
    // its axis the z axis).
    assert!(approach.z.abs() < 0.05, "approach {approach:?}");
    assert!(p.z.abs() < 0.005, "palm height {} m from the centre", p.z);
    let towards_axis = Vector3::new(-p.x, -p.y, 0.0).normalize();
    assert!(
        towards_axis.dot(&approach) > 0.999,
        "palm does not face the axis"
    );
    let radial = (p.x * p.x + p.y * p.y).sqrt();
    assert!(
        (0.035..0.042).contains(&radial),
        "palm {radial} m from the axis"
    );
    // Palm and all three fingers touch.
    let links = top.touching_links();
    for l in [
        HandLink::Palm,
        HandLink::Finger(1),
        HandLink::Finger(2),
        HandLink::Finger(3),
    ] {
        assert!(links.contains(&l), "{l:?} does not touch: {links:?}");
    }
    assert!(d.contacts >= 4);
    assert!(d.epsilon > 0.1, "epsilon {}", d.epsilon);
    assert!(d.volume > 0.0);
    // F1/F2 side by side opposite F3 (spread 0), as the hand-made grasp.
    assert!(d.grasp[0].abs() < 1e-9);
    // Ranked: qualities do not increase down the list (to the ranking's resolution).
    for w in grasps.windows(2) {
        assert!(w[1].definition.epsilon <= w[0].definition.epsilon + 1e-3);
    }
}

/// Every planned grasp, executed from its definition alone (after a JSON round trip) with the learning
/// task's initial policy and the object exactly at its nominal pose, succeeds by the 3 mm criterion.
#[test]
#[ignore = "slow: plans three objects and runs 15 roll-outs (~1.5 min on 2 cores); full suite: scripts/test.sh"]
fn planner_every_planned_grasp_succeeds_at_the_nominal_pose() {
    let tmp = tempfile::tempdir().unwrap();
    for name in ["cylinder", "h-shape", "t-shape"] {
        let (grasps, seconds) = planned(name);
        assert!(
            *seconds < PLAN_TIME_LIMIT_S,
            "{name} took {seconds:.1} s to plan"
        );
        assert_eq!(grasps.len(), 5, "{name}: fewer than 5 grasps");
        let file = tmp.path().join(format!("{name}.json"));
        let defs: Vec<_> = grasps.iter().map(|g| g.definition.clone()).collect();
        save_grasps(&file, &defs).unwrap();
        let loaded = load_grasps(&file).unwrap();
        assert_eq!(loaded, defs);
        let scene = load_object_scene(name).unwrap().scene;
        for g in &loaded {
            let policy = GraspPolicy::initial(g, &scene.object_nominal, Timing::default()).unwrap();
            let offset = ObjectOffset {
                dx: 0.0,
                dy: 0.0,
                yaw: 0.0,
            };
            let task = GraspTask::with_eval_offsets(
                scene.clone(),
                policy.clone(),
                Box::new(RotatedGaussian::new(0.0, 0.0, 0.0).unwrap()),
                vec![offset],
            )
            .unwrap();
            let out = task.run(policy.dmp.theta(), &offset);
            eprintln!(
                "{name} #{}: eps {:.4} vol {:.4} contacts {} error {:.2} mm lift {} ({seconds:.1} s)",
                g.rank, g.epsilon, g.volume, g.contacts, out.relative_error_mm, out.lift
            );
            assert!(
                out.success,
                "{name} grasp {} fails at the nominal pose: {out:?}",
                g.rank
            );
        }
    }
}

#[test]
#[ignore = "slow: plans the H-shape (~45 s), once with planner_every_planned_grasp_succeeds_at_the_nominal_pose; full suite: scripts/test.sh"]
fn planner_grasps_are_chosen_by_rank() {
    let (grasps, _) = planned("h-shape");
    let defs: Vec<_> = grasps.iter().map(|g| g.definition.clone()).collect();
    for (i, d) in defs.iter().enumerate() {
        assert_eq!(d.rank, i + 1);
        assert_eq!(d.object, "h-shape");
        assert_eq!(select_rank(&defs, i + 1).unwrap(), d);
    }
    assert!(matches!(
        select_rank(&defs, 0),
        Err(PlanError::NoSuchRank { rank: 0, .. })
    ));
    assert!(matches!(
        select_rank(&defs, 6),
        Err(PlanError::NoSuchRank { rank: 6, .. })
    ));
}

#[test]
fn planner_loads_an_object_file_from_anywhere() {
    // A 6 x 6 x 16 cm box written to a temporary folder (outside models/): the scene is built in memory.
    // (A 5 x 5 x 12 cm box of 0.2 kg has no grasp that passes the stability check: at some robustness
    // offset or in the lift it turns more than 10° in the hand.)
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("small_box.xml");
    std::fs::write(
        &path,
        r#"<mujoco>
  <geom name="object_geom" type="box" size="0.03 0.03 0.08" mass="0.3" condim="3" friction="0.4 0.005 0.0001"
        contype="8" conaffinity="16"/>
  <site name="object_centre" pos="0 0 0" size="0.005"/>
</mujoco>"#,
    )
    .unwrap();
    let config = PlannerConfig {
        top: 2,
        ..PlannerConfig::default()
    };
    let (scene, grasps) = plan_object(path.to_str().unwrap(), &config).unwrap();
    assert!((scene.object_nominal.translation.z - 0.78).abs() < 1e-9);
    assert_eq!(grasps.len(), 2);
    assert_eq!(grasps[0].object, "small_box");
    assert!(grasps[0].epsilon > 0.0);
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_owned()
}

#[test]
fn planner_bad_input_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let config = PlannerConfig::default();
    // Unknown name.
    let e = plan_object("no-such-object", &config).err().unwrap();
    assert!(
        matches!(e, PlanError::Object(ObjectError::UnknownObject { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("no-such-object"));
    // A file that does not load.
    let broken = write(
        tmp.path(),
        "broken.xml",
        "<mujoco><geom type=\"box\" size=\"0.1\"",
    );
    let e = plan_object(&broken, &config).err().unwrap();
    assert!(
        matches!(e, PlanError::Object(ObjectError::ObjectLoad { .. })),
        "{e}"
    );
    assert!(e.to_string().contains("broken.xml"), "{e}");
    // No object_centre site.
    let no_site = write(
        tmp.path(),
        "no_site.xml",
        r#"<mujoco><geom type="box" size="0.02 0.02 0.05" contype="8" conaffinity="16"/></mujoco>"#,
    );
    let e = load_object_file(Path::new(&no_site)).err().unwrap();
    assert!(matches!(e, ObjectError::InvalidObject { .. }), "{e}");
    assert!(e.to_string().contains("object_centre"), "{e}");
    // Top 0.
    let e = plan_object(
        "cylinder",
        &PlannerConfig {
            top: 0,
            ..PlannerConfig::default()
        },
    )
    .err()
    .unwrap();
    assert!(matches!(e, PlanError::InvalidConfig(_)), "{e}");
    // A grasp file that is not one.
    let junk = write(tmp.path(), "junk.json", "{\"hello\": 1}");
    let e = load_grasps(Path::new(&junk)).unwrap_err();
    assert!(matches!(e, PlanError::BadGraspFile { .. }), "{e}");
}

/// An object too big to grasp is refused before any search (it was found only by searching every candidate
/// before the loader sized objects by the hand's span, issue 37).
#[test]
fn planner_an_object_too_big_to_grasp_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    // A 1 m cube: nothing to wrap the fingers around.
    let cube = write(
        tmp.path(),
        "cube.xml",
        r#"<mujoco><geom type="box" size="0.5 0.5 0.5" mass="5" contype="8" conaffinity="16"/>
           <site name="object_centre" pos="0 0 0"/></mujoco>"#,
    );
    let t0 = std::time::Instant::now();
    let e = plan_object(&cube, &PlannerConfig::default()).err().unwrap();
    assert!(
        e.to_string().contains("cube") && e.to_string().contains("BarrettHand spans"),
        "{e}"
    );
    assert!(
        t0.elapsed().as_secs() < 5,
        "refused after {:?}",
        t0.elapsed()
    );
}

#[test]
fn planner_cli_writes_files_and_names_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("cyl");
    let out_s = out.to_str().unwrap();
    let (code, text) = pi2grasp(&["plan", "--object", "cylinder", "--top", "2", "--out", out_s]);
    assert_eq!(code, 0, "{text}");
    let csv = std::fs::read_to_string(out.join("grasps.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "rank", "epsilon", "volume", "contacts", "px", "py", "pz", "qw", "qx", "qy", "qz", "spread",
    ] {
        assert!(header.split(',').any(|c| c == col), "no column {col}");
    }
    assert_eq!(csv.lines().count(), 3);
    let grasps = load_grasps(&out.join("grasps.json")).unwrap();
    assert_eq!(grasps.len(), 2);
    assert_eq!(
        load_grasps(&out.join("grasp_1.json")).unwrap()[0],
        grasps[0]
    );
    let png = std::fs::read(out.join("grasps.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // Each grasp rendered from two sides (400 px wide each, 6 px apart, 10 px margins), one row a grasp.
    let decoder = png::Decoder::new(std::fs::File::open(out.join("grasps_3d.png")).unwrap());
    let info = decoder.read_info().unwrap().info().clone();
    assert_eq!(info.width, 2 * 10 + 2 * 400 + 6);
    assert!(info.height > 2 * 300, "{}", info.height);

    let (code, text) = pi2grasp(&["plan", "--object", "no-such-object", "--out", out_s]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("no-such-object"), "{text}");
    let (code, text) = pi2grasp(&["plan", "--object", "cylinder", "--top", "0", "--out", out_s]);
    assert_eq!(code, 1, "{text}");
    assert!(text.contains("top"), "{text}");
    let (code, text) = pi2grasp(&["plan", "--top", "3"]);
    assert_eq!(code, 2, "{text}");
    assert!(text.contains("--object"), "{text}");
    let (code, text) = pi2grasp(&["plan", "--object", "cylinder", "--top", "-1"]);
    assert_eq!(code, 2, "{text}");
}

/// The first H-shape of this project (3 x 3 cm bars, replaced because its grasps were knife-edge: issue 13),
/// kept here as the robustness check's test object.
const THIN_H: &str = r#"<mujoco>
  <geom name="object_geom" type="box" size="0.015 0.015 0.08" pos="0 -0.06 0" mass="0.117" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"/>
  <geom name="object_post2" type="box" size="0.015 0.015 0.08" pos="0 0.06 0" mass="0.117" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"/>
  <geom name="object_bar" type="box" size="0.015 0.045 0.015" pos="0 0 0" mass="0.066" condim="3"
        friction="0.4 0.005 0.0001" solref="0.01 1" solimp="0.95 0.99 0.001" contype="8" conaffinity="16"/>
  <site name="object_centre" pos="0 0 0" size="0.005"/>
</mujoco>"#;

/// The robustness check on the cylinder's hand-made power grasp: 8 roll-outs (±0.5, ±1 cm along the
/// approach, then across it, in that order), the fraction their share of successes; this wide power grasp
/// survives all of them (the cylinder is captured over several cm, see the README's Status).
#[test]
fn planner_robustness_fraction_counts_the_offsets_a_grasp_survives() {
    let scene = Scene::load(models_dir().join("scene_cylinder.xml")).unwrap();
    let mut grasp = GraspDefinition::cylinder_power_grasp();
    // The 3 mm reference measured as `learn` and the planner measure it (closing at the planned pose).
    let (reference, _) =
        closed_grasp_reference(&scene, &grasp, Timing::default().duration / 2.0).unwrap();
    grasp.object_in_palm = [reference.x, reference.y, reference.z];
    let offsets = PlannerConfig::default().robustness_offsets;
    assert_eq!(offsets, vec![-0.01, -0.005, 0.005, 0.01]);
    let trials = robustness_trials(&scene, &grasp, Timing::default(), &offsets).unwrap();
    assert_eq!(trials.len(), 8);
    for (i, t) in trials.iter().enumerate() {
        let (along, across) = if i < 4 {
            (offsets[i], 0.0)
        } else {
            (0.0, offsets[i - 4])
        };
        assert_eq!((t.along, t.across), (along, across));
        eprintln!(
            "cylinder offset ({along:+.3}, {across:+.3}): {} {:.2} mm",
            t.success, t.relative_error_mm
        );
    }
    let successes = trials.iter().filter(|t| t.success).count();
    assert_eq!(robustness_fraction(&trials), Some(successes as f64 / 8.0));
    assert_eq!(successes, 8, "{trials:?}");
    assert_eq!(robustness_fraction(&[]), None);
}

/// A knife-edge grasp is rejected: on the thin H, the planner's best grasps by ε (planned with the check
/// reporting only) fail at most of the small offsets; with the default check every returned grasp survives
/// at least the default fraction, the knife-edge poses are gone, and each returned grasp's fraction is
/// reproduced by running the check on its definition alone.
#[test]
#[ignore = "slow: plans the thin H twice (~1 min); full suite: scripts/test.sh"]
fn planner_rejects_knife_edge_grasps() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("thin_h.xml");
    std::fs::write(&path, THIN_H).unwrap();
    let object = load_object_file(&path).unwrap();
    let report_only = PlannerConfig {
        top: 2,
        min_robustness: 0.0,
        ..PlannerConfig::default()
    };
    let all = plan_grasps(&object, &report_only).unwrap();
    for g in &all {
        eprintln!(
            "thin H, unchecked #{}: eps {:.4} robustness {:?}",
            g.definition.rank, g.definition.epsilon, g.definition.robustness
        );
    }
    let knife: Vec<_> = all
        .iter()
        .filter(|g| g.definition.robustness.unwrap() < DEFAULT_MIN_ROBUSTNESS)
        .collect();
    assert!(
        !knife.is_empty(),
        "no knife-edge grasp among the thin H's best by epsilon"
    );
    let checked = plan_grasps(
        &object,
        &PlannerConfig {
            top: 2,
            ..PlannerConfig::default()
        },
    )
    .unwrap();
    for g in &checked {
        let r = g.definition.robustness.unwrap();
        eprintln!(
            "thin H, checked #{}: eps {:.4} robustness {r}",
            g.definition.rank, g.definition.epsilon
        );
        assert!(
            r >= DEFAULT_MIN_ROBUSTNESS,
            "grasp {} kept with robustness {r}",
            g.definition.rank
        );
        assert_eq!(robustness_fraction(&g.robustness_trials), Some(r));
        for k in &knife {
            assert_ne!(
                g.definition.palm_in_object, k.definition.palm_in_object,
                "knife-edge grasp kept"
            );
        }
        let again = robustness_trials(
            &object.scene,
            &g.definition,
            Timing::default(),
            &PlannerConfig::default().robustness_offsets,
        )
        .unwrap();
        assert_eq!(robustness_fraction(&again), Some(r));
    }
    // Bad settings are errors.
    for bad in [
        PlannerConfig {
            min_robustness: 1.5,
            ..PlannerConfig::default()
        },
        PlannerConfig {
            min_robustness: f64::NAN,
            ..PlannerConfig::default()
        },
        PlannerConfig {
            robustness_offsets: vec![0.5],
            ..PlannerConfig::default()
        },
        PlannerConfig {
            robustness_offsets: vec![],
            ..PlannerConfig::default()
        },
    ] {
        assert!(
            matches!(bad.check(), Err(PlanError::InvalidConfig(_))),
            "{bad:?}"
        );
    }
}

/// `eval` runs a policy in the scene of its own object: an H grasp's initial policy succeeds at the nominal
/// pose (the planner validated it there); in the cylinder scene, which `eval` loaded for every policy before,
/// it could not. A `--model` that does not hold the policy's object is refused, one that does is used.
#[test]
#[ignore = "slow: plans the H-shape (~45 s), once with planner_every_planned_grasp_succeeds_at_the_nominal_pose; full suite: scripts/test.sh"]
fn planner_eval_uses_the_policys_object() {
    let tmp = tempfile::tempdir().unwrap();
    let (grasps, _) = planned("h-shape");
    let h = load_object_scene("h-shape").unwrap().scene;
    let policy =
        GraspPolicy::initial(&grasps[0].definition, &h.object_nominal, Timing::default()).unwrap();
    let file = tmp.path().join("policy_h.json");
    std::fs::write(&file, policy.to_json().unwrap()).unwrap();
    let f = file.to_str().unwrap();
    let out = tmp.path().join("eval");
    let o = out.to_str().unwrap();
    let nominal = [
        "--sigma-major-cm",
        "0",
        "--sigma-minor-cm",
        "0",
        "--trials",
        "2",
        "--out",
        o,
        // Each eval below replaces the last one's eval.csv.
        "--force",
    ];
    let (code, text) = pi2grasp(&[&["eval", "--policy", f][..], &nominal[..]].concat());
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("success rate 1.000 (3 mm criterion)"),
        "{text}"
    );
    let csv = std::fs::read_to_string(out.join("eval.csv")).unwrap();
    // Both trials at the nominal place (0.70, 0), both successes.
    for line in csv.lines().skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[1].parse::<f64>().unwrap(), 0.70, "{csv}");
        assert_eq!(f[2].parse::<f64>().unwrap(), 0.0, "{csv}");
        assert_eq!(f[3], "true", "{csv}");
    }
    // The cylinder scene does not hold the H.
    let cylinder_scene = models_dir().join("scene_cylinder.xml");
    let c = cylinder_scene.to_str().unwrap();
    let (code, text) =
        pi2grasp(&[&["eval", "--policy", f, "--model", c][..], &nominal[..]].concat());
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("does not hold the policy's object 'h-shape'"),
        "{text}"
    );
    // The library call says the same, and accepts the scene that does hold the object.
    let e = grasps[0]
        .definition
        .scene(Some(&cylinder_scene))
        .err()
        .unwrap();
    assert!(matches!(e, ObjectError::WrongScene { .. }), "{e}");
    let hand_made = GraspDefinition::cylinder_power_grasp();
    let s = hand_made.scene(Some(&cylinder_scene)).unwrap();
    assert!((s.object_nominal.translation.vector - Vector3::new(0.70, 0.0, 0.78)).norm() < 1e-9);
    // The cylinder's hand-made policy with the cylinder scene given explicitly runs.
    let cyl = GraspPolicy::initial(&hand_made, &s.object_nominal, Timing::default()).unwrap();
    let cfile = tmp.path().join("policy_c.json");
    std::fs::write(&cfile, cyl.to_json().unwrap()).unwrap();
    let (code, text) = pi2grasp(
        &[
            &["eval", "--policy", cfile.to_str().unwrap(), "--model", c][..],
            &nominal[..],
        ]
        .concat(),
    );
    assert_eq!(code, 0, "{text}");
    // A policy of an object the shipped ones do not include cannot be given a scene by name.
    let mut unknown = grasps[0].definition.clone();
    unknown.object = "no-such-object".into();
    let e = unknown.scene(None).err().unwrap();
    assert!(matches!(e, ObjectError::NotCarried { .. }), "{e}");
}

/// Fig. 7's rank correlations: Spearman's ρ of each quality with initial and final success over the grasps,
/// with the exact permutation p (5 grasps: 120 orderings).
#[test]
fn planner_fig7_correlates_qualities_with_success() {
    use pi2grasp::experiments::fig7::{correlations, GraspRow};
    let row = |rank: usize, volume: f64, epsilon: f64, robustness: f64, i: f64, f: f64| GraspRow {
        object: "h-shape".into(),
        grasp: format!("H{rank}"),
        rank,
        volume,
        epsilon,
        robustness,
        initial_success: i,
        final_success: f,
        fresh_initial_success: i,
        fresh_final_success: f,
    };
    // Volume orders initial success exactly (ρ = 1, p = 2/120), ε reverses it (ρ = −1), robustness is tied
    // for three grasps; final success is constant (ρ undefined).
    let rows = vec![
        row(1, 0.10, 0.5, 0.75, 0.30, 0.9),
        row(2, 0.20, 0.4, 0.75, 0.40, 0.9),
        row(3, 0.30, 0.3, 0.75, 0.50, 0.9),
        row(4, 0.40, 0.2, 1.00, 0.60, 0.9),
        row(5, 0.90, 0.1, 0.625, 0.70, 0.9),
    ];
    let c = correlations(&rows);
    assert_eq!(c.len(), 6);
    let get = |q: &str, s: &str| c.iter().find(|r| r.quality == q && r.success == s).unwrap();
    assert!((get("volume", "initial").spearman_rho - 1.0).abs() < 1e-12);
    assert!((get("volume", "initial").p - 2.0 / 120.0).abs() < 1e-12);
    assert!((get("epsilon", "initial").spearman_rho + 1.0).abs() < 1e-12);
    assert_eq!(get("volume", "initial").n, 5);
    assert!(get("volume", "final").spearman_rho.is_nan());
    // Robustness ranks, ties at their mean: (3, 3, 3, 5, 1) against (1, 2, 3, 4, 5): deviations (0, 0, 0, 2,
    // −2) and (−2, −1, 0, 1, 2), so ρ = −2 / √(8 · 10).
    let r = get("robustness", "initial").spearman_rho;
    assert!((r + 2.0 / 80f64.sqrt()).abs() < 1e-12, "{r}");
}
