//! Text in PNGs without gaps inside words and numbers.
//!
//! plotters 0.3.7 rasterises each glyph of its `ab_glyph` fonts at the pen position without the
//! glyph's left side bearing, so narrow glyphs with a wide bearing (`1`, `i`, `l`) are drawn too
//! far left and a gap opens after them: "11 2.00", "excitati on". [`GlyphText`] wraps a bitmap
//! backend and draws text itself — the same layout box, anchors, rotation and colour as
//! plotters, with each glyph outlined at its exact (sub-pixel) pen position — and leaves every
//! other shape to the backend it wraps.

use ab_glyph::{Font, FontRef, ScaleFont, point};
use plotters_backend::text_anchor::{HPos, VPos};
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingBackend, DrawingErrorKind,
};

/// A backend that draws text with the embedded font, glyph by glyph at its true position.
pub struct GlyphText<B> {
    inner: B,
    font: FontRef<'static>,
}

impl<B> GlyphText<B> {
    /// Wraps `inner`; all text is drawn with `font_bytes` (a TrueType or OpenType font).
    pub fn new(inner: B, font_bytes: &'static [u8]) -> Self {
        GlyphText {
            inner,
            font: FontRef::try_from_slice(font_bytes).expect("the embedded font is valid"),
        }
    }
}

/// Calls `draw(x, y, coverage)` for every covered pixel of `text` at `size` px, laid out from
/// pen position 0 with kerning; `y` as plotters places it (the baseline half the size down).
fn glyph_pixels<E>(
    font: &FontRef<'static>,
    size: f32,
    text: &str,
    mut draw: impl FnMut(i32, i32, f32) -> Result<(), E>,
) -> Result<(), E> {
    let scaled = font.as_scaled(size);
    let mut pen = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = scaled.glyph_id(c);
        if let Some(p) = prev {
            pen += scaled.kern(p, id);
        }
        prev = Some(id);
        let mut glyph = scaled.scaled_glyph(c);
        glyph.position = point(pen, 0.0);
        if let Some(outline) = scaled.outline_glyph(glyph) {
            let b = outline.px_bounds();
            let (x0, y0) = (b.min.x as i32, (size / 2.0 + b.min.y) as i32);
            let mut result = Ok(());
            outline.draw(|x, y, a| {
                if result.is_ok() && a > 0.0 {
                    result = draw(x0 + x as i32, y0 + y as i32, a);
                }
            });
            result?;
        }
        pen += scaled.h_advance(id);
    }
    Ok(())
}

impl<B: DrawingBackend> DrawingBackend for GlyphText<B> {
    type ErrorType = B::ErrorType;

