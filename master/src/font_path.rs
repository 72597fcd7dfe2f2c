//! Where the TrueType font of the plot labels is found. Also compiled into `tools/xtask`
//! (with `#[path]`), which checks for the font before it builds the master, so that both
//! look in the same places.

/// Candidates after `$COSIM_FONT`: DejaVu Sans (Debian's `fonts-dejavu-core`), Liberation
/// Sans (`fonts-liberation`), FreeSans (`fonts-freefont-ttf`).
pub const FONT_PATHS: &[&str] = &[
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/truetype/freefont/FreeSans.ttf",
];

/// The first of `$COSIM_FONT` and [`FONT_PATHS`] that is a file.
pub fn find_font() -> Option<String> {
    std::env::var("COSIM_FONT")
        .ok()
        .into_iter()
        .chain(FONT_PATHS.iter().map(|p| p.to_string()))
        .find(|p| std::path::Path::new(p).is_file())
}
