//! Regions of interest: which pixels of an image the metric integrates over.
//!
//! A pixel belongs to a region when its **centre** does. The region must lie inside the image
//! rectangle (1e-9 relative tolerance) and hold at least one pixel centre; otherwise the
//! measurement fails with `InvalidArgument` naming the region (`roi` or `noise_patch`) and
//! both rectangles, so a ROI given in the wrong units or frame is not silently clipped.

use crate::error::{check_finite, Error, Result};
use crate::mapping::Rect;
use crate::metric::GreyImage;
use crate::shape::TargetShape;
use glam::DVec2;
use rayon::prelude::*;

/// The region the metric integrates over (mm, in the image's frame).
#[derive(Debug, Clone, Default)]
pub enum Roi {
    /// Every pixel of the (resampled) image.
    #[default]
    Whole,
    /// An axis-aligned rectangle.
    Rect(Rect),
    /// A polygon with holes.
    Polygon(TargetShape),
    /// The sample outline eroded by `margin_mm` (≥ 0): pixel centres inside the outline at
    /// least `margin_mm` from its boundary (holes included). The outline itself dominates m on
    /// sparse grids (docs/pipeline.md §9), so measure a margin inside it.
    ErodedOutline { outline: TargetShape, margin_mm: f64 },
}

fn bounds_text(min: DVec2, max: DVec2) -> String {
    format!("[{}, {}] × [{}, {}] mm", min.x, max.x, min.y, max.y)
}

/// Fails unless `[min, max]` lies in the image rectangle.
fn check_inside(argument: &str, image: &GreyImage, min: DVec2, max: DVec2) -> Result<()> {
    let r = image.rect();
    let (imin, imax) = (r.min, r.max());
    let tol = 1e-9 * (r.width_mm.max(r.height_mm) + imin.abs().max_element().max(imax.abs().max_element()));
    if min.x < imin.x - tol || min.y < imin.y - tol || max.x > imax.x + tol || max.y > imax.y + tol {
        return Err(Error::invalid(
            argument,
            format!("region {} extends outside the image {}", bounds_text(min, max), bounds_text(imin, imax)),
        ));
    }
    Ok(())
}

/// Per-pixel membership of `pred` over the pixels whose centres lie in `[min, max]`.
fn mask_where(image: &GreyImage, min: DVec2, max: DVec2, pred: impl Fn(DVec2) -> bool + Sync) -> Vec<bool> {
    let (w, h) = (image.width() as usize, image.height() as usize);
    let mut mask = vec![false; w * h];
    mask.par_chunks_mut(w).enumerate().for_each(|(j, row)| {
        let y = image.pixel_center(0, j as u32).y;
        if y < min.y || y > max.y {
            return;
        }
        for (i, m) in row.iter_mut().enumerate() {
            let c = image.pixel_center(i as u32, j as u32);
            *m = c.x >= min.x && c.x <= max.x && pred(c);
        }
    });
    mask
}

fn check_rect(argument: &str, r: &Rect) -> Result<()> {
    r.validate(argument)
}

/// Membership mask of `roi` over `image` (row-major, like the image). `argument` names the
/// region in errors. Errors: invalid geometry, a region outside the image, no pixel centre.
pub(crate) fn roi_mask(argument: &str, image: &GreyImage, roi: &Roi) -> Result<Vec<bool>> {
    let mask = match roi {
        Roi::Whole => vec![true; image.values().len()],
        Roi::Rect(r) => {
            check_rect(argument, r)?;
            check_inside(argument, image, r.min, r.max())?;
            mask_where(image, r.min, r.max(), |_| true)
        }
        Roi::Polygon(shape) => {
            let b = shape.bbox();
            check_inside(argument, image, b.min, b.max)?;
            mask_where(image, b.min, b.max, |c| shape.contains(c))
        }
        Roi::ErodedOutline { outline, margin_mm } => {
            let margin = check_finite(format_args!("{argument}.margin_mm"), *margin_mm)?;
            if margin < 0.0 {
                return Err(Error::invalid(format!("{argument}.margin_mm"), format!("must be ≥ 0, got {margin}")));
            }
            let b = outline.bbox();
            let (min, max) = (b.min + DVec2::splat(margin), b.max - DVec2::splat(margin));
            if !(min.x <= max.x && min.y <= max.y) {
                return Err(Error::invalid(
                    format!("{argument}.margin_mm"),
                    format!("a margin of {margin} mm erodes the whole outline {}", bounds_text(b.min, b.max)),
                ));
            }
            check_inside(argument, image, min, max)?;
            mask_where(image, min, max, |c| outline.signed_distance(c) <= -margin)
        }
    };
    if !mask.iter().any(|&m| m) {
        let r = image.rect();
        return Err(Error::invalid(
            argument,
            format!("region holds no pixel centre of the image {} at {} mm/px", bounds_text(r.min, r.max()), image.mm_per_px()),
        ));
    }
    Ok(mask)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image() -> GreyImage {
        GreyImage::from_values(10, 10, vec![0.0; 100], 1.0).unwrap()
    }

    #[test]
    fn masks_count_pixel_centres() {
        let img = image();
        let n = |roi: &Roi| roi_mask("roi", &img, roi).unwrap().iter().filter(|&&m| m).count();
        assert_eq!(n(&Roi::Whole), 100);
        assert_eq!(n(&Roi::Rect(Rect::new(DVec2::new(2.0, 3.0), 4.0, 2.0))), 8);
        let tri = TargetShape::new(&[DVec2::ZERO, DVec2::new(9.8, 0.0), DVec2::new(0.0, 9.8)], &[]).unwrap();
        assert_eq!(n(&Roi::Polygon(tri)), 45);
        let sq = TargetShape::square(10.0).unwrap();
        assert_eq!(n(&Roi::ErodedOutline { outline: sq.clone(), margin_mm: 0.0 }), 100);
        assert_eq!(n(&Roi::ErodedOutline { outline: sq.clone(), margin_mm: 2.0 }), 36);
        // Row 0 is the top: a rectangle in the upper half selects the first rows.
        let m = roi_mask("roi", &img, &Roi::Rect(Rect::new(DVec2::new(0.0, 9.0), 10.0, 1.0))).unwrap();
        assert!(m[..10].iter().all(|&v| v) && !m[10..].iter().any(|&v| v));
    }

    #[test]
    fn regions_outside_or_empty_are_errors() {
        let img = image();
        let e = |roi: Roi| roi_mask("roi", &img, &roi).unwrap_err().to_string();
        assert!(e(Roi::Rect(Rect::new(DVec2::new(5.0, 5.0), 6.0, 1.0))).contains("outside the image"));
        assert!(e(Roi::Rect(Rect::new(DVec2::new(2.1, 2.1), 0.2, 0.2))).contains("no pixel centre"));
        assert!(e(Roi::Rect(Rect::new(DVec2::new(f64::NAN, 2.1), 0.2, 0.2))).contains("roi.min.x"));
        let sq = TargetShape::square(10.0).unwrap();
        assert!(e(Roi::ErodedOutline { outline: sq.clone(), margin_mm: -1.0 }).contains("roi.margin_mm"));
        assert!(e(Roi::ErodedOutline { outline: sq.clone(), margin_mm: 6.0 }).contains("erodes the whole outline"));
        let big = TargetShape::square(20.0).unwrap();
        assert!(e(Roi::Polygon(big)).contains("outside the image"));
    }
}
