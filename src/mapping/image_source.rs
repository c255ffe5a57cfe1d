//! Image source: a greyscale (or colour → luma) raster mapped onto a rectangle in mm.
//!
//! Conventions a caller must know:
//! - **Value**: ρ = grey value / max (white = 1 = full material); [`ImageOptions::invert`] gives
//!   ρ = 1 − grey (black = full material).
//! - **Colour → grey**: Rec. 709 luma weights [`LUMA_WEIGHTS`] (0.2126 R + 0.7152 G + 0.0722 B)
//!   applied directly to the stored (gamma-encoded, *not* linearised) channel values.
//! - **Alpha**: ignored by default; [`Alpha::OverBackground`] composites the grey value over a
//!   background grey b: g' = a·g + (1 − a)·b (a = alpha / max), before any inversion.
//! - **Placement**: the image covers `rect` exactly; pixel (column i, row j) of a W × H image is
//!   the cell `[min.x + i·w/W, min.x + (i+1)·w/W] × [max.y − (j+1)·h/H, max.y − j·h/H]`, so row 0
//!   is at the top (max y). Its value sits at the cell centre.
//! - **Interpolation**: bilinear between pixel centres; within half a pixel of the rectangle's
//!   edge the edge pixels are held constant.
//! - **Outside the rectangle** ([`Outside`]): clamp to the nearest edge value (default), or a
//!   fixed fill ρ (not inverted). A NaN query point reads as the fill value, or 0 when clamping.
//! - **Precision**: values are stored as 16-bit (g·65535, rounded), so 8- and 16-bit grey images
//!   are reproduced exactly (v/255 = 257·v/65535); colour luma and alpha composites are within
//!   2⁻¹⁷ of the exact value.
//! - **Limits**: at most [`MAX_IMAGE_PIXELS`] (2²⁸) pixels; decoding may allocate at most
//!   [`MAX_DECODE_BYTES`]. Formats: PNG, JPEG, TIFF, recognised from the content (not the file
//!   name), 8 or 16 bits per channel (32-bit float TIFF is clamped to [0, 1]).

use crate::error::{check_finite, check_positive, check_range, Error, Result};
use crate::mapping::DensityMap;
use crate::shape::Aabb;
use glam::DVec2;
use image::{DynamicImage, ImageDecoder, ImageFormat, ImageReader, Limits};
use std::io::Cursor;
use std::path::Path;

/// Most pixels (width × height) an image source accepts.
pub const MAX_IMAGE_PIXELS: u64 = 1 << 28;
/// Most bytes the decoder may allocate (enough for 2²⁸ RGBA 16-bit pixels).
pub const MAX_DECODE_BYTES: u64 = 8 * MAX_IMAGE_PIXELS;
/// Rec. 709 luma weights for (R, G, B), applied to stored (non-linearised) values.
pub const LUMA_WEIGHTS: [f64; 3] = [0.2126, 0.7152, 0.0722];

/// Label used in errors for images decoded from memory.
pub const MEMORY_LABEL: &str = "<memory>";

/// An axis-aligned rectangle in mm: corner `min`, extent `width_mm × height_mm` (both > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub min: DVec2,
    pub width_mm: f64,
    pub height_mm: f64,
}

impl Rect {
    pub fn new(min: DVec2, width_mm: f64, height_mm: f64) -> Self {
        Rect { min, width_mm, height_mm }
    }
    /// The rectangle spanning a box.
    pub fn from_aabb(b: Aabb) -> Self {
        Rect { min: b.min, width_mm: b.max.x - b.min.x, height_mm: b.max.y - b.min.y }
    }
    /// Corner opposite `min`, mm.
    pub fn max(&self) -> DVec2 {
        self.min + DVec2::new(self.width_mm, self.height_mm)
    }
    /// Is `p` in the closed rectangle?
    pub fn contains(&self, p: DVec2) -> bool {
        let m = self.max();
        p.x >= self.min.x && p.x <= m.x && p.y >= self.min.y && p.y <= m.y
    }
    /// Finite corner and finite, strictly positive size; errors name `argument.min.x` etc.
    pub fn validate(&self, argument: &str) -> Result<()> {
        check_finite(format_args!("{argument}.min.x"), self.min.x)?;
        check_finite(format_args!("{argument}.min.y"), self.min.y)?;
        check_positive(&format!("{argument}.width_mm"), self.width_mm)?;
        check_positive(&format!("{argument}.height_mm"), self.height_mm)?;
        let m = self.max();
        check_finite(format_args!("{argument}.min.x + width_mm"), m.x)?;
        check_finite(format_args!("{argument}.min.y + height_mm"), m.y)?;
        Ok(())
    }
}

