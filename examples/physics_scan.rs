//! Physics-settings scan for the performance work (issue 17): how much faster a roll-out gets, and how many
//! verdicts change, when one of MuJoCo's settings of `models/scene_cylinder.xml` is changed.
//!
//! Each variant is applied to the compiled model (`mjOption` fields, or `condim3`: every condim-4 geom set
//! to 3) and then runs the verdict check of `tests/verdicts.rs`: the paper-default initial policy and the
//! committed learned policy (`tests/baselines/verdicts_policy_*.json`) on the same 200 positions, compared
//! with `tests/baselines/verdicts.csv`. A variant passes as the check does: ≥ 99 % of each policy's success
//! and lift decisions unchanged, and its success and lift counts within one position. The unchanged model
//! (`base`, two rows) runs first and last, and every wall time is given relative to the mean of those two.
//!
//! ```text
//! cargo run --release --example physics_scan -- [--out FILE] VARIANT...
//! VARIANT: base | key=value[,key=value...] with key one of dt, tol, iter, solver (0 PGS, 1 CG, 2 Newton),
//!          cone (0 pyramidal, 1 elliptic), impratio, mpr_tol, mpr_iter, jacobian (0 dense, 1 sparse),
//!          condim3 (no value)
//! ```
//!
//! Run it alone on the machine (it times roll-outs). The record of the last scan is
//! `results/bench/physics_scan.csv`, discussed in `results/README.md` (Run time).

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{bail, Context, Result};
use pi2grasp::grasp::{GraspOutcome, GraspPolicy, GraspTask, ObjectOffset};
use pi2grasp::grasp::{PositionDistribution, RotatedGaussian};
use pi2grasp::mujoco::Model;
use pi2grasp::scene::Scene;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// The verdict check's positions (tests/verdicts.rs): 200 draws, seed 17, α = 45°, σ 5 × 0.5 cm.
fn positions() -> Result<Vec<ObjectOffset>> {
    let d = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians())?;
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    Ok((0..200).map(|_| d.sample(&mut rng)).collect())
}

/// Applies one variant to a compiled model.
fn apply(model: &mut Model, variant: &str) -> Result<()> {
    let ngeom = model.ngeom();
    let raw = model.ffi_mut();
    for kv in variant.split(',').filter(|s| !s.is_empty() && *s != "base") {
        if kv == "condim3" {
            for g in 0..ngeom {
                // SAFETY: geom_condim holds ngeom entries of the compiled model.
                unsafe {
                    let c = raw.geom_condim.add(g);
                    if *c == 4 {
                        *c = 3;
                    }
                }
            }
            continue;
        }
        let (key, value) = kv
            .split_once('=')
            .with_context(|| format!("variant part {kv:?}: expected key=value"))?;
        let v: f64 = value
            .parse()
            .with_context(|| format!("{key} = {value:?}: not a number"))?;
        let o = &mut raw.opt;
        match key {
            "dt" => o.timestep = v,
            "tol" => o.tolerance = v,
            "iter" => o.iterations = v as i32,
            "solver" => o.solver = v as i32,
            "cone" => o.cone = v as i32,
            "impratio" => o.impratio = v,
            "mpr_tol" => o.mpr_tolerance = v,
            "mpr_iter" => o.mpr_iterations = v as i32,
            "jacobian" => o.jacobian = v as i32,
            _ => bail!("unknown key {key:?}"),
        }
    }
    Ok(())
}

/// One reference row: success and lift.
fn reference(root: &Path) -> Result<Vec<(String, bool, bool)>> {
    let text = std::fs::read_to_string(root.join("tests/baselines/verdicts.csv"))?;
    Ok(text
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.splitn(8, ',').collect();
            (f[0].to_string(), f[4] == "true", f[6] == "true")
        })
        .collect())
}

