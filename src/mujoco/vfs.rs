//! # A heap-allocated MuJoCo virtual file system
//!
//! MuJoCo 2.2.2 has no load-from-string; an in-memory model is a file in an `mjVFS`. The struct is about
//! 2 MB (2000 names of 1000 bytes), too big for a thread's stack, so it lives in a `Box`.

use std::ffi::CString;
use std::mem::MaybeUninit;

use super::error::{Error, Result};
use super::sys;

/// An owned `mjVFS`, freed (with its files) on drop.
pub(crate) struct Vfs {
    inner: Box<MaybeUninit<sys::mjVFS>>,
}

impl Vfs {
    /// An empty file system.
    pub(crate) fn new() -> Self {
        let mut inner = Box::<sys::mjVFS>::new_uninit();
        // SAFETY: mj_defaultVFS initialises every field of the struct it is given.
        unsafe { sys::mj_defaultVFS(inner.as_mut_ptr()) };
        Vfs { inner }
    }

    /// Adds a file with the given name and contents.
    pub(crate) fn add(&mut self, name: &str, contents: &[u8]) -> Result<()> {
        let cname = CString::new(name)
            .map_err(|_| Error::Invalid(format!("VFS file name {name:?} contains NUL")))?;
        let size = i32::try_from(contents.len()).map_err(|_| {
            Error::Invalid(format!(
                "VFS file {name} is too large ({} bytes)",
                contents.len()
            ))
        })?;
        let vfs = self.inner.as_mut_ptr();
        // SAFETY: vfs was initialised in new(); cname is NUL-terminated.
        let status = unsafe { sys::mj_makeEmptyFileVFS(vfs, cname.as_ptr(), size) };
        match status {
            0 => {}
            1 => return Err(Error::Invalid("MuJoCo VFS is full".into())),
            _ => {
                return Err(Error::Invalid(format!(
                    "VFS already holds a file named {name}"
                )))
            }
        }
        // SAFETY: as above; the file was just created, so it is found.
        let index = unsafe { sys::mj_findFileVFS(vfs, cname.as_ptr()) };
        if index < 0 {
            return Err(Error::Invalid(format!("VFS lost file {name}")));
        }
        // SAFETY: mj_makeEmptyFileVFS allocated `size` bytes at filedata[index].
        unsafe {
            let data = (*vfs).filedata[index as usize] as *mut u8;
            std::ptr::copy_nonoverlapping(contents.as_ptr(), data, contents.len());
        }
        Ok(())
    }

    pub(crate) fn as_ptr(&self) -> *const sys::mjVFS {
        self.inner.as_ptr()
    }
}

impl Drop for Vfs {
    fn drop(&mut self) {
        // SAFETY: initialised in new(); mj_deleteVFS frees the file buffers it allocated.
        unsafe { sys::mj_deleteVFS(self.inner.as_mut_ptr()) };
    }
}
