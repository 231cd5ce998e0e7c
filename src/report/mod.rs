//! Output files. Every file is written to `<name>.tmp` beside its final path
//! and renamed into place only when complete, so a failed or interrupted run
//! never leaves a half-written file under the final name.

pub mod plots;

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Error writing an output file; names the file.
#[derive(Debug, thiserror::Error)]
#[error("cannot write {path}: {error}")]
pub struct WriteError {
    pub path: PathBuf,
    pub error: std::io::Error,
}

fn tmp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".tmp");
    path.with_file_name(name)
}

/// Write `path` atomically: `fill` writes into a buffered temp file, which is
/// flushed, synced and renamed over `path`. On any error the temp file is removed.
pub fn write_atomic(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> Result<(), WriteError> {
    let tmp = tmp_path(path);
    let wrap = |error| WriteError { path: path.to_path_buf(), error };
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

/// Format an f64 so that it reads back to the same value (shortest round-trip form).
#[must_use]
pub fn fmt_f64(x: f64) -> String {
    format!("{x:e}")
}
