//! Snapshots of a roll-out's state at chosen times, taken during the learning task's own roll-out.
//!
//! The times come from the policy's timing (the movement of duration T reaches until T/2 and closes until
//! T; the task then holds still for [`SETTLE_TIME`], reads the 3 mm criterion, lifts and holds). Four
//! anchors name the moments a viewer wants: approach (T/4), contact (T/2), closed (T + settle) and lifted
//! (the end). `F` frames are spread piecewise linearly over these anchors, so F = 4 gives exactly them,
//! F = 1 only the last, and larger F adds frames between them.

use crate::grasp::policy::Timing;
use crate::grasp::task::SETTLE_TIME;
use crate::grasp::{GraspOutcome, GraspTask, ObjectOffset};
use crate::mujoco::Data;

/// Most frames a filmstrip row may hold.
pub const MAX_FRAMES: usize = 12;

/// One requested keyframe time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeyTime {
    /// Roll-out time, s (0 at the start of the movement).
    pub time: f64,
    /// The anchor's name when the time is one of the four anchors.
    pub name: Option<&'static str>,
}

/// The `frames` keyframe times (1..=[`MAX_FRAMES`]) of a roll-out with `timing`.
pub fn keyframe_times(timing: &Timing, frames: usize) -> Result<Vec<KeyTime>, String> {
    if !(1..=MAX_FRAMES).contains(&frames) {
        return Err(format!(
            "frames = {frames}: expected 1..={MAX_FRAMES} keyframes"
        ));
    }
    let t = timing.duration;
    let anchors = [
        (0.25 * t, "approach"),
        (0.5 * t, "contact"),
        (t + SETTLE_TIME, "closed"),
        (
            t + SETTLE_TIME + timing.lift_time + timing.hold_time,
            "lifted",
        ),
    ];
    if frames == 1 {
        let (time, name) = anchors[3];
        return Ok(vec![KeyTime {
            time,
            name: Some(name),
        }]);
    }
    Ok((0..frames)
        .map(|i| {
            // Position along the anchors, 0..=3.
            let u = 3.0 * i as f64 / (frames - 1) as f64;
            let k = (u.floor() as usize).min(2);
            let f = u - k as f64;
            let time = anchors[k].0 + f * (anchors[k + 1].0 - anchors[k].0);
            let name = if f.abs() < 1e-9 {
                Some(anchors[k].1)
            } else if (f - 1.0).abs() < 1e-9 {
                Some(anchors[k + 1].1)
            } else {
                None
            };
            KeyTime { time, name }
        })
        .collect())
}

/// The state at one keyframe.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The keyframe asked for.
    pub key: KeyTime,
    /// The simulation time of the state, s (the first physics step at or after the requested time).
    pub time: f64,
    /// The positions (`qpos`), enough to draw the state.
    pub qpos: Vec<f64>,
    /// False when the roll-out stopped (faulted) before this time: the state is then the last one reached.
    pub reached: bool,
}

/// A recorded roll-out: its outcome and one snapshot per requested time.
#[derive(Debug, Clone, PartialEq)]
pub struct Take {
    /// Where the object stood.
    pub offset: ObjectOffset,
    /// The task's outcome (3 mm verdict, error, lift, fault).
    pub outcome: GraspOutcome,
    /// The keyframes, in time order.
    pub frames: Vec<Snapshot>,
}

/// Rolls out `theta` with the object at `offset` through `task` (the real learning roll-out) and snapshots
/// its state at `times`.
pub fn record(task: &GraspTask, theta: &[f64], offset: &ObjectOffset, times: &[KeyTime]) -> Take {
    let half_step = 0.5 * task.scene().model.timestep();
    let mut frames: Vec<Snapshot> = Vec::with_capacity(times.len());
    let mut last: Option<(f64, Vec<f64>)> = None;
    let outcome = task.run_observed(theta, offset, |d: &Data| {
        let now = d.time();
        while let Some(key) = times.get(frames.len()) {
            if now + half_step < key.time {
                break;
            }
            frames.push(Snapshot {
                key: *key,
                time: now,
                qpos: d.qpos().to_vec(),
                reached: true,
            });
        }
        if frames.len() < times.len() {
            last = Some((now, d.qpos().to_vec()));
        }
    });
    // A roll-out that stopped early: the remaining keyframes show the last state reached.
    while let Some(key) = times.get(frames.len()) {
        let (time, qpos) = match (&last, frames.last()) {
            (Some((t, q)), _) => (*t, q.clone()),
            (None, Some(s)) => (s.time, s.qpos.clone()),
            (None, None) => (0.0, task.scene().model.qpos0().to_vec()),
        };
        frames.push(Snapshot {
            key: *key,
            time,
            qpos,
            reached: false,
        });
    }
    Take {
        offset: *offset,
        outcome,
        frames,
    }
}
