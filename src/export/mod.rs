//! Everything postgrasp writes besides recordings (the files themselves
//! through [`crate::output`]): one exporter per format ([`csv`], [`json`], [`markdown`]) and the figures
//! ([`plots`]). Exporters take results and write them; they compute nothing
//! the pipeline has not.

pub mod csv;
pub mod html;
pub mod json;
pub mod markdown;
pub mod plots;

/// Format an f64 so that it reads back to the same value (shortest round-trip form).
#[must_use]
pub fn fmt_f64(x: f64) -> String {
    format!("{x:e}")
}
