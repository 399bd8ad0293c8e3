//! A whole roll-out as an animation: frames at a fixed rate, each labelled with t, the last with the verdict,
//! encoded as a GIF (pure Rust, the `gif` crate) or, where Debian's `ffmpeg` is installed, an MP4.
//!
//! Frames are the learning task's own roll-out ([`super::record`]) sampled every 1/fps s from t = 0 to the
//! end of the hold, drawn as a grid ([`super::filmstrip::compose_rgb`]: a row per object position, a tile
//! per policy). The GIF is deterministic: a fixed palette (the 6 × 6 × 6 colour cube and 39 greys) with
//! nearest-colour mapping and no dithering, and each frame after the first stores only the rectangle that
//! changed, its unchanged pixels transparent. [`AnimationSize`] checks the frame count and pixels before
//! anything is simulated.
//!
//! ## References
//! - CompuServe, *Graphics Interchange Format, Version 89a* (1990): global colour table, graphic control
//!   extension (delay in 1/100 s, transparency, disposal), the NETSCAPE2.0 loop extension.
//! - F. Stulp et al. *Learning to grasp under uncertainty.* ICRA 2011 (Fig. 4: the motion pushes the object).

use std::borrow::Cow;
use std::path::Path;

use super::filmstrip::{GridLayout, RenderError};
use super::keyframes::KeyTime;
use crate::grasp::policy::Timing;
use crate::grasp::task::SETTLE_TIME;

/// Most frames of one animation.
pub const MAX_ANIMATION_FRAMES: usize = 1200;
/// Most pixels of all frames together (frames × width × height of the whole picture; the frames are held
/// in memory, 3 bytes a pixel, before they are encoded).
pub const MAX_ANIMATION_PIXELS: usize = 100_000_000;
/// Most bytes the estimated file may have.
pub const MAX_ANIMATION_BYTES: usize = 200 << 20;
/// Estimated bytes per pixel of an animation's frames, measured on the committed cylinder animation
/// (results/render/cylinder_initial_vs_learned.gif: 0.043) and taken ×3 for scenes that change more.
pub(crate) const BYTES_PER_PIXEL_ESTIMATE: f64 = 0.125;
/// How long the last frame (the verdict) stays, s, before the animation loops.
pub const FINAL_HOLD_S: f64 = 2.0;

/// The frame times of a roll-out with `timing` at `fps` frames per second: 0, 1/fps, … and the end of the
/// hold (the last frame, which carries the verdict).
pub fn animation_times(timing: &Timing, fps: u32) -> Result<Vec<KeyTime>, String> {
    if !(1..=60).contains(&fps) {
        return Err(format!("fps = {fps}: expected 1..=60 frames per second"));
    }
    let end = timing.duration + SETTLE_TIME + timing.lift_time + timing.hold_time;
    let n = (end * fps as f64 + 1e-9).floor() as usize;
    let mut times: Vec<KeyTime> = (0..=n)
        .map(|k| KeyTime {
            time: k as f64 / fps as f64,
            name: None,
        })
        .collect();
    if end - n as f64 / fps as f64 > 1e-6 {
        times.push(KeyTime {
            time: end,
            name: None,
        });
    }
    if let Some(last) = times.last_mut() {
        last.name = Some("end");
    }
    Ok(times)
}

/// An animation beyond the limits ([`AnimationSize::check`]); each message names what to lower.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum AnimationTooLarge {
    /// More frames than [`MAX_ANIMATION_FRAMES`].
    #[error(
        "{0} frames is more than the {MAX_ANIMATION_FRAMES} an animation may have; lower --fps"
    )]
    Frames(usize),
    /// More pixels than [`MAX_ANIMATION_PIXELS`].
    #[error(
        "{frames} frames of {width} × {height} px are {pixels} pixels, more than the \
         {MAX_ANIMATION_PIXELS} an animation may have; lower --fps, --width/--height or --trials"
    )]
    Pixels {
        /// Frames.
        frames: usize,
        /// A frame's width, px.
        width: usize,
        /// A frame's height, px.
        height: usize,
        /// All frames' pixels.
        pixels: usize,
    },
    /// An estimated file larger than [`MAX_ANIMATION_BYTES`] (the estimate, bytes).
    #[error(
        "the animation would be about {} MiB, more than {} MiB; lower --fps, --width/--height or --trials",
        .0 >> 20,
        MAX_ANIMATION_BYTES >> 20
    )]
    Bytes(usize),
}

