//! # Headless rendering: MuJoCo's `mjr_*` renderer in a Mesa OSMesa context
//!
//! MuJoCo 2.2.2 draws with OpenGL into whatever context is current on the calling thread. Without a display
//! or GPU, Mesa's OSMesa (Debian's `libosmesa6-dev`, linked by `build.rs`) gives one that renders in
//! software into memory. [`Renderer`] owns the OSMesa context, MuJoCo's `mjrContext` (textures, meshes,
//! fonts uploaded once), an `mjvScene` and `mjvOption`; [`Renderer::render`] draws a [`Data`]'s current
//! state from a [`Camera`] into an [`Image`] (RGB, rows top-down), and [`Renderer::project`] maps a world
//! point to the pixel it was drawn at, with the projection of the last frame.
//!
//! The recipe: `OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, NULL)`, `OSMesaMakeCurrent` on a buffer we
//! own, `mjr_makeContext` with the model's `vis.global.offwidth/offheight` raised to the image size,
//! `mjr_setBuffer(mjFB_OFFSCREEN)`, then per frame `mjv_updateScene`, `mjr_render`, `mjr_readPixels`
//! (bottom-up rows, flipped here). An OSMesa context is current on one thread, so a `Renderer` is neither
//! `Send` nor `Sync`; make one per thread.
//!
//! ## References
//! - MuJoCo 2.2 documentation, *Programming → Visualization* (abstract `mjv_` and OpenGL `mjr_` layers,
//!   offscreen rendering) and the `record.cc` sample of the 2.x releases (offscreen buffer, `mjr_readPixels`).
//! - Mesa, `include/GL/osmesa.h` (the Off-Screen Mesa interface).

use std::ffi::{c_int, c_uchar, c_uint, c_void};
use std::marker::PhantomData;
use std::ptr::NonNull;
use std::sync::Arc;

use nalgebra::Vector3;

use super::error::{guard, Error, Result};
use super::{sys, Data, Model};

// The few OSMesa entry points this module needs (GL/osmesa.h; the library is libOSMesa.so).
type OsMesaContext = *mut c_void;
const OSMESA_RGBA: c_uint = 0x1908; // GL_RGBA
const GL_UNSIGNED_BYTE: c_uint = 0x1401;
unsafe extern "C" {
    fn OSMesaCreateContextExt(
        format: c_uint,
        depth_bits: c_int,
        stencil_bits: c_int,
        accum_bits: c_int,
        sharelist: OsMesaContext,
    ) -> OsMesaContext;
    fn OSMesaMakeCurrent(
        ctx: OsMesaContext,
        buffer: *mut c_void,
        kind: c_uint,
        width: c_int,
        height: c_int,
    ) -> c_uchar;
    fn OSMesaDestroyContext(ctx: OsMesaContext);
}

/// The largest image side [`Renderer::new`] accepts, px (Mesa's software rasteriser's limit is 16384; a
/// filmstrip tile larger than this is a mistake, not a wish).
pub const MAX_SIDE: usize = 4096;

/// The smallest image side, px.
pub const MIN_SIDE: usize = 16;

/// Most geoms a scene may hold (the grasp scene has about 60).
const MAX_GEOM: c_int = 2000;

/// Where the picture is taken from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Camera {
    /// A camera of the model, by id (`<camera name=…>`; see [`Model::id`] with `ObjType::Camera`).
    Model(usize),
    /// MuJoCo's free camera: looking at `lookat` from `distance`, turned by `azimuth_deg` about world z and
    /// tilted by `elevation_deg` (negative = looking down), as MuJoCo's `mjvCamera` defines them.
    Free {
        /// The point looked at, world frame (m).
        lookat: [f64; 3],
        /// Distance from it, m.
        distance: f64,
        /// Azimuth, degrees.
        azimuth_deg: f64,
        /// Elevation, degrees.
        elevation_deg: f64,
    },
}

/// An RGB image, 3 bytes a pixel, rows top-down.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width, px.
    pub width: usize,
    /// Height, px.
    pub height: usize,
    /// `width · height · 3` bytes.
    pub rgb: Vec<u8>,
}

