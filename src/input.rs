//! Reading inputs with bounds: every file the user names is a regular file
//! (never a device such as `/dev/zero`, a FIFO or a directory) of a bounded
//! size, checked before and during the read. Used by every loader (URDF,
//! scene, task, candidates, states, claims).

use crate::error::BadInput;
use std::io::Read;
use std::path::Path;

/// The largest text input of a kind that is read whole (a URDF, a scene, a
/// task, a candidate file, a claims file): 256 MiB. A 50,000-link URDF is
/// about 10 MB.
pub const MAX_TEXT_FILE_BYTES: u64 = 256 << 20;

/// Read a whole text input with a bound: `path` must be a regular file (not a
/// device such as `/dev/zero`, a FIFO or a directory) of at most `max_bytes`
/// (unless `allow_large`); the read itself stops at the bound, so a file that
/// grows while it is read cannot exceed it. The error is the OS's kind with a
/// message that says which bound was hit.
pub fn read_text_bounded(path: &Path, max_bytes: u64, allow_large: bool) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() { "a directory" } else { "not a regular file (a device, FIFO or socket)" };
        return Err(Error::new(ErrorKind::InvalidInput, format!("{what}; an input must be a regular file")));
    }
    let cap = if allow_large { u64::MAX } else { max_bytes };
    if meta.len() > cap {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!(
                "{} bytes, over the limit of {cap} bytes for this kind of input (--allow-large lifts it)",
                meta.len()
            ),
        ));
    }
    let mut text = String::new();
    std::fs::File::open(path)?.take(cap.saturating_add(1)).read_to_string(&mut text)?;
    if text.len() as u64 > cap {
        return Err(Error::new(ErrorKind::InvalidInput, format!("grew past the limit of {cap} bytes while read")));
    }
    Ok(text)
}

/// Check a streamed input: a regular file of at most `max_bytes` (unless `allow_large`).
pub fn check_input_file(path: &Path, max_bytes: u64, allow_large: bool) -> Result<u64, BadInput> {
    let meta = std::fs::metadata(path).map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))?;
    if !meta.is_file() {
        return Err(BadInput(format!(
            "{}: cannot read: not a regular file; an input must be a regular file",
            path.display()
        )));
    }
    if !allow_large && meta.len() > max_bytes {
        return Err(BadInput(format!(
            "{}: {} bytes, over the limit of {max_bytes} bytes for this kind of input (--allow-large lifts it)",
            path.display(),
            meta.len()
        )));
    }
    Ok(meta.len())
}
