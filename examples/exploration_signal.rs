//! What a session's exploration roll-outs tell PI² (issue 40): for every exploration roll-out a session
//! recorded (`rollouts/update_<u>.csv`), the palm's planned displacement in the table plane at T/2 (the hand
//! starts closing) and at T (the pose the 3 mm criterion reads) relative to the update's mean (the mean of
//! its K parameter vectors), beside the object's offset and the verdict. Set side by side, they show whether
//! success depends on where exploration put the palm (the signal an update can follow) or only on where the
//! object happened to be.
//!
//! ```text
//! cargo run --release --example exploration_signal -- SESSION_DIR... > signal.csv
//! session,update,index,success,object_dx_m,object_dy_m,palm_dx_half_m,palm_dy_half_m,palm_dx_end_m,palm_dy_end_m
//! ```

use std::path::Path;

use anyhow::{anyhow, Context, Result};
use pi2grasp::grasp::GraspPolicy;

/// The palm's (x, y) at T/2 and at T for parameters `theta`.
fn palm_xy(policy: &GraspPolicy, theta: &[f64]) -> Result<[f64; 4]> {
    let traj = policy.trajectory(theta)?;
    let n = traj.ys.nrows();
    Ok([
        traj.ys[(n / 2, 0)],
        traj.ys[(n / 2, 1)],
        traj.ys[(n - 1, 0)],
        traj.ys[(n - 1, 1)],
    ])
}

fn session(dir: &Path) -> Result<()> {
    let name = dir
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let text = std::fs::read_to_string(dir.join("policy_initial.json"))
        .with_context(|| dir.display().to_string())?;
    let policy = GraspPolicy::from_json(&text)?;
    let mut files: Vec<_> = std::fs::read_dir(dir.join("rollouts"))
        .with_context(|| format!("{}: no rollouts/", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    for file in files {
        let mut reader = csv::Reader::from_path(&file)?;
        let headers = reader.headers()?.clone();
        let col = |name: &str| {
            headers
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| anyhow!("{}: no column {name}", file.display()))
        };
        let (kind, theta, success) = (col("kind")?, col("theta")?, col("success")?);
        let (update, index, dx, dy) = (
            col("update")?,
            col("index")?,
            col("object_dx")?,
            col("object_dy")?,
        );
        let mut rows = Vec::new();
        for r in reader.records() {
            let r = r?;
            if &r[kind] != "exploration" {
                continue;
            }
            let th: Vec<f64> = r[theta]
                .split(';')
                .map(str::parse)
                .collect::<std::result::Result<_, _>>()?;
            rows.push((r, th));
        }
        if rows.is_empty() {
            continue;
        }
        let k = rows.len() as f64;
        let mean: Vec<f64> = (0..rows[0].1.len())
            .map(|j| rows.iter().map(|(_, t)| t[j]).sum::<f64>() / k)
            .collect();
        let base = palm_xy(&policy, &mean)?;
        for (r, th) in &rows {
            let p = palm_xy(&policy, th)?;
            println!(
                "{name},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6}",
                &r[update],
                &r[index],
                &r[success],
                &r[dx],
                &r[dy],
                p[0] - base[0],
                p[1] - base[1],
                p[2] - base[2],
                p[3] - base[3]
            );
        }
    }
    Ok(())
}

fn main() -> Result<()> {
    println!(
        "session,update,index,success,object_dx_m,object_dy_m,palm_dx_half_m,palm_dy_half_m,palm_dx_end_m,palm_dy_end_m"
    );
    for dir in std::env::args().skip(1) {
        session(Path::new(&dir))?;
    }
    Ok(())
}
