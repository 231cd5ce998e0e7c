//! Everything postgrasp writes besides recordings: atomic files ([`atomic`]),
//! one exporter per format ([`csv`], [`json`], [`markdown`]) and the figures
//! ([`plots`]). Exporters take results and write them; they compute nothing
//! the pipeline has not.

pub mod atomic;
pub mod csv;
pub mod json;
pub mod markdown;
pub mod plots;

pub use atomic::{
    check_output_path, fmt_f64, prepare_out_dir, tmp_path, write_atomic, write_bytes, OutDirLock, WriteError,
};