/// The size of an animation, checked before any simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnimationSize {
    /// Frames.
    pub frames: usize,
    /// The picture, px.
    pub width: usize,
    /// The picture, px.
    pub height: usize,
    /// The estimated file size, bytes.
    pub estimated_bytes: usize,
}

impl AnimationSize {
    /// The size of `frames` frames of `layout`, refused beyond [`MAX_ANIMATION_FRAMES`],
    /// [`MAX_ANIMATION_PIXELS`] or [`MAX_ANIMATION_BYTES`] (naming the numbers and what to lower).
    pub fn check(layout: &GridLayout, frames: usize) -> Result<AnimationSize, AnimationTooLarge> {
        let pixels = frames.saturating_mul(layout.width * layout.height);
        let estimated_bytes = (pixels as f64 * BYTES_PER_PIXEL_ESTIMATE) as usize;
        if frames > MAX_ANIMATION_FRAMES {
            return Err(AnimationTooLarge::Frames(frames));
        }
        if pixels > MAX_ANIMATION_PIXELS {
            return Err(AnimationTooLarge::Pixels {
                frames,
                width: layout.width,
                height: layout.height,
                pixels,
            });
        }
        if estimated_bytes > MAX_ANIMATION_BYTES {
            return Err(AnimationTooLarge::Bytes(estimated_bytes));
        }
        Ok(AnimationSize {
            frames,
            width: layout.width,
            height: layout.height,
            estimated_bytes,
        })
    }
}

/// The fixed palette: the 6 × 6 × 6 cube (indices 0..216), 39 greys (216..255), and index 255 transparent.
fn palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(256 * 3);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend_from_slice(&[r * 51, g * 51, b * 51]);
            }
        }
    }
    for i in 1..=39u32 {
        let v = (i * 255 / 40) as u8;
        p.extend_from_slice(&[v, v, v]);
    }
    p.extend_from_slice(&[0, 0, 0]);
    p
}

/// The transparent index.
const TRANSPARENT: u8 = 255;

/// The palette index nearest to (r, g, b): the nearer of the cube's colour and the grey ramp's.
fn nearest(r: u8, g: u8, b: u8) -> u8 {
    let level = |c: u8| (c as u32 + 25) / 51;
    let (lr, lg, lb) = (level(r), level(g), level(b));
    let d = |a: u8, v: u32| {
        let x = a as i32 - v as i32;
        (x * x) as u32
    };
    let cube_err = d(r, lr * 51) + d(g, lg * 51) + d(b, lb * 51);
    let mean = (r as u32 + g as u32 + b as u32) / 3;
    let gi = ((mean * 40 + 127) / 255).clamp(1, 39);
    let gv = gi * 255 / 40;
    let grey_err = d(r, gv) + d(g, gv) + d(b, gv);
    if grey_err < cube_err {
        (215 + gi) as u8
    } else {
        (lr * 36 + lg * 6 + lb) as u8
    }
}

/// An RGB frame mapped onto the fixed palette.
pub(crate) fn quantise(rgb: &[u8]) -> Vec<u8> {
    rgb.chunks_exact(3)
        .map(|p| nearest(p[0], p[1], p[2]))
        .collect()
}

