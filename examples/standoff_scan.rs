//! Why does the planner find no grasp from above? One approach direction of the planner's search
//! (`pi2grasp::planner::search`), swept over standoffs: the hand (spread set, flexions 0) is brought down
//! its approach axis onto the object's centre of mass until it touches, backed off by each standoff, and
//! every finger closes until it touches the object or would enter the table (the planner's side pass).
//! For each standoff, one CSV row on stdout: how low the open and closed hand reach, which fingers touch
//! and where (height above the table), whether the contacts are in force closure (Ferrari–Canny ε), and
//! whether the WAM reaches the grasp pose, the reach's start (the task's default timing: 15 cm back along
//! the approach, 3 cm up) and the top of the 10 cm lift, by IK from the scene's reach posture.
//!
//! ```text
//! cargo run --release --example standoff_scan -- models/objects/banana.xml 75 0 90 0.7854
//! ```
//! Arguments: object, elevation (deg), azimuth (deg), roll (deg), spread (rad).

use nalgebra::{Isometry3, Translation3, Vector3};
use pi2grasp::grasp::policy::Timing;
use pi2grasp::planner::contacts::{HandLink, HandProbe, ProbeConfig, ProbeModel};
use pi2grasp::planner::gws::{grasp_quality, GwsConfig, WrenchFrame};
use pi2grasp::planner::search::palm_rotation;
use pi2grasp::scene::objects::{load_object_scene, TABLE_HEIGHT};
use std::sync::Arc;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [object, el, az, roll, spread] = args.as_slice() else {
        return Err(
            "usage: standoff_scan OBJECT ELEVATION_DEG AZIMUTH_DEG ROLL_DEG SPREAD_RAD".into(),
        );
    };
    let (el, az, roll, spread): (f64, f64, f64, f64) =
        (el.parse()?, az.parse()?, roll.parse()?, spread.parse()?);
    let object = load_object_scene(object)?;
    let geoms: Vec<usize> = object.shape.geoms.iter().map(|g| g.id).collect();
    let model = ProbeModel::new(
        object.compile_model()?,
        &object.scene,
        &geoms,
        ProbeConfig::default(),
    )?;
    let mut probe = HandProbe::new(Arc::new(model))?;
    let frame =
        WrenchFrame::from_surface_points(object.shape.centre, &object.shape.surface_points())?;
    let mut ik = object.scene.palm_ik()?;
    let (nominal, timing) = (object.scene.object_nominal, Timing::default());

    let target = object.shape.centre;
    let rot = nominal.rotation.inverse() * palm_rotation(az, el, roll);
    let a = rot * Vector3::z();
    let radius = object.shape.radius_about(&target) + 0.02;
    let far = Isometry3::from_parts(Translation3::from(target.coords - a * radius), rot);
    let open = [spread, 0.0, 0.0, 0.0];
    let travel = probe
        .approach(&far, &open, 2.0 * radius)?
        .ok_or("the approach misses the object")?;
    let reach = |ik: &mut pi2grasp::robot::Ik, goal: &Isometry3<f64>| match ik
        .solve(goal, &object.scene.reach_posture())
    {
        Ok(_) => "yes".to_string(),
        Err(e) => format!("no ({e})").replace(',', ";"),
    };
    println!("standoff_cm,open_lowest_mm,closed_lowest_mm,flex_f1,flex_f2,flex_f3,touching,lowest_contact_mm,force_closure,epsilon,reach_grasp,reach_start,reach_lift");
    for k in 0..=28 {
        let standoff = 0.005 * k as f64;
        let palm = Translation3::from(a * (travel - standoff)) * far;
        probe.set(&palm, &open)?;
        let open_low = probe.lowest_hand_z() - TABLE_HEIGHT;
        let closed = probe.close_until(&palm, &open, true)?;
        let closed_low = probe.lowest_hand_z() - TABLE_HEIGHT;
        let contacts = probe.touching();
        let mut links: Vec<String> = contacts.iter().map(|c| c.link.label()).collect();
        links.dedup();
        let lowest = contacts
            .iter()
            .filter(|c| c.link != HandLink::Palm)
            .map(|c| (nominal * nalgebra::Point3::from(c.position)).z - TABLE_HEIGHT)
            .fold(f64::INFINITY, f64::min);
        let gws: Result<Vec<_>, _> = contacts.iter().map(|c| c.to_gws()).collect();
        let quality = gws
            .ok()
            .and_then(|c| grasp_quality(&c, &frame, &GwsConfig::default()).ok());
        let goal = nominal * palm;
        let y = goal.rotation * Vector3::y();
        let start =
            Translation3::from(timing.start_offset(&(goal.rotation * Vector3::z()), &y)) * goal;
        let lift = Translation3::new(0.0, 0.0, timing.lift_height) * goal;
        println!(
            "{:.1},{:.1},{:.1},{:.2},{:.2},{:.2},{},{:.1},{},{:.4},{},{},{}",
            standoff * 100.0,
            open_low * 1e3,
            closed_low * 1e3,
            closed[1],
            closed[2],
            closed[3],
            links.join(" "),
            lowest * 1e3,
            quality.is_some_and(|q| q.force_closure),
            quality.map_or(0.0, |q| q.epsilon),
            reach(&mut ik, &goal),
            reach(&mut ik, &start),
            reach(&mut ik, &lift),
        );
    }
    Ok(())
}
