//! # Seeds and random streams
//!
//! All randomness of a learning session derives from one master seed and the portable `ChaCha8Rng`. Every
//! roll-out gets its own stream, `ChaCha8Rng::seed_from_u64(seed)` with `set_stream(id)`, where `id` encodes
//! (update, kind, index); the optimiser's own exploration noise is drawn from stream 0, sequentially on the
//! calling thread. A roll-out's randomness therefore depends on what it is, never on which thread ran it or in
//! which order, and a resumed run draws exactly what the uninterrupted run would have.
//!
//! Stream layout (64 bits): `update << 28 | kind << 24 | index` with `index < 2²⁴` and kind 1 = exploration,
//! 2 = re-executed reuse, 3 = evaluation (0 is the optimiser's noise stream).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::task::RolloutKind;

/// The stream id of a roll-out.
pub(crate) fn stream_id(update: usize, kind: RolloutKind, index: usize) -> u64 {
    let k: u64 = match kind {
        RolloutKind::Exploration => 1,
        RolloutKind::Reused => 2,
        RolloutKind::Evaluation => 3,
    };
    ((update as u64) << 28) | (k << 24) | (index as u64 & 0xFF_FFFF)
}

/// The random stream of a roll-out.
pub fn rollout_rng(seed: u64, update: usize, kind: RolloutKind, index: usize) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream_id(update, kind, index));
    rng
}

/// The optimiser's noise stream (stream 0).
pub(crate) fn noise_rng(seed: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(0);
    rng
}