impl Image {
    /// The pixel at column `x`, row `y` (from the top).
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let i = 3 * (y * self.width + x);
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// An offscreen renderer for one model, bound to the thread that made it.
pub struct Renderer {
    model: Arc<Model>,
    width: usize,
    height: usize,
    osmesa: NonNull<c_void>,
    // OSMesa's colour buffer: it must stay alive (and unmoved: a Vec's heap block) while the context is.
    _buffer: Vec<u8>,
    con: Box<sys::mjrContext>,
    scn: Box<sys::mjvScene>,
    opt: sys::mjvOption,
    last_camera: Option<sys::mjvGLCamera>,
    // Whether mjv_makeScene / mjr_makeContext ran (Drop frees only what was made).
    made: bool,
    _thread_bound: PhantomData<*const ()>,
}

impl Renderer {
    /// A renderer for `model` drawing `width × height` images ([`MIN_SIDE`]..=[`MAX_SIDE`] px each).
    /// Sites are hidden (they mark frames for the code, not for the viewer); geom groups 0–2 are shown.
    pub fn new(model: Arc<Model>, width: usize, height: usize) -> Result<Renderer> {
        for (name, v) in [("width", width), ("height", height)] {
            if !(MIN_SIDE..=MAX_SIDE).contains(&v) {
                return Err(Error::Invalid(format!(
                    "image {name} {v} px: expected {MIN_SIDE}..={MAX_SIDE}"
                )));
            }
        }
        // SAFETY: plain constructor; a NULL result is handled below.
        let ctx = unsafe { OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, std::ptr::null_mut()) };
        let osmesa = NonNull::new(ctx).ok_or_else(|| {
            Error::Render("OSMesaCreateContextExt failed (is Mesa's libosmesa6 installed?)".into())
        })?;
        let mut buffer = vec![0u8; width * height * 4];
        let mut r = Renderer {
            model,
            width,
            height,
            osmesa,
            _buffer: Vec::new(),
            // SAFETY: both are plain C structs for which all-zero is a valid (empty) value; MuJoCo's
            // mjr_defaultContext / mjv_defaultScene initialise them below.
            con: Box::new(unsafe { std::mem::zeroed() }),
            scn: Box::new(unsafe { std::mem::zeroed() }),
            opt: unsafe { std::mem::zeroed() },
            last_camera: None,
            made: false,
            _thread_bound: PhantomData,
        };
        // SAFETY: the buffer holds width·height RGBA bytes and is kept alive in `r` (moved, its heap
        // block does not move) for as long as the context exists.
        let ok = unsafe {
            OSMesaMakeCurrent(
                r.osmesa.as_ptr(),
                buffer.as_mut_ptr().cast(),
                GL_UNSIGNED_BYTE,
                width as c_int,
                height as c_int,
            )
        };
        r._buffer = buffer;
        if ok == 0 {
            return Err(Error::Render("OSMesaMakeCurrent failed".into()));
        }
        // mjr_makeContext sizes the offscreen framebuffer from vis.global.offwidth/offheight: hand it a
        // bitwise copy of the model struct with those raised to the image size. The copy shares the model's
        // arrays and is only read during the call (mjr_makeContext keeps no pointer to the model).
        let mut sized: sys::mjModel = *r.model.ffi();
        sized.vis.global.offwidth = sized.vis.global.offwidth.max(width as c_int);
        sized.vis.global.offheight = sized.vis.global.offheight.max(height as c_int);
        let m = r.model.as_ptr();
        let (con, scn, opt) = (
            &mut *r.con as *mut _,
            &mut *r.scn as *mut _,
            &mut r.opt as *mut _,
        );
        // SAFETY: valid model; con, scn, opt point into `r`; the GL context is current on this thread.
        r.made = true;
        guard(|| unsafe {
            sys::mjv_defaultOption(opt);
            sys::mjv_defaultScene(scn);
            sys::mjr_defaultContext(con);
            sys::mjv_makeScene(m, scn, MAX_GEOM);
            sys::mjr_makeContext(&sized, con, sys::mjtFontScale__mjFONTSCALE_100 as c_int);
            sys::mjr_setBuffer(sys::mjtFramebuffer__mjFB_OFFSCREEN as c_int, con);
        })?;
        if r.con.currentBuffer != sys::mjtFramebuffer__mjFB_OFFSCREEN as c_int {
            return Err(Error::Render(
                "MuJoCo could not select its offscreen framebuffer".into(),
            ));
        }
        if (r.con.offWidth as usize) < width || (r.con.offHeight as usize) < height {
            return Err(Error::Render(format!(
                "offscreen framebuffer is {} × {} px, smaller than the {width} × {height} requested",
                r.con.offWidth, r.con.offHeight
            )));
        }
        r.opt.sitegroup = [0; 6];
        Ok(r)
    }