/// Encodes the RGB frames (each `width · height · 3` bytes) as a looping GIF at `fps`, the last frame held
/// for [`FINAL_HOLD_S`]. The same frames give the same bytes.
pub fn encode_gif(
    frames: &[Vec<u8>],
    width: usize,
    height: usize,
    fps: u32,
) -> Result<Vec<u8>, RenderError> {
    let err = |e: gif::EncodingError| RenderError::Draw(format!("encoding the GIF: {e}"));
    if width > u16::MAX as usize || height > u16::MAX as usize {
        return Err(RenderError::Draw(format!(
            "{width} × {height} px is larger than a GIF can be"
        )));
    }
    let mut out = Vec::new();
    {
        let mut enc =
            gif::Encoder::new(&mut out, width as u16, height as u16, &palette()).map_err(err)?;
        enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
        // Delays are whole 1/100 s; the frames' times are exact, their display rounds.
        let delay = (100.0 / fps as f64).round().max(1.0) as u16;
        let mut previous: Option<Vec<u8>> = None;
        for (k, rgb) in frames.iter().enumerate() {
            if rgb.len() != width * height * 3 {
                return Err(RenderError::Draw(format!(
                    "animation frame {k}: {} bytes for {width} × {height} px",
                    rgb.len()
                )));
            }
            let idx = quantise(rgb);
            let last = k + 1 == frames.len();
            let hold = if last {
                (FINAL_HOLD_S * 100.0) as u16
            } else {
                delay
            };
            let frame = match &previous {
                None => gif::Frame {
                    width: width as u16,
                    height: height as u16,
                    buffer: Cow::Borrowed(&idx),
                    delay: hold,
                    ..gif::Frame::default()
                },
                Some(prev) => changed_rect(prev, &idx, width, height, hold),
            };
            enc.write_frame(&frame).map_err(err)?;
            previous = Some(idx);
        }
    }
    Ok(out)
}

/// The frame that turns `prev` into `next`: the bounding rectangle of the changed pixels, unchanged ones
/// transparent (a 1 × 1 transparent frame when nothing changed), drawn over the previous frame.
fn changed_rect(
    prev: &[u8],
    next: &[u8],
    width: usize,
    height: usize,
    delay: u16,
) -> gif::Frame<'static> {
    let (mut x0, mut y0, mut x1, mut y1) = (width, height, 0, 0);
    for y in 0..height {
        for x in 0..width {
            let i = y * width + x;
            if prev[i] != next[i] {
                x0 = x0.min(x);
                y0 = y0.min(y);
                x1 = x1.max(x);
                y1 = y1.max(y);
            }
        }
    }
    let (left, top, w, h) = if x0 > x1 {
        (0, 0, 1, 1)
    } else {
        (x0, y0, x1 - x0 + 1, y1 - y0 + 1)
    };
    let mut buffer = Vec::with_capacity(w * h);
    for y in top..top + h {
        for x in left..left + w {
            let i = y * width + x;
            buffer.push(if prev[i] == next[i] {
                TRANSPARENT
            } else {
                next[i]
            });
        }
    }
    gif::Frame {
        left: left as u16,
        top: top as u16,
        width: w as u16,
        height: h as u16,
        buffer: Cow::Owned(buffer),
        delay,
        transparent: Some(TRANSPARENT),
        dispose: gif::DisposalMethod::Keep,
        ..gif::Frame::default()
    }
}

