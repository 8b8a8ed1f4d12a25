//! The plotting set-up shared by `landslide` and the benchmark suite: the DejaVu Sans font
//! bundled in `assets/` (from Debian's `fonts-dejavu-core`, a free licence that allows
//! redistribution), registered once as plotters' `"sans-serif"`.
//!
//! Plotters is declared once, in the workspace manifest, with `default-features = false` and
//! the `ab_glyph` text backend: if any crate enabled the default features, the `ttf` backend
//! would win silently and need fontconfig. `ab_glyph` has no font until one is registered, so
//! every drawing function calls [`register_font`] first.

use plotters::chart::{ChartContext, SeriesLabelPosition};
use plotters::coord::CoordTranslate;
use plotters::prelude::DrawingBackend;
use plotters::style::{Color, FontStyle, RGBColor, BLACK, WHITE};
use std::sync::OnceLock;

/// Categorical colours for curves that are told apart by name (Tableau 10, reordered so the
/// first two are the blue and red the comparison plots give SPH and MPM).
pub const CATEGORICAL: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The `k`-th categorical colour, cycling after ten.
pub fn categorical(k: usize) -> RGBColor {
    CATEGORICAL[k % CATEGORICAL.len()]
}

/// The hue of a method ("sph" blue, "mpm" red, anything else green), as [`CATEGORICAL`] orders them.
pub fn method_colour(method: &str) -> RGBColor {
    match method {
        "sph" => CATEGORICAL[0],
        "mpm" => CATEGORICAL[1],
        _ => CATEGORICAL[2],
    }
}

/// DejaVu Sans (Book), the TTF file itself.
pub static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The bundled font could not be parsed by plotters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error("the bundled font could not be loaded")]
pub struct FontError;

/// So a drawing function returning `Result<_, String>` can write `register_font()?`.
impl From<FontError> for String {
    fn from(e: FontError) -> Self {
        e.to_string()
    }
}

/// Register the bundled font as `"sans-serif"` (normal style). The first call registers it;
/// every later call returns the first call's result without registering again.
pub fn register_font() -> Result<(), FontError> {
    static RESULT: OnceLock<Result<(), FontError>> = OnceLock::new();
    *RESULT.get_or_init(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, FONT).map_err(|_| FontError)
    })
}

/// Draw the chart's legend the one way every figure of the project does: 15 px labels in a
/// framed, 80 % opaque white box at `position`.
pub fn draw_legend<'a, DB: DrawingBackend + 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .label_font(("sans-serif", 15))
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .position(position)
        .draw()
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use plotters::prelude::*;

    /// The font registers, registering twice is harmless, and text drawn with it puts ink
    /// on a white bitmap (without a registered font plotters cannot lay the text out).
    #[test]
    fn registered_font_draws_text() {
        assert_eq!(register_font(), Ok(()));
        assert_eq!(register_font(), Ok(()));
        let (w, h) = (120u32, 40u32);
        let mut pixels = vec![255u8; (w * h * 3) as usize];
        {
            let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
            root.draw(&Text::new("Runout", (5, 5), ("sans-serif", 24).into_font()))
                .unwrap();
            root.present().unwrap();
        }
        let ink = pixels.chunks(3).filter(|p| p[0] < 128).count();
        assert!(ink > 50, "{ink} dark pixels");
    }
}