    /// Image width, px.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Image height, px.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The model drawn.
    pub fn model(&self) -> &Arc<Model> {
        &self.model
    }

    /// Draws the current state of `data` (its positions must be up to date: call `forward` or `kinematics`
    /// after changing `qpos`) from `camera`.
    pub fn render(&mut self, data: &mut Data, camera: &Camera) -> Result<Image> {
        if !Arc::ptr_eq(data.model(), &self.model) {
            return Err(Error::Invalid(
                "render: the state belongs to another model than the renderer's".into(),
            ));
        }
        let mut cam: sys::mjvCamera = unsafe { std::mem::zeroed() };
        // SAFETY: cam is a valid out-pointer.
        unsafe { sys::mjv_defaultCamera(&mut cam) };
        match *camera {
            Camera::Model(id) => {
                let ncam = self.model.ffi().ncam as usize;
                if id >= ncam {
                    return Err(Error::Invalid(format!(
                        "camera id {id}: the model has {ncam} cameras"
                    )));
                }
                cam.type_ = sys::mjtCamera__mjCAMERA_FIXED as c_int;
                cam.fixedcamid = id as c_int;
            }
            Camera::Free {
                lookat,
                distance,
                azimuth_deg,
                elevation_deg,
            } => {
                if !(lookat.iter().all(|v| v.is_finite())
                    && distance.is_finite()
                    && distance > 0.0
                    && azimuth_deg.is_finite()
                    && elevation_deg.is_finite())
                {
                    return Err(Error::Invalid(format!(
                        "free camera: lookat {lookat:?}, distance {distance}, azimuth {azimuth_deg}, elevation {elevation_deg} must be finite, distance > 0"
                    )));
                }
                cam.type_ = sys::mjtCamera__mjCAMERA_FREE as c_int;
                cam.lookat = lookat;
                cam.distance = distance;
                cam.azimuth = azimuth_deg;
                cam.elevation = elevation_deg;
            }
        }
        let (w, h) = (self.width, self.height);
        let mut rgb = vec![0u8; w * h * 3];
        let viewport = sys::mjrRect {
            left: 0,
            bottom: 0,
            width: w as c_int,
            height: h as c_int,
        };
        let m = self.model.as_ptr();
        let d = data.ffi_mut() as *mut sys::mjData;
        let (con, scn, opt) = (
            &mut *self.con as *mut _,
            &mut *self.scn as *mut _,
            &self.opt as *const _,
        );
        let (ctx, buf) = (self.osmesa.as_ptr(), self._buffer.as_ptr() as *mut c_void);
        // SAFETY: the context and its buffer are ours and alive; model, data, scene and context are valid
        // and made for each other; rgb holds w·h·3 bytes, as mjr_readPixels writes for this viewport.
        let camera = guard(|| unsafe {
            if OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, w as c_int, h as c_int) == 0 {
                return None;
            }
            sys::mjr_setBuffer(sys::mjtFramebuffer__mjFB_OFFSCREEN as c_int, con);
            sys::mjv_updateScene(
                m,
                d,
                opt,
                std::ptr::null(),
                &mut cam,
                sys::mjtCatBit__mjCAT_ALL as c_int,
                scn,
            );
            sys::mjr_render(viewport, scn, con);
            sys::mjr_readPixels(rgb.as_mut_ptr(), std::ptr::null_mut(), viewport, con);
            let s = &*scn;
            Some(sys::mjv_averageCamera(&s.camera[0], &s.camera[1]))
        })?
        .ok_or_else(|| Error::Render("OSMesaMakeCurrent failed".into()))?;
        self.last_camera = Some(camera);
        // mjr_readPixels returns rows bottom-up.
        let row = w * 3;
        let mut flipped = vec![0u8; rgb.len()];
        for (y, dst) in flipped.chunks_exact_mut(row).enumerate() {
            let src = (h - 1 - y) * row;
            dst.copy_from_slice(&rgb[src..src + row]);
        }
        Ok(Image {
            width: w,
            height: h,
            rgb: flipped,
        })
    }

    /// The pixel (column, row from the top; fractional) at which the last [`Renderer::render`] drew the
    /// world point `p`, by the OpenGL camera MuJoCo used (its pose and frustum, the viewport's aspect);
    /// `None` before the first frame or for a point behind the camera.
    pub fn project(&self, p: &Vector3<f64>) -> Option<[f64; 2]> {
        let c = self.last_camera?;
        let v = |a: [f32; 3]| Vector3::new(a[0] as f64, a[1] as f64, a[2] as f64);
        let (pos, forward, up) = (v(c.pos), v(c.forward), v(c.up));
        let right = forward.cross(&up);
        let rel = p - pos;
        let depth = rel.dot(&forward);
        if depth <= 0.0 {
            return None;
        }
        let near = c.frustum_near as f64;
        let (top, bottom, centre) = (
            c.frustum_top as f64,
            c.frustum_bottom as f64,
            c.frustum_center as f64,
        );
        // mjr_render's glFrustum: half-width matched to the viewport's aspect ratio.
        let half_width = 0.5 * self.width as f64 / self.height as f64 * (top - bottom);
        let x_near = near * rel.dot(&right) / depth;
        let y_near = near * rel.dot(&up) / depth;
        let x_ndc = (x_near - centre) / half_width;
        let y_ndc = (2.0 * y_near - (top + bottom)) / (top - bottom);
        Some([
            0.5 * (x_ndc + 1.0) * self.width as f64,
            0.5 * (1.0 - y_ndc) * self.height as f64,
        ])
    }
}