/// Whether `ffmpeg` can be run (for an MP4).
pub fn ffmpeg_available() -> bool {
    std::process::Command::new("ffmpeg")
        .arg("-version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

/// Encodes the frames as an H.264 MP4 at `path` with Debian's `ffmpeg` (single-threaded, bit-exact flags,
/// no metadata, so the same frames give the same bytes with the same ffmpeg), the last frame held for
/// [`FINAL_HOLD_S`]. The picture is padded to even sides (yuv420p needs them).
pub fn encode_mp4(
    path: &Path,
    frames: &[Vec<u8>],
    width: usize,
    height: usize,
    fps: u32,
) -> Result<(), RenderError> {
    use std::io::Write;
    if !ffmpeg_available() {
        return Err(RenderError::Draw(format!(
            "{}: an MP4 needs ffmpeg (Debian: apt-get install ffmpeg); write a .gif instead",
            path.display()
        )));
    }
    let (w2, h2) = (width + width % 2, height + height % 2);
    let tmp = crate::report::temp_path(path);
    let size = format!("{w2}x{h2}");
    let rate = fps.to_string();
    let mut child = std::process::Command::new("ffmpeg")
        .args([
            "-nostdin",
            "-y",
            "-loglevel",
            "error",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
        ])
        .args(["-s", &size, "-r", &rate, "-i", "-"])
        .args(["-c:v", "libx264", "-pix_fmt", "yuv420p", "-threads", "1"])
        .args([
            "-fflags",
            "+bitexact",
            "-flags:v",
            "+bitexact",
            "-map_metadata",
            "-1",
        ])
        .args(["-f", "mp4"])
        .arg(&tmp)
        .stdin(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .map_err(|e| RenderError::Draw(format!("starting ffmpeg: {e}")))?;
    let written = (|| -> std::io::Result<()> {
        let mut stdin = child
            .stdin
            .take()
            .ok_or_else(|| std::io::Error::other("no pipe to ffmpeg"))?;
        let hold = (FINAL_HOLD_S * fps as f64).round() as usize;
        let padded = |rgb: &[u8]| -> Vec<u8> {
            let mut out = vec![255u8; w2 * h2 * 3];
            for y in 0..height {
                out[y * w2 * 3..y * w2 * 3 + width * 3]
                    .copy_from_slice(&rgb[y * width * 3..(y + 1) * width * 3]);
            }
            out
        };
        for rgb in frames {
            stdin.write_all(&padded(rgb))?;
        }
        if let Some(last) = frames.last() {
            let p = padded(last);
            for _ in 0..hold {
                stdin.write_all(&p)?;
            }
        }
        Ok(())
    })();
    let out = child
        .wait_with_output()
        .map_err(|e| RenderError::Draw(format!("waiting for ffmpeg: {e}")))?;
    let result = match (written, out.status.success()) {
        (Ok(()), true) => Ok(()),
        (w, _) => Err(super::filmstrip::FfmpegFailure {
            status: out.status,
            stderr: String::from_utf8_lossy(&out.stderr).trim().to_owned(),
            pipe: w.err(),
        }),
    };
    Ok(crate::report::finish_temporary(&tmp, path, result)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_times_run_from_zero_to_the_end_of_the_hold() {
        let t = Timing::default();
        let times = animation_times(&t, 10).unwrap();
        let end = t.duration + SETTLE_TIME + t.lift_time + t.hold_time;
        assert_eq!(times.first().map(|k| k.time), Some(0.0));
        assert!((times.last().unwrap().time - end).abs() < 1e-12);
        assert_eq!(
            times.len(),
            (end * 10.0).floor() as usize + 1 + usize::from((end * 10.0).fract() > 1e-6)
        );
        assert!(animation_times(&t, 0).is_err());
        assert!(animation_times(&t, 61).is_err());
    }

    #[test]
    fn the_palette_maps_exact_colours_to_themselves() {
        let p = palette();
        assert_eq!(p.len(), 256 * 3);
        for i in 0..255usize {
            let c = &p[i * 3..i * 3 + 3];
            assert_eq!(
                &p[nearest(c[0], c[1], c[2]) as usize * 3..][..3],
                c,
                "index {i}"
            );
        }
    }

    #[test]
    fn a_gif_decodes_to_its_frames() {
        let (w, h) = (8, 4);
        let frames: Vec<Vec<u8>> = (0..3)
            .map(|k| {
                let mut f = vec![255u8; w * h * 3];
                f[(k * 3) * 3..(k * 3) * 3 + 3].copy_from_slice(&[255, 0, 0]);
                f
            })
            .collect();
        let bytes = encode_gif(&frames, w, h, 10).unwrap();
        assert_eq!(bytes, encode_gif(&frames, w, h, 10).unwrap());
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut dec = opts.read_info(bytes.as_slice()).unwrap();
        let mut n = 0;
        let mut delays = Vec::new();
        while let Some(f) = dec.read_next_frame().unwrap() {
            n += 1;
            delays.push(f.delay);
        }
        assert_eq!(n, 3);
        assert_eq!(delays, vec![10, 10, 200]);
    }
}