/// What ρ is outside the image rectangle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Outside {
    /// The value at the nearest point of the rectangle (edge pixels extend outward).
    #[default]
    ClampToEdge,
    /// This ρ in [0, 1] (used as is, not inverted).
    Fill(f64),
}

/// How an alpha channel is used.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Alpha {
    /// Alpha is dropped; only the colour/grey channels count.
    #[default]
    Ignore,
    /// Composite over this background grey in [0, 1]: g' = a·g + (1 − a)·b.
    OverBackground(f64),
}

/// Options of an [`ImageSource`]; `Default` = no inversion, clamp to edge, ignore alpha.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImageOptions {
    /// ρ = 1 − grey instead of grey.
    pub invert: bool,
    pub outside: Outside,
    pub alpha: Alpha,
}

impl ImageOptions {
    pub fn with_invert(mut self, invert: bool) -> Self {
        self.invert = invert;
        self
    }
    pub fn with_outside(mut self, outside: Outside) -> Self {
        self.outside = outside;
        self
    }
    pub fn with_alpha(mut self, alpha: Alpha) -> Self {
        self.alpha = alpha;
        self
    }
    /// Fill and background values in [0, 1].
    pub fn validate(&self) -> Result<()> {
        if let Outside::Fill(f) = self.outside {
            check_range("outside fill", f, 0.0, 1.0)?;
        }
        if let Alpha::OverBackground(b) = self.alpha {
            check_range("alpha background", b, 0.0, 1.0)?;
        }
        Ok(())
    }
}

/// A raster density map. See the module documentation for every convention.
#[derive(Clone)]
pub struct ImageSource {
    width: u32,
    height: u32,
    /// Row-major, row 0 at the top; grey · 65535.
    grey: Vec<u16>,
    rect: Rect,
    options: ImageOptions,
    /// Pixels per mm along x and y.
    px_per_mm: DVec2,
}

impl std::fmt::Debug for ImageSource {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ImageSource")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("rect", &self.rect)
            .field("options", &self.options)
            .finish()
    }
}

impl ImageSource {
    /// Loads a PNG, JPEG or TIFF file and maps it onto `rect` (mm).
    ///
    /// Errors: `Io` (with the path) when the file cannot be read; `Format` (with the path) when
    /// it is empty, truncated, corrupt, of another format, zero-size or over [`MAX_IMAGE_PIXELS`].
    pub fn open(path: impl AsRef<Path>, rect: Rect, options: ImageOptions) -> Result<Self> {
        let path = path.as_ref();
        let label = path.display().to_string();
        rect.validate("rect")?;
        options.validate()?;
        let bytes = std::fs::read(path).map_err(|e| Error::io(&label, e))?;
        Self::decode(&bytes, &label, rect, options)
    }

    /// Like [`ImageSource::open`] for an encoded file already in memory; errors name
    /// [`MEMORY_LABEL`] as the path.
    pub fn from_bytes(bytes: &[u8], rect: Rect, options: ImageOptions) -> Result<Self> {
        rect.validate("rect")?;
        options.validate()?;
        Self::decode(bytes, MEMORY_LABEL, rect, options)
    }

    /// From a raw 8-bit grey buffer: `pixels` row-major, `width × height` values, row 0 at the top.
    pub fn from_gray8(width: u32, height: u32, pixels: &[u8], rect: Rect, options: ImageOptions) -> Result<Self> {
        check_raw_size(width, height, pixels.len())?;
        Self::from_grey16_vec(width, height, pixels.iter().map(|&v| v as u16 * 257).collect(), rect, options)
    }