    fn get_size(&self) -> (u32, u32) {
        self.inner.get_size()
    }
    fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.ensure_prepared()
    }
    fn present(&mut self) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.present()
    }
    fn draw_pixel(
        &mut self,
        point: BackendCoord,
        color: BackendColor,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_pixel(point, color)
    }
    fn draw_line<S: BackendStyle>(
        &mut self,
        from: BackendCoord,
        to: BackendCoord,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_line(from, to, style)
    }
    fn draw_rect<S: BackendStyle>(
        &mut self,
        upper_left: BackendCoord,
        bottom_right: BackendCoord,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_rect(upper_left, bottom_right, style, fill)
    }
    fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        path: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_path(path, style)
    }
    fn draw_circle<S: BackendStyle>(
        &mut self,
        center: BackendCoord,
        radius: u32,
        style: &S,
        fill: bool,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.draw_circle(center, radius, style, fill)
    }
    fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
        &mut self,
        vert: I,
        style: &S,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.fill_polygon(vert, style)
    }
    fn blit_bitmap(
        &mut self,
        pos: BackendCoord,
        size: (u32, u32),
        src: &[u8],
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        self.inner.blit_bitmap(pos, size, src)
    }
    fn estimate_text_size<S: BackendTextStyle>(
        &self,
        text: &str,
        style: &S,
    ) -> Result<(u32, u32), DrawingErrorKind<B::ErrorType>> {
        self.inner.estimate_text_size(text, style)
    }

    /// As plotters' own `draw_text` (layout box, anchor, rotation, clipping, colour times
    /// coverage), with the glyphs placed by [`glyph_pixels`].
    fn draw_text<S: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &S,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<B::ErrorType>> {
        let color = style.color();
        if color.alpha == 0.0 {
            return Ok(());
        }
        let ((min_x, min_y), (max_x, max_y)) = style
            .layout_box(text)
            .map_err(|e| DrawingErrorKind::FontError(Box::new(e)))?;
        let (width, height) = (max_x - min_x, max_y - min_y);
        let dx = match style.anchor().h_pos {
            HPos::Left => 0,
            HPos::Right => -width,
            HPos::Center => -width / 2,
        };
        let dy = match style.anchor().v_pos {
            VPos::Top => 0,
            VPos::Center => -height / 2,
            VPos::Bottom => -height,
        };
        let trans = style.transform();
        let (w, h) = self.inner.get_size();
        let font = self.font.clone();
        let inner = &mut self.inner;
        glyph_pixels(&font, style.size() as f32, text, |x, y, a| {
            let (x, y) = trans.transform(x + dx - min_x, y + dy - min_y);
            let (x, y) = (pos.0 + x, pos.1 + y);
            if x >= 0 && x < w as i32 && y >= 0 && y < h as i32 {
                let c = BackendColor {
                    alpha: color.alpha * a as f64,
                    rgb: color.rgb,
                };
                inner.draw_pixel((x, y), c)
            } else {
                Ok(())
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The columns of `text`'s pixels that some glyph covers.
    fn inked_columns(text: &str) -> Vec<bool> {
        let font = FontRef::try_from_slice(super::super::FONT).unwrap();
        let mut cols = vec![false; 200];
        glyph_pixels::<()>(&font, 13.0, text, |x, _, a| {
            if a > 0.25 && (0..200).contains(&x) {
                cols[x as usize] = true;
            }
            Ok(())
        })
        .unwrap();
        cols
    }

    /// The same columns as plotters' own glyph placement inks them.
    fn plotters_columns(text: &str) -> Vec<bool> {
        use plotters::style::{FontDesc, FontFamily, FontStyle};
        super::super::register_font();
        let desc = FontDesc::new(
            FontFamily::Name(super::super::FONT_FAMILY),
            13.0,
            FontStyle::Normal,
        );
        let mut cols = vec![false; 200];
        desc.draw(text, (0, 0), |x, _, a| {
            if a > 0.25 && (0..200).contains(&x) {
                cols[x as usize] = true;
            }
            Ok::<(), ()>(())
        })
        .unwrap()
        .unwrap();
        cols
    }

    /// The widest run of empty columns between the first and the last inked one.
    fn widest_gap(text: &str) -> usize {
        gap_in(&inked_columns(text))
    }

    fn gap_in(cols: &[bool]) -> usize {
        let first = cols.iter().position(|&c| c).unwrap();
        let last = cols.iter().rposition(|&c| c).unwrap();
        cols[first..=last]
            .split(|&c| c)
            .map(|run| run.len())
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn no_gap_inside_numbers_and_words() {
        // A space at 13 px is about 4 px wide; letters and digits are never that far apart.
        for text in ["112.00", "111", "excitation", "illinois", "0.3 N"] {
            let gap = widest_gap(&text.replace(' ', ""));
            assert!(gap <= 2, "`{text}` has a {gap} px gap inside it");
        }
        assert!(widest_gap("1 1") >= 3, "a real space still shows");
        // What this module works around: plotters' own placement opens a gap after the 1s.
        // (Should this fail, plotters has fixed it and GlyphText can go.)
        assert!(gap_in(&plotters_columns("112.00")) >= 3);
    }
}
