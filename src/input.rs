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

/// The length of `path` if it is a regular file within `max_bytes` (any size
/// with `allow_large`); otherwise an error that says which rule it breaks.
fn regular_file_len(path: &Path, max_bytes: u64, allow_large: bool) -> std::io::Result<u64> {
    use std::io::{Error, ErrorKind};
    let meta = std::fs::metadata(path)?;
    if !meta.is_file() {
        let what = if meta.is_dir() { "a directory" } else { "not a regular file (a device, FIFO or socket)" };
        return Err(Error::new(ErrorKind::InvalidInput, format!("{what}; an input must be a regular file")));
    }
    if !allow_large && meta.len() > max_bytes {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!(
                "{} bytes, over the limit of {max_bytes} bytes for this kind of input (--allow-large lifts it)",
                meta.len()
            ),
        ));
    }
    Ok(meta.len())
}

/// Read a whole text input with a bound: `path` must be a regular file (not a
/// device such as `/dev/zero`, a FIFO or a directory) of at most `max_bytes`
/// (unless `allow_large`); the read itself stops at the bound, so a file that
/// grows while it is read cannot exceed it.
pub fn read_text_bounded(path: &Path, max_bytes: u64, allow_large: bool) -> std::io::Result<String> {
    regular_file_len(path, max_bytes, allow_large)?;
    let cap = if allow_large { u64::MAX } else { max_bytes };
    let mut text = String::new();
    std::fs::File::open(path)?.take(cap.saturating_add(1)).read_to_string(&mut text)?;
    if text.len() as u64 > cap {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            format!("grew past the limit of {cap} bytes while read"),
        ));
    }
    Ok(text)
}

/// Check a streamed input: a regular file of at most `max_bytes` (unless `allow_large`).
pub fn check_input_file(path: &Path, max_bytes: u64, allow_large: bool) -> Result<u64, BadInput> {
    regular_file_len(path, max_bytes, allow_large)
        .map_err(|e| BadInput(format!("{}: cannot read: {e}", path.display())))
}

/// 64-bit FNV-1a of some bytes: the digest of an input file's text that shard
/// files carry (a change detector, not a cryptographic hash).
#[must_use]
pub fn digest(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3))
}
