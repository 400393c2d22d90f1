//! The README's PNG copies of figures: an SVG rasterized with `resvg` and an embedded font.
//!
//! Kept here rather than in `svg-figures`, so that the published plotter has no dependency
//! beyond the standard library.

/// Why [`to_png`] failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PngError {
    /// The text is not an SVG document `usvg` accepts.
    #[error("the SVG does not parse ({0}): pass the output of `svg_figures::render`")]
    Parse(#[from] resvg::usvg::Error),
    /// The SVG has a zero or huge size.
    #[error("the SVG's size {width}×{height} px cannot be rasterized: give it a positive size")]
    Size {
        /// Width, px.
        width: f32,
        /// Height, px.
        height: f32,
    },
    /// The PNG could not be encoded.
    #[error("encoding the PNG failed: {0}")]
    Encode(String),
    /// The file could not be written.
    #[error("writing {path} failed ({source}): check that its folder exists and is writable")]
    Write {
        /// The file.
        path: std::path::PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// Rasterizes an SVG to PNG at 1 px per SVG unit with an embedded font (DejaVu Sans), so no
/// system font is needed, and writes it to `path`.
pub fn to_png(svg: &str, path: &std::path::Path) -> Result<(), PngError> {
    use resvg::{tiny_skia, usvg};
    let mut opt = usvg::Options {
        font_family: "DejaVu Sans".into(),
        ..usvg::Options::default()
    };
    let db = opt.fontdb_mut();
    db.load_font_data(dejavu::sans::regular().to_vec());
    db.set_sans_serif_family("DejaVu Sans");
    let tree = usvg::Tree::from_str(svg, &opt)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or(PngError::Size {
        width: tree.size().width(),
        height: tree.size().height(),
    })?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let png = pixmap
        .encode_png()
        .map_err(|e| PngError::Encode(e.to_string()))?;
    std::fs::write(path, png).map_err(|source| PngError::Write {
        path: path.to_owned(),
        source,
    })
}