/// Rolls out both policies on the positions with the variant's model; returns the outcomes and the wall
/// time.
fn run(root: &Path, variant: &str, pos: &[ObjectOffset]) -> Result<(Vec<GraspOutcome>, f64)> {
    let mut outs = Vec::new();
    let t0 = Instant::now();
    for file in [
        "verdicts_policy_initial.json",
        "verdicts_policy_learned.json",
    ] {
        let mut model = Model::from_xml_file(root.join("models/scene_cylinder.xml"))?;
        apply(&mut model, variant)?;
        let scene = Scene::from_model(model)?;
        let text = std::fs::read_to_string(root.join("tests/baselines").join(file))?;
        let policy = GraspPolicy::from_json(&text).map_err(anyhow::Error::msg)?;
        let d = RotatedGaussian::new(0.05, 0.005, 45f64.to_radians())?;
        let task = GraspTask::with_eval_offsets(scene, policy, Box::new(d), vec![])?;
        let theta = task.policy().params();
        outs.extend(
            pos.par_iter()
                .map(|p| task.run(&theta, p))
                .collect::<Vec<_>>(),
        );
    }
    Ok((outs, t0.elapsed().as_secs_f64()))
}

fn main() -> Result<()> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let out = match args.iter().position(|a| a == "--out") {
        Some(i) if i + 1 < args.len() => {
            let p = PathBuf::from(args.remove(i + 1));
            args.remove(i);
            Some(p)
        }
        Some(_) => bail!("--out needs a file"),
        None => None,
    };
    if args.is_empty() {
        bail!("no variants (see the module documentation)");
    }
    // Every variant must parse before anything runs.
    for v in &args {
        let mut m = Model::from_xml_file(root.join("models/scene_cylinder.xml"))?;
        apply(&mut m, v)?;
    }
    let refs = reference(&root)?;
    let pos = positions()?;
    let mut rows = Vec::new();
    let order = std::iter::once("base")
        .chain(args.iter().map(String::as_str))
        .chain(std::iter::once("base"));
    for v in order {
        let (outs, wall) = run(&root, v, &pos)?;
        rows.push((v.to_string(), outs, wall));
    }
    let (base_first, base_last) = (rows[0].2, rows[rows.len() - 1].2);
    let base = 0.5 * (base_first + base_last);
    let mut csv = String::from(
        "variant,wall_s,time_vs_base,initial_success,initial_same_success,initial_same_lift,\
         learned_success,learned_same_success,learned_same_lift,faulted,passes\n",
    );
    eprintln!("base: {base_first:.2} s first, {base_last:.2} s last");
    for (v, outs, wall) in &rows {
        let mut line = format!("\"{v}\",{wall:.3},{:.4}", wall / base);
        let mut passes = true;
        for (pi, name) in ["initial", "learned"].iter().enumerate() {
            let r = &refs[pi * 200..(pi + 1) * 200];
            let o = &outs[pi * 200..(pi + 1) * 200];
            assert!(r.iter().all(|x| x.0 == *name), "reference rows of {name}");
            let same_s = r.iter().zip(o).filter(|(r, o)| r.1 == o.success).count();
            let same_l = r.iter().zip(o).filter(|(r, o)| r.2 == o.lift).count();
            let count = |f: &dyn Fn(usize) -> bool| (0..200).filter(|&i| f(i)).count() as i64;
            let (s_ref, s_got) = (count(&|i| r[i].1), count(&|i| o[i].success));
            let (l_ref, l_got) = (count(&|i| r[i].2), count(&|i| o[i].lift));
            passes &= same_s >= 198 && same_l >= 198;
            passes &= (s_got - s_ref).abs() <= 1 && (l_got - l_ref).abs() <= 1;
            line += &format!(",{s_got},{same_s},{same_l}");
        }
        let faulted = outs.iter().filter(|o| o.fault.is_some()).count();
        line += &format!(",{faulted},{passes}\n");
        eprint!("{line}");
        csv += &line;
    }
    match out {
        Some(p) => std::fs::write(&p, csv).with_context(|| format!("writing {}", p.display()))?,
        None => print!("{csv}"),
    }
    Ok(())
}