impl Drop for Renderer {
    fn drop(&mut self) {
        let (ctx, buf) = (
            self.osmesa.as_ptr(),
            self._buffer.as_mut_ptr() as *mut c_void,
        );
        let (w, h) = (self.width as c_int, self.height as c_int);
        let (con, scn) = (&mut *self.con as *mut _, &mut *self.scn as *mut _);
        let made = self.made;
        // SAFETY: our context is made current so that MuJoCo frees its GL objects in it (only when it
        // made them, and only in a current context); then the scene's arrays and the context itself are
        // freed, each once. mjv_freeScene and mjr_freeContext accept what mjv_defaultScene /
        // mjr_defaultContext left when making failed half-way.
        let _ = guard(|| unsafe {
            let current = OSMesaMakeCurrent(ctx, buf, GL_UNSIGNED_BYTE, w, h) != 0;
            if made && current {
                sys::mjr_freeContext(con);
            }
            if made {
                sys::mjv_freeScene(scn);
            }
            OSMesaDestroyContext(ctx);
        });
    }
}

#[cfg(test)]
mod tests {
    use super::sys;

    /// The structs handed to MuJoCo must have 2.2.2's layout: sizes and offsets measured with gcc from
    /// /usr/include/mujoco/mjrender.h and mjvisualize.h (Debian's libmujoco-dev 2.2.2, x86_64).
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn struct_layout_matches_mujoco_2_2_2() {
        assert_eq!(std::mem::size_of::<sys::mjrContext>(), 2304);
        assert_eq!(std::mem::offset_of!(sys::mjrContext, currentBuffer), 2300);
        assert_eq!(std::mem::size_of::<sys::mjvScene>(), 8656);
        assert_eq!(std::mem::offset_of!(sys::mjvScene, camera), 8476);
        assert_eq!(std::mem::size_of::<sys::mjvOption>(), 68);
        assert_eq!(std::mem::size_of::<sys::mjvCamera>(), 64);
        assert_eq!(std::mem::size_of::<sys::mjvGLCamera>(), 56);
    }
}
