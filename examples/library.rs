//! pi2grasp from code: plan grasps, learn, evaluate, with `use pi2grasp::prelude::*` (run by CI).
//! `cargo run --release --example library -- OUT` writes a session into OUT/session.
use pi2grasp::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::path::PathBuf::from(std::env::args().nth(1).ok_or("usage: library OUT")?);
    // Grasps for the paper's cylinder, ranked by ε (without the validation roll-outs: seconds).
    let planner = PlannerConfig {
        validate: false,
        ..PlannerConfig::default()
    };
    let (_, grasps) = plan_object("cylinder", &planner)?;
    println!(
        "planned {} grasps, the best with ε {:.3}",
        grasps.len(),
        grasps[0].epsilon
    );
    // Two PI² updates of four roll-outs from the paper's grasp, on two threads.
    let config = LearnConfig {
        updates: 2,
        rollouts: 4,
        eval_positions: 4,
        ..LearnConfig::default()
    };
    let session = Session::new(config)?.threads(2)?;
    let folder = SessionFolder::create(&out.join("session"), true)?;
    let summary = session.run(&folder, |row| {
        println!("update {}: success {:.2}", row.update, row.success_rate)
    })?;
    // The learned policy at eight positions drawn from the session's uncertainty (seed 1).
    let text = std::fs::read_to_string(summary.dir.join("policy_final.json"))?;
    let policy = GraspPolicy::from_json(&text)?;
    let scene = policy.grasp.scene(None)?;
    let distribution = session.config().position_distribution()?;
    let trials = session.install(|| evaluate(&policy, scene, distribution, 8, 1, || {}))?;
    let picked = trials.iter().filter(|t| t.outcome.lift).count();
    println!("the learned policy picked the object up in {picked} of 8 trials");
    Ok(())
}