    /// From a raw 16-bit grey buffer: `pixels` row-major, `width × height` values, row 0 at the top.
    pub fn from_gray16(width: u32, height: u32, pixels: &[u16], rect: Rect, options: ImageOptions) -> Result<Self> {
        check_raw_size(width, height, pixels.len())?;
        Self::from_grey16_vec(width, height, pixels.to_vec(), rect, options)
    }

    fn from_grey16_vec(width: u32, height: u32, grey: Vec<u16>, rect: Rect, options: ImageOptions) -> Result<Self> {
        rect.validate("rect")?;
        options.validate()?;
        let px_per_mm = DVec2::new(width as f64 / rect.width_mm, height as f64 / rect.height_mm);
        Ok(ImageSource { width, height, grey, rect, options, px_per_mm })
    }

    fn decode(bytes: &[u8], label: &str, rect: Rect, options: ImageOptions) -> Result<Self> {
        let (w, h, grey) = decode_grey16(bytes, label, options.alpha)?;
        Self::from_grey16_vec(w, h, grey, rect, options)
    }

    /// Image width, pixels.
    pub fn width(&self) -> u32 {
        self.width
    }
    /// Image height, pixels.
    pub fn height(&self) -> u32 {
        self.height
    }
    /// The rectangle (mm) the image covers.
    pub fn rect(&self) -> Rect {
        self.rect
    }
    pub fn options(&self) -> ImageOptions {
        self.options
    }
    /// Stored grey value in [0, 1] of pixel (column, row), before inversion; `None` outside.
    pub fn pixel(&self, column: u32, row: u32) -> Option<f64> {
        (column < self.width && row < self.height).then(|| self.grey[row as usize * self.width as usize + column as usize] as f64 / 65535.0)
    }
    /// Centre of pixel (column, row), mm.
    pub fn pixel_center(&self, column: u32, row: u32) -> DVec2 {
        DVec2::new(self.rect.min.x + (column as f64 + 0.5) / self.px_per_mm.x, self.rect.max().y - (row as f64 + 0.5) / self.px_per_mm.y)
    }

    /// Bilinear grey value (before inversion) at continuous pixel coordinates, clamped.
    fn bilinear(&self, u: f64, v: f64) -> f64 {
        let (w, h) = (self.width as usize, self.height as usize);
        let u = u.clamp(0.0, (w - 1) as f64);
        let v = v.clamp(0.0, (h - 1) as f64);
        let i0 = (u.floor() as usize).min(w.saturating_sub(2));
        let j0 = (v.floor() as usize).min(h.saturating_sub(2));
        let i1 = (i0 + 1).min(w - 1);
        let j1 = (j0 + 1).min(h - 1);
        let (fx, fy) = (u - i0 as f64, v - j0 as f64);
        let g = |i: usize, j: usize| self.grey[j * w + i] as f64 / 65535.0;
        // (1 − t)·a + t·b is exact at t = 0 and t = 1, so pixel centres return stored values.
        let lerp = |a: f64, b: f64, t: f64| (1.0 - t) * a + t * b;
        lerp(lerp(g(i0, j0), g(i1, j0), fx), lerp(g(i0, j1), g(i1, j1), fx), fy)
    }
}

impl DensityMap for ImageSource {
    fn density(&self, p: DVec2) -> f64 {
        if p.is_nan() {
            return if let Outside::Fill(f) = self.options.outside { f } else { 0.0 };
        }
        if let Outside::Fill(f) = self.options.outside {
            if !self.rect.contains(p) {
                return f;
            }
        }
        let u = (p.x - self.rect.min.x) * self.px_per_mm.x - 0.5;
        let v = (self.rect.max().y - p.y) * self.px_per_mm.y - 0.5;
        let g = self.bilinear(u, v).clamp(0.0, 1.0);
        if self.options.invert {
            1.0 - g
        } else {
            g
        }
    }
}

