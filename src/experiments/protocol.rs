//! # The learning protocol of Fig. 3, shared by Fig. 4–6 and the finger swap
//!
//! Stulp et al. 2011, Sec. V-A: one PI² session per orientation α of the uncertainty's major axis and
//! seed, σ 5 × 0.5 cm, K = 20, E = 20, 30 updates (`experiments/fig3.toml`). Fig. 3 learns these sessions;
//! Fig. 4, Fig. 5, the finger swap and Fig. 6 analyse them, reusing a complete session from any of the
//! family's folders. This room holds what they share: the protocol's configuration, its sessions' keys and
//! configurations, and where they are found.
//!
//! ## References
//! - F. Stulp, E. Theodorou, J. Buchli, S. Schaal. *Learning to grasp under uncertainty.* ICRA 2011.
//!   doi:10.1109/ICRA.2011.5979644

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::common::{
    check_alphas_deg, check_counts, check_learn, check_scale, check_sigmas_cm, Ctx,
    ExperimentConfig, Result, Scale,
};
use super::sessions::{Declared, SessionList, SessionResult};
use crate::config::ConfigError;
use crate::grasp::UncertaintySpec;
use crate::session::LearnConfig;

/// `experiments/fig3.toml`: the learning protocol of Sec. V-A, shared by Fig. 4–6 and the finger swap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// Orientations of the major axis, degrees.
    pub alphas_deg: Vec<f64>,
    /// σ along the major axis, cm.
    pub sigma_major_cm: f64,
    /// σ along the minor axis, cm.
    pub sigma_minor_cm: f64,
    /// The paper's scale.
    pub scale: Scale,
    /// New positions on which the initial and learned policies are also evaluated (see the module docs).
    pub fresh_positions: usize,
    /// Session settings that differ from the task's defaults (a partial learn configuration: the keys of
    /// `pi2grasp learn --config`), e.g. the paper-literal preset of `fig3_literal.toml`. α, σ, the scale
    /// and the seed are this experiment's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub learn: Option<LearnConfig>,
}

impl ExperimentConfig for Config {
    fn check(&self) -> std::result::Result<(), ConfigError> {
        check_alphas_deg(&self.alphas_deg, 64)?;
        check_sigmas_cm(&[
            ("sigma_major_cm", self.sigma_major_cm),
            ("sigma_minor_cm", self.sigma_minor_cm),
        ])?;
        check_counts(&[("fresh_positions", self.fresh_positions)], 1..=100_000)?;
        check_learn(&self.learn)?;
        check_scale(&self.scale)
    }
}

impl Config {
    /// Checks that `alpha_deg` is one of this protocol's α (for the experiments that reuse its sessions).
    pub fn check_alpha(&self, alpha_deg: f64) -> std::result::Result<(), ConfigError> {
        crate::config::require(
            "alpha_deg",
            alpha_deg,
            self.alphas_deg.contains(&alpha_deg),
            &format!("one of fig3.toml's alphas_deg {:?}", self.alphas_deg),
        )
    }

    /// The (α, seed) pairs of the sessions, α-major (only α = `only_alpha`, if given).
    pub fn alpha_seeds(&self, seeds: &[u64], only_alpha: Option<f64>) -> Vec<(f64, u64)> {
        self.alphas_deg
            .iter()
            .filter(|a| only_alpha.is_none_or(|o| o == **a))
            .flat_map(|&a| seeds.iter().map(move |&s| (a, s)))
            .collect()
    }

    /// The session configuration for `alpha_deg` and `seed` (everything else the task's defaults, or the
    /// `[learn]` table's).
    pub fn learn_config(&self, alpha_deg: f64, seed: u64) -> LearnConfig {
        let base = self.learn.clone().unwrap_or_default();
        LearnConfig {
            uncertainty: UncertaintySpec::gaussian(
                alpha_deg,
                self.sigma_major_cm,
                self.sigma_minor_cm,
            ),
            ..self.scale.learn_config_from(base, seed)
        }
    }

    /// Roll-outs of all sessions for `n_seeds` seeds.
    pub fn cost(&self, n_seeds: usize) -> u64 {
        self.scale.rollouts_per_session() * (self.alphas_deg.len() * n_seeds) as u64
    }
}

/// A session's folder name.
pub fn key(alpha_deg: f64, seed: u64) -> String {
    format!("alpha_{alpha_deg}_seed_{seed}")
}

/// One session of the protocol.
pub struct AlphaSession {
    /// α, degrees.
    pub alpha_deg: f64,
    /// Seed.
    pub seed: u64,
    /// The session.
    pub session: SessionResult,
}

/// Every (α, seed) session, reused from `<out>/fig3/sessions/` when complete there (see the module docs of
/// [`super`]). `only_alpha` restricts to one α.
pub fn sessions(ctx: &Ctx, config: &Config, only_alpha: Option<f64>) -> Result<Vec<AlphaSession>> {
    let list = protocol_sessions(config, only_alpha, &ctx.dir, &ctx.opts.out, &ctx.opts.seeds);
    let declared = Declared::of(list.sessions);
    let mut out = Vec::new();
    for (alpha, seed) in config.alpha_seeds(&ctx.opts.seeds, only_alpha) {
        let session = declared.obtain(ctx, &key(alpha, seed), &list.shared)?;
        out.push(AlphaSession {
            alpha_deg: alpha,
            seed,
            session,
        });
    }
    Ok(out)
}

/// The experiments that share Fig. 3's sessions: each reuses a complete session from the others' folders.
pub const FAMILY: [&str; 5] = ["fig3", "fig4", "fig5", "finger_swap", "fig6"];

/// The `sessions/` folders of Fig. 3's [`FAMILY`] under the output root `out`, but that of `own` (an
/// experiment's folder).
pub(crate) fn family_dirs(out: &Path, own: &Path) -> Vec<std::path::PathBuf> {
    let own = own.join("sessions");
    FAMILY
        .iter()
        .map(|n| out.join(n).join("sessions"))
        .filter(|d| *d != own)
        .collect()
}

/// The sessions of the protocol `learning` (only α = `only_alpha`, if given), as Fig. 3's family runs
/// them from the experiment folder `dir`.
pub(crate) fn protocol_sessions(
    learning: &Config,
    only_alpha: Option<f64>,
    dir: &Path,
    out: &Path,
    seeds: &[u64],
) -> SessionList {
    SessionList {
        sessions: learning
            .alpha_seeds(seeds, only_alpha)
            .into_iter()
            .map(|(alpha, seed)| (key(alpha, seed), learning.learn_config(alpha, seed)))
            .collect(),
        shared: family_dirs(out, dir),
    }
}
