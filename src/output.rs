//! Output files (beside [`crate::input`], below every module that writes).
//! Every file is written to `<name>.<pid>.tmp` beside its final
//! path (a name no other process uses) and renamed into place only when
//! complete, so a failed or interrupted run never leaves a half-written file
//! under the final name, and a finished file is always one run's. An output
//! folder is held by one run at a time ([`prepare_out_dir`] takes an OS lock
//! that dies with its holder). A path that exists but is not a regular file
//! (a device, a FIFO, a directory) is never renamed over.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::error::{BadInput, WriteError};

/// `<path>.<pid>.tmp`: where this process writes a file before it is renamed into place.
#[must_use]
pub fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(format!(".{}.tmp", std::process::id()));
    path.with_file_name(name)
}

/// Refuse an output path that exists and is not a regular file (a device such
/// as `/dev/null`, a FIFO, a directory): renaming over it would replace it.
pub fn check_output_path(path: &Path) -> Result<(), BadInput> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => Err(BadInput(format!(
            "{}: exists and is not a regular file ({}); name a new file or a regular one to replace",
            path.display(),
            kind_of(&m.file_type())
        ))),
        _ => Ok(()),
    }
}

fn kind_of(t: &std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_dir() {
        "a directory"
    } else if t.is_symlink() {
        "a symbolic link"
    } else if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Write `path` atomically: `fill` writes into a buffered temp file, which is
/// flushed, synced and renamed over `path`. On any error the temp file is
/// removed. A `path` that is not a regular file is refused, never replaced.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), WriteError> {
    let tmp = tmp_path(path);
    let wrap = |error| WriteError { path: path.to_path_buf(), error };
    check_output_path(path).map_err(|e| wrap(std::io::Error::new(std::io::ErrorKind::InvalidInput, e.0)))?;
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        fill(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(wrap)
}

/// [`write_atomic`] of a byte string.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// An output folder held by this run: an exclusive OS lock (flock) on
/// `<out>/.postgrasp.lock`, which holds the holder's process id. The lock dies
/// with its holder, so a run killed by SIGKILL leaves no lock behind that
/// blocks the next; the file is removed when the guard is dropped.
#[derive(Debug)]
pub struct OutDirLock {
    path: PathBuf,
    _file: File,
}

impl Drop for OutDirLock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The lock file of an output folder.
const LOCK_NAME: &str = ".postgrasp.lock";

/// Take the lock of `out` (see [`OutDirLock`]). Another live run holding it is
/// a [`BadInput`] naming that run's process id.
fn lock_out_dir(out: &Path) -> Result<OutDirLock, BadInput> {
    use std::os::unix::fs::MetadataExt;
    let path = out.join(LOCK_NAME);
    let cannot = |e: std::io::Error| BadInput(format!("cannot lock output directory {}: {e}", out.display()));
    // A holder that finishes removes the file between our open and our lock:
    // then the locked inode is no longer the path's, and we try again (bounded).
    for _ in 0..8 {
        let mut file = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(cannot)?;
        // Fully qualified: std's own `File::try_lock` (Rust 1.89) is newer than the crate's rust-version.
        let locked = match fs4::FileExt::try_lock(&file) {
            Ok(()) => true,
            Err(fs4::TryLockError::WouldBlock) => false,
            Err(fs4::TryLockError::Error(e)) => return Err(cannot(e)),
        };
        if !locked {
            let mut holder = String::new();
            let _ = std::io::Read::read_to_string(&mut file, &mut holder);
            let holder = holder.trim();
            return Err(BadInput(format!(
                "output directory {} is in use by another postgrasp run ({}); give another --out or wait for it",
                out.display(),
                if holder.is_empty() { "process id unknown".to_string() } else { format!("process {holder}") }
            )));
        }
        let same = match (file.metadata(), std::fs::metadata(&path)) {
            (Ok(a), Ok(b)) => a.ino() == b.ino() && a.dev() == b.dev(),
            _ => false,
        };
        if same {
            file.set_len(0).map_err(cannot)?;
            file.write_all(std::process::id().to_string().as_bytes()).map_err(cannot)?;
            return Ok(OutDirLock { path, _file: file });
        }
    }
    Err(BadInput(format!("cannot lock output directory {}: its lock file keeps changing", out.display())))
}

/// Create `out` and its subdirectories `subs`, check that they are writable
/// (a probe file) and take the folder's lock, before any work is done. Hold
/// the returned guard until every output is written.
pub fn prepare_out_dir(out: &Path, subs: &[&str]) -> Result<OutDirLock, BadInput> {
    for sub in std::iter::once(&"").chain(subs) {
        std::fs::create_dir_all(out.join(sub))
            .map_err(|e| BadInput(format!("cannot create output directory {}: {e}", out.join(sub).display())))?;
    }
    let lock = lock_out_dir(out)?;
    let probe =
        out.join(subs.first().copied().unwrap_or("")).join(format!(".postgrasp-write-test.{}", std::process::id()));
    std::fs::write(&probe, b"")
        .map_err(|e| BadInput(format!("output directory {} is not writable: {e}", out.display())))?;
    let _ = std::fs::remove_file(probe);
    Ok(lock)
}