/// Decodes a PNG, JPEG or TIFF file held in memory into 16-bit grey (the conventions of the
/// module documentation: Rec. 709 luma on stored values, `alpha` applied, g·65535 rounded).
/// Returns (width, height, row-major values, row 0 at the top). Errors are `Format` naming
/// `label` as the path: empty, unrecognised or unsupported format, corrupt, zero-size, or over
/// [`MAX_IMAGE_PIXELS`] / [`MAX_DECODE_BYTES`]. Shared with the dissociation metric.
pub(crate) fn decode_grey16(bytes: &[u8], label: &str, alpha: Alpha) -> Result<(u32, u32, Vec<u16>)> {
    let fmt = |e: image::ImageError| Error::format(label, format!("cannot decode image: {e}"));
    if bytes.is_empty() {
        return Err(Error::format(label, "file is empty"));
    }
    let mut reader = ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| Error::format(label, e.to_string()))?;
    match reader.format() {
        Some(ImageFormat::Png | ImageFormat::Jpeg | ImageFormat::Tiff) => {}
        Some(f) => {
            return Err(Error::format(label, format!("unsupported image format {f:?} (supported: PNG, JPEG, TIFF)")));
        }
        None => return Err(Error::format(label, "not a recognised image (supported: PNG, JPEG, TIFF)")),
    }
    let mut limits = Limits::default();
    limits.max_alloc = Some(MAX_DECODE_BYTES);
    reader.limits(limits);
    let decoder = reader.into_decoder().map_err(fmt)?;
    let (w, h) = decoder.dimensions();
    if w == 0 || h == 0 {
        return Err(Error::format(label, format!("zero-size image ({w} × {h} px)")));
    }
    if w as u64 * h as u64 > MAX_IMAGE_PIXELS {
        return Err(Error::format(label, format!("image of {w} × {h} px exceeds the limit of {MAX_IMAGE_PIXELS} pixels")));
    }
    let img = DynamicImage::from_decoder(decoder).map_err(fmt)?;
    let (w, h) = (img.width(), img.height());
    let grey = to_grey16(img, alpha);
    if grey.len() as u64 != w as u64 * h as u64 {
        return Err(Error::Internal(format!("decoded {} pixels for a {w} × {h} image", grey.len())));
    }
    Ok((w, h, grey))
}

fn check_raw_size(width: u32, height: u32, len: usize) -> Result<()> {
    if width == 0 {
        return Err(Error::invalid("width", "image width must be > 0, got 0"));
    }
    if height == 0 {
        return Err(Error::invalid("height", "image height must be > 0, got 0"));
    }
    let n = width as u64 * height as u64;
    if n > MAX_IMAGE_PIXELS {
        return Err(Error::out_of_range("width × height", n as f64, 1.0, MAX_IMAGE_PIXELS as f64));
    }
    if len as u64 != n {
        return Err(Error::invalid("pixels", format!("expected width × height = {width} × {height} = {n} values, got {len}")));
    }
    Ok(())
}

/// g ∈ [0, 1] → round(g · 65535); NaN → 0.
fn quantise(g: f64) -> u16 {
    if g.is_nan() {
        0
    } else {
        (g.clamp(0.0, 1.0) * 65535.0).round() as u16
    }
}

/// Interleaved samples → 16-bit grey. `colour`: channels start with R, G, B (else one grey);
/// `alpha`: the last channel is alpha. Shared with the dissociation metric's raw buffers.
pub(crate) fn convert<T: Copy + Into<f64>>(raw: &[T], scale: f64, colour: bool, has_alpha: bool, alpha: Alpha) -> Vec<u16> {
    let channels = if colour { 3 } else { 1 } + has_alpha as usize;
    raw.chunks_exact(channels)
        .map(|px| {
            let c = |k: usize| px[k].into() * scale;
            let g = if colour { LUMA_WEIGHTS[0] * c(0) + LUMA_WEIGHTS[1] * c(1) + LUMA_WEIGHTS[2] * c(2) } else { c(0) };
            let g = match (has_alpha, alpha) {
                (true, Alpha::OverBackground(b)) => {
                    let a = c(channels - 1).clamp(0.0, 1.0);
                    a * g + (1.0 - a) * b
                }
                _ => g,
            };
            quantise(g)
        })
        .collect()
}

fn to_grey16(img: DynamicImage, alpha: Alpha) -> Vec<u16> {
    const S8: f64 = 1.0 / 255.0;
    const S16: f64 = 1.0 / 65535.0;
    match img {
        DynamicImage::ImageLuma8(b) => b.into_raw().into_iter().map(|v| v as u16 * 257).collect(),
        DynamicImage::ImageLuma16(b) => b.into_raw(),
        DynamicImage::ImageLumaA8(b) => convert(b.as_raw(), S8, false, true, alpha),
        DynamicImage::ImageRgb8(b) => convert(b.as_raw(), S8, true, false, alpha),
        DynamicImage::ImageRgba8(b) => convert(b.as_raw(), S8, true, true, alpha),
        DynamicImage::ImageLumaA16(b) => convert(b.as_raw(), S16, false, true, alpha),
        DynamicImage::ImageRgb16(b) => convert(b.as_raw(), S16, true, false, alpha),
        DynamicImage::ImageRgba16(b) => convert(b.as_raw(), S16, true, true, alpha),
        DynamicImage::ImageRgb32F(b) => convert(b.as_raw(), 1.0, true, false, alpha),
        other => convert(other.to_rgba32f().as_raw(), 1.0, true, true, alpha),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> DVec2 {
        DVec2::new(x, y)
    }

    /// 3 × 2 image on a 3 × 2 mm rectangle at (10, 20): pixel centres at x = 10.5, 11.5, 12.5 and
    /// y = 21.5 (row 0), 20.5 (row 1).
    fn sample(options: ImageOptions) -> ImageSource {
        ImageSource::from_gray8(3, 2, &[0, 51, 255, 102, 153, 204], Rect::new(v(10.0, 20.0), 3.0, 2.0), options).unwrap()
    }

    #[test]
    fn raw_buffer_centres_bilinear_and_outside() {
        let s = sample(ImageOptions::default());
        let px = [[0.0, 51.0, 255.0], [102.0, 153.0, 204.0]];
        for (row, vals) in px.iter().enumerate() {
            for (col, &val) in vals.iter().enumerate() {
                let c = s.pixel_center(col as u32, row as u32);
                assert_eq!(c, v(10.5 + col as f64, 21.5 - row as f64));
                assert_eq!(s.density(c), val / 255.0, "centre ({col}, {row})");
                assert_eq!(s.pixel(col as u32, row as u32), Some(val / 255.0));
            }
        }
        assert_eq!(s.pixel(3, 0), None);
        // Midpoints between centres.
        assert!((s.density(v(11.0, 21.5)) - 25.5 / 255.0).abs() < 1e-15);
        assert!((s.density(v(10.5, 21.0)) - 51.0 / 255.0).abs() < 1e-15);
        assert!((s.density(v(11.0, 21.0)) - (0.0 + 51.0 + 102.0 + 153.0) / 4.0 / 255.0).abs() < 1e-15);
        assert!((s.density(v(12.0, 20.75)) - (0.25 * (51.0 + 255.0) / 2.0 + 0.75 * (153.0 + 204.0) / 2.0) / 255.0).abs() < 1e-15);
        // Half-pixel border and outside: clamp to edge.
        assert_eq!(s.density(v(10.1, 21.9)), 0.0);
        assert_eq!(s.density(v(12.9, 20.1)), 204.0 / 255.0);
        assert_eq!(s.density(v(-100.0, 21.5)), 0.0);
        assert_eq!(s.density(v(100.0, 21.5)), 1.0);
        assert_eq!(s.density(v(12.5, -50.0)), 204.0 / 255.0);
        assert_eq!(s.density(v(f64::NAN, 0.0)), 0.0);
        // Fill outside; the closed rectangle is inside.
        let s = sample(ImageOptions::default().with_outside(Outside::Fill(0.3)));
        assert_eq!(s.density(v(9.99, 21.5)), 0.3);
        assert_eq!(s.density(v(11.5, 22.01)), 0.3);
        assert_eq!(s.density(v(10.0, 22.0)), 0.0);
        assert_eq!(s.density(v(f64::NAN, 0.0)), 0.3);
        // Invert.
        let s = sample(ImageOptions::default().with_invert(true));
        assert_eq!(s.density(v(11.5, 21.5)), 1.0 - 51.0 / 255.0);
        assert!((s.density(v(11.0, 21.5)) - (1.0 - 25.5 / 255.0)).abs() < 1e-15);
    }

    #[test]
    fn raw_16_bit_and_single_pixel() {
        let s = ImageSource::from_gray16(2, 1, &[1000, 65535], Rect::new(v(0.0, 0.0), 4.0, 1.0), ImageOptions::default()).unwrap();
        assert_eq!(s.density(v(1.0, 0.5)), 1000.0 / 65535.0);
        assert!((s.density(v(2.0, 0.5)) - (1000.0 + 65535.0) / 2.0 / 65535.0).abs() < 1e-15);
        assert_eq!(s.density(v(3.0, 0.5)), 1.0);
        let one = ImageSource::from_gray16(1, 1, &[30000], Rect::new(v(0.0, 0.0), 1.0, 1.0), ImageOptions::default()).unwrap();
        assert_eq!(one.density(v(0.2, 0.9)), 30000.0 / 65535.0);
        assert_eq!(one.density(v(7.0, -3.0)), 30000.0 / 65535.0);
    }

    #[test]
    fn raw_buffer_errors() {
        let r = Rect::new(v(0.0, 0.0), 1.0, 1.0);
        let o = ImageOptions::default();
        assert!(ImageSource::from_gray8(0, 1, &[], r, o).unwrap_err().to_string().contains("width"));
        assert!(ImageSource::from_gray8(1, 0, &[], r, o).unwrap_err().to_string().contains("height"));
        assert!(ImageSource::from_gray8(2, 2, &[1, 2, 3], r, o).unwrap_err().to_string().contains("got 3"));
        let e = ImageSource::from_gray16(1 << 15, 1 << 14, &[], r, o).unwrap_err();
        assert!(matches!(e, Error::OutOfRange { .. }), "{e}");
        let bad = |r: Rect| ImageSource::from_gray8(1, 1, &[0], r, o).unwrap_err().to_string();
        assert!(bad(Rect::new(v(f64::NAN, 0.0), 1.0, 1.0)).contains("rect.min.x"));
        assert!(bad(Rect::new(v(0.0, 0.0), 0.0, 1.0)).contains("rect.width_mm"));
        assert!(bad(Rect::new(v(0.0, 0.0), 1.0, -2.0)).contains("rect.height_mm"));
        assert!(bad(Rect::new(v(0.0, 0.0), 1.0, f64::INFINITY)).contains("rect.height_mm"));
        let e = ImageSource::from_gray8(1, 1, &[0], r, o.with_outside(Outside::Fill(2.0))).unwrap_err();
        assert!(e.to_string().contains("outside fill"), "{e}");
        let e = ImageSource::from_gray8(1, 1, &[0], r, o.with_alpha(Alpha::OverBackground(f64::NAN))).unwrap_err();
        assert!(e.to_string().contains("alpha background"), "{e}");
    }

    #[test]
    fn conversion_weights_and_alpha() {
        let rgb: [u8; 6] = [255, 0, 0, 10, 200, 30];
        let g = convert(&rgb, 1.0 / 255.0, true, false, Alpha::Ignore);
        assert_eq!(g[0], (0.2126f64 * 65535.0).round() as u16);
        assert_eq!(g[1], ((0.2126 * 10.0 + 0.7152 * 200.0 + 0.0722 * 30.0) / 255.0 * 65535.0f64).round() as u16);
        let la: [u16; 4] = [65535, 0, 65535, 32768];
        let g = convert(&la, 1.0 / 65535.0, false, true, Alpha::OverBackground(0.0));
        assert_eq!(g, vec![0, quantise(32768.0 / 65535.0)]);
        let g = convert(&la, 1.0 / 65535.0, false, true, Alpha::Ignore);
        assert_eq!(g, vec![65535, 65535]);
        assert_eq!(quantise(f64::NAN), 0);
        assert_eq!(quantise(7.0), 65535);
    }
}
