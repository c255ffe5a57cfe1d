//! Synthetic deposition: a toolpath rendered as a greyscale "photo" of beads on a pectin film,
//! for testing the metric now and for the simulation later.
//!
//! # Image model
//! The image covers `region` at `mm_per_px` = p: W = ⌈width/p⌉ × H = ⌈height/p⌉ pixels (a
//! ratio within 1e-9 of an integer counts as that integer), anchored at the region's top-left
//! corner, so the last column/row may overhang it (the layout of [`crate::mapping::preview`]).
//!
//! - **Film.** The pectin base film covers `film` (default: the whole region) with grey
//!   `film_grey`; outside it the substrate shows `background_grey`. A pixel's film coverage f
//!   is the exact area fraction of the pixel inside the film rectangle; base = f·film + (1 − f)·background.
//! - **Beads.** Every polyline is one pass of a bead of width w = `bead_width_mm` (a capsule:
//!   straight sides, round ends and joints), laid `layers` times. Its coverage c ∈ [0, 1] of a
//!   pixel is the overlap of the pixel with the bead measured along the distance d from the
//!   pixel centre to the polyline: c = |[d − p/2, d + p/2] ∩ [−w/2, w/2]| / p. That is the exact
//!   area fraction for a bead parallel to the pixel axes away from its ends (the paper's grids),
//!   and a close approximation at other angles. Within one polyline the coverage is the
//!   maximum over its segments, so a pass does not darken where it meets itself at a joint;
//!   separate polylines (and layers) do stack.
//! - **Optics.** Each pass transmits 1 − α·c of the light below it (α = `bead_opacity`), so
//!   with transmittance T = Π_passes (1 − α·c)^layers the pixel is
//!   g = T·base + (1 − T)·`bead_grey`: crossings and second layers are darker.
//! - **Noise** (optional): independent Gaussian noise of standard deviation `noise_sigma` per
//!   pixel from ChaCha8 seeded by `seed`; values are not clipped (the noise stays stationary).
//!
//! Deterministic: no randomness without noise, seeded with it; sequential.
//! Cost: O(pixels + Σ segment length · (w + 2p) / p²).

use crate::error::{check_finite, check_range, Error, Result};
use crate::mapping::Rect;
use crate::metric::image::MAX_PIXELS;
use crate::metric::GreyImage;
use crate::progress::Progress;
use crate::shape::MAX_COORDINATE;
use crate::toolpath::Toolpath;
use glam::DVec2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Options of [`render_deposition`]. Defaults: 0.25 mm/px, 0.5 mm beads, 2 layers, light film
/// (0.85), dark beads (0.15) of opacity 0.6 per pass, black substrate, no noise.
///
/// The paper states neither the bead width nor the optics; these defaults are assumptions that
/// make a 1 mm grid resolvable (0.5 mm gaps) at the default pitch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderOptions {
    /// Pitch, mm/px (> 0).
    pub mm_per_px: f64,
    /// Bead width, mm (> 0).
    pub bead_width_mm: f64,
    /// Passes per polyline (≥ 1); ignored by [`render_toolpath`], which renders its own layers.
    pub layers: u32,
    /// Grey of the bare film, [0, 1].
    pub film_grey: f64,
    /// Grey of an opaque bead, [0, 1].
    pub bead_grey: f64,
    /// Grey outside the film, [0, 1].
    pub background_grey: f64,
    /// Opacity α of one pass, [0, 1].
    pub bead_opacity: f64,
    /// Film extent, mm; `None` = the whole region.
    pub film: Option<Rect>,
    /// Standard deviation of the added noise (grey units, ≥ 0); 0 = none.
    pub noise_sigma: f64,
    /// Seed of the noise.
    pub seed: u64,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            mm_per_px: 0.25,
            bead_width_mm: 0.5,
            layers: 2,
            film_grey: 0.85,
            bead_grey: 0.15,
            background_grey: 0.0,
            bead_opacity: 0.6,
            film: None,
            noise_sigma: 0.0,
            seed: 0,
        }
    }
}

impl RenderOptions {
    /// Pitch, mm/px.
    pub fn with_mm_per_px(mut self, p: f64) -> Self {
        self.mm_per_px = p;
        self
    }
    /// Bead width, mm.
    pub fn with_bead_width(mut self, mm: f64) -> Self {
        self.bead_width_mm = mm;
        self
    }
    /// Passes per polyline.
    pub fn with_layers(mut self, layers: u32) -> Self {
        self.layers = layers;
        self
    }
    /// Film, bead and background greys.
    pub fn with_greys(mut self, film: f64, bead: f64, background: f64) -> Self {
        self.film_grey = film;
        self.bead_grey = bead;
        self.background_grey = background;
        self
    }
    /// Opacity of one pass.
    pub fn with_bead_opacity(mut self, alpha: f64) -> Self {
        self.bead_opacity = alpha;
        self
    }
    /// Film extent, mm.
    pub fn with_film(mut self, film: Rect) -> Self {
        self.film = Some(film);
        self
    }
    /// Gaussian noise of this standard deviation, seeded.
    pub fn with_noise(mut self, sigma: f64, seed: u64) -> Self {
        self.noise_sigma = sigma;
        self.seed = seed;
        self
    }
    /// Checks every field; errors name it (`options.<field>`).
    pub fn validate(&self) -> Result<()> {
        crate::error::check_positive("options.mm_per_px", self.mm_per_px)?;
        crate::error::check_positive("options.bead_width_mm", self.bead_width_mm)?;
        if self.layers == 0 || self.layers > crate::toolpath::MAX_LAYERS as u32 {
            return Err(Error::out_of_range("options.layers", self.layers as f64, 1.0, crate::toolpath::MAX_LAYERS as f64));
        }
        check_range("options.film_grey", self.film_grey, 0.0, 1.0)?;
        check_range("options.bead_grey", self.bead_grey, 0.0, 1.0)?;
        check_range("options.background_grey", self.background_grey, 0.0, 1.0)?;
        check_range("options.bead_opacity", self.bead_opacity, 0.0, 1.0)?;
        check_range("options.noise_sigma", self.noise_sigma, 0.0, f64::MAX)?;
        if let Some(f) = self.film {
            f.validate("options.film")?;
        }
        Ok(())
    }
}

/// Pixel count along a side: ⌈extent / pitch⌉ with a 1e-9 relative tolerance.
fn side(argument: &str, extent: f64, pitch: f64) -> Result<u64> {
    let r = extent / pitch;
    let n = (r - 1e-9 * r.max(1.0)).ceil().max(1.0);
    if !(n <= MAX_PIXELS as f64) {
        return Err(Error::out_of_range(argument, n, 1.0, MAX_PIXELS as f64));
    }
    Ok(n as u64)
}

/// Length of `[a0, a1] ∩ [b0, b1]` (0 if disjoint).
#[inline]
fn overlap(a0: f64, a1: f64, b0: f64, b1: f64) -> f64 {
    (a1.min(b1) - a0.max(b0)).max(0.0)
}

/// Distance from `p` to segment `[a, b]`.
#[inline]
fn segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let l2 = ab.length_squared();
    let t = if l2 > 0.0 { ((p - a).dot(ab) / l2).clamp(0.0, 1.0) } else { 0.0 };
    p.distance(a + ab * t)
}

/// Renders polylines given in compressed form (see the module documentation for the model).
///
/// Inputs: `points` (mm) and `offsets` (CSR: `offsets.len()` = polylines + 1, `offsets[0]` = 0,
/// non-decreasing, last = `points.len()`; polyline k is `points[offsets[k]..offsets[k+1]]`, a
/// single point is a dot, an empty one is skipped); `region` (mm) the image covers; `options`.
/// Output: a [`GreyImage`] at `options.mm_per_px` whose lower-left corner is
/// (region.min.x, region.max.y − H·p).
///
/// Errors: bad options (naming the field); invalid `region`; bad `offsets`; a non-finite
/// point (`points[i].x`/`.y`) or one beyond [`MAX_COORDINATE`] (`points[i]`); more than
/// [`MAX_PIXELS`] pixels; `Cancelled`.
pub fn render_deposition(
    points: &[DVec2],
    offsets: &[u32],
    region: Rect,
    options: &RenderOptions,
    progress: &mut Progress,
) -> Result<GreyImage> {
    options.validate()?;
    region.validate("region")?;
    check_offsets(offsets, points.len())?;
    for (i, p) in points.iter().enumerate() {
        check_finite(format_args!("points[{i}].x"), p.x)?;
        check_finite(format_args!("points[{i}].y"), p.y)?;
        if p.x.abs().max(p.y.abs()) > MAX_COORDINATE {
            return Err(Error::out_of_range(format!("points[{i}]"), p.x.abs().max(p.y.abs()), -MAX_COORDINATE, MAX_COORDINATE));
        }
    }
    let p = options.mm_per_px;
    let w = side("image width (px)", region.width_mm, p)?;
    let h = side("image height (px)", region.height_mm, p)?;
    if w * h > MAX_PIXELS {
        return Err(Error::out_of_range("image pixel count", (w * h) as f64, 1.0, MAX_PIXELS as f64));
    }
    let (w, h) = (w as usize, h as usize);
    let top = region.max().y;
    let left = region.min.x;
    progress.report(0.0)?;

    // Base: film over background.
    let film = options.film.unwrap_or(region);
    let (fmin, fmax) = (film.min, film.max());
    let mut base = vec![0.0; w * h];
    for j in 0..h {
        let (y1, y0) = (top - j as f64 * p, top - (j + 1) as f64 * p);
        let fy = overlap(y0, y1, fmin.y, fmax.y) / p;
        for i in 0..w {
            let (x0, x1) = (left + i as f64 * p, left + (i + 1) as f64 * p);
            let f = fy * overlap(x0, x1, fmin.x, fmax.x) / p;
            base[j * w + i] = f * options.film_grey + (1.0 - f) * options.background_grey;
        }
    }

    // Beads: transmittance, one polyline at a time.
    let half = options.bead_width_mm / 2.0;
    let reach = half + p / 2.0;
    let mut transmittance = vec![1.0f64; w * h];
    let mut cov = vec![0.0f64; w * h];
    let mut touched: Vec<usize> = Vec::new();
    let n_lines = offsets.len().saturating_sub(1);
    let layers = options.layers as i32;
    // Pieces of a segment are at most this long, so their boxes hug diagonal beads.
    let piece = (4.0 * reach).max(4.0 * p);
    for k in 0..n_lines {
        let line = &points[offsets[k] as usize..offsets[k + 1] as usize];
        if line.is_empty() {
            continue;
        }
        let segments: Vec<(DVec2, DVec2)> =
            if line.len() == 1 { vec![(line[0], line[0])] } else { line.windows(2).map(|s| (s[0], s[1])).collect() };
        for (a, b) in segments {
            // Only the part within reach of the image matters (and bounds the work).
            let Some((a, b)) = clip_segment(
                a,
                b,
                DVec2::new(left, top - h as f64 * p) - DVec2::splat(reach),
                DVec2::new(left + w as f64 * p, top) + DVec2::splat(reach),
            ) else {
                continue;
            };
            let len = a.distance(b);
            let pieces = ((len / piece).ceil() as usize).max(1);
            for q in 0..pieces {
                let pa = a.lerp(b, q as f64 / pieces as f64);
                let pb = a.lerp(b, (q + 1) as f64 / pieces as f64);
                let lo = pa.min(pb) - DVec2::splat(reach);
                let hi = pa.max(pb) + DVec2::splat(reach);
                // Columns whose centre x lies in [lo.x, hi.x]; rows likewise (row 0 at the top).
                let i0 = ((lo.x - left) / p - 0.5).ceil().max(0.0);
                let i1 = ((hi.x - left) / p - 0.5).floor().min(w as f64 - 1.0);
                let j0 = ((top - hi.y) / p - 0.5).ceil().max(0.0);
                let j1 = ((top - lo.y) / p - 0.5).floor().min(h as f64 - 1.0);
                if !(i0 <= i1 && j0 <= j1) {
                    continue;
                }
                for j in j0 as usize..=j1 as usize {
                    let y = top - (j as f64 + 0.5) * p;
                    for i in i0 as usize..=i1 as usize {
                        let x = left + (i as f64 + 0.5) * p;
                        let d = segment_distance(DVec2::new(x, y), pa, pb);
                        if d >= reach {
                            continue;
                        }
                        let c = overlap(d - p / 2.0, d + p / 2.0, -half, half) / p;
                        let idx = j * w + i;
                        if cov[idx] == 0.0 {
                            touched.push(idx);
                        }
                        if c > cov[idx] {
                            cov[idx] = c;
                        }
                    }
                }
            }
        }
        for &idx in &touched {
            transmittance[idx] *= (1.0 - options.bead_opacity * cov[idx].min(1.0)).powi(layers);
            cov[idx] = 0.0;
        }
        touched.clear();
        progress.report(0.1 + 0.8 * (k + 1) as f64 / n_lines as f64)?;
    }
    let mut values: Vec<f64> = base.iter().zip(&transmittance).map(|(b, t)| t * b + (1.0 - t) * options.bead_grey).collect();
    if options.noise_sigma > 0.0 {
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        for v in values.iter_mut() {
            // Box–Muller; u1 in (0, 1] keeps the logarithm finite.
            let u1: f64 = 1.0 - rng.random::<f64>();
            let u2: f64 = rng.random::<f64>();
            *v += options.noise_sigma * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos();
        }
    }
    let min = DVec2::new(left, top - h as f64 * p);
    let img = GreyImage::from_values(w as u32, h as u32, values, p)?.with_origin(min)?;
    progress.report(1.0)?;
    Ok(img)
}

/// The part of segment `[a, b]` inside the box `[lo, hi]` (Liang–Barsky), or `None`.
fn clip_segment(a: DVec2, b: DVec2, lo: DVec2, hi: DVec2) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [(-d.x, a.x - lo.x), (d.x, hi.x - a.x), (-d.y, a.y - lo.y), (d.y, hi.y - a.y)] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

fn check_offsets(offsets: &[u32], n_points: usize) -> Result<()> {
    if offsets.is_empty() {
        return Err(Error::invalid("offsets", "needs at least one entry (0), got none"));
    }
    if offsets[0] != 0 {
        return Err(Error::invalid("offsets[0]", format!("must be 0, got {}", offsets[0])));
    }
    for k in 1..offsets.len() {
        if offsets[k] < offsets[k - 1] {
            return Err(Error::invalid(format!("offsets[{k}]"), format!("must not decrease, got {} after {}", offsets[k], offsets[k - 1])));
        }
    }
    let last = *offsets.last().unwrap() as usize;
    if last != n_points {
        return Err(Error::invalid(format!("offsets[{}]", offsets.len() - 1), format!("must equal points.len() = {n_points}, got {last}")));
    }
    Ok(())
}

/// [`render_deposition`] of polylines given as vectors (each laid `options.layers` times).
pub fn render_polylines(polylines: &[Vec<DVec2>], region: Rect, options: &RenderOptions, progress: &mut Progress) -> Result<GreyImage> {
    let total: usize = polylines.iter().map(|l| l.len()).sum();
    if total > u32::MAX as usize {
        return Err(Error::out_of_range("polyline point count", total as f64, 0.0, u32::MAX as f64));
    }
    let mut points = Vec::with_capacity(total);
    let mut offsets = Vec::with_capacity(polylines.len() + 1);
    offsets.push(0u32);
    for l in polylines {
        points.extend_from_slice(l);
        offsets.push(points.len() as u32);
    }
    render_deposition(&points, &offsets, region, options, progress)
}

/// Renders every extrusion segment (pattern and pass) of every layer of `toolpath` once;
/// `options.layers` is ignored (the toolpath's layers are its passes). Errors as
/// [`render_deposition`].
pub fn render_toolpath(toolpath: &Toolpath, region: Rect, options: &RenderOptions, progress: &mut Progress) -> Result<GreyImage> {
    let polylines: Vec<Vec<DVec2>> =
        toolpath.layers.iter().flat_map(|l| &l.segments).filter(|s| s.kind.is_extrusion()).map(|s| s.points.clone()).collect();
    let once = RenderOptions { layers: 1, ..*options };
    render_polylines(&polylines, region, &once, progress)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn region() -> Rect {
        Rect::new(DVec2::ZERO, 10.0, 10.0)
    }

    #[test]
    fn axis_aligned_bead_has_exact_coverage() {
        // A horizontal bead 0.5 mm wide centred at y = 5.0 over 0.25 mm pixels: rows whose cells
        // span [4.75, 5.0] and [5.0, 5.25] are fully covered, all others are bare film.
        let o = RenderOptions::default().with_layers(1).with_bead_opacity(1.0);
        let img = render_polylines(&[vec![DVec2::new(-1.0, 5.0), DVec2::new(11.0, 5.0)]], region(), &o, &mut Progress::none()).unwrap();
        assert_eq!((img.width(), img.height()), (40, 40));
        let col: Vec<f64> = (0..40).map(|j| img.value(20, j).unwrap()).collect();
        for (j, &g) in col.iter().enumerate() {
            let want = if j == 19 || j == 20 { 0.15 } else { 0.85 };
            assert!((g - want).abs() < 1e-12, "row {j}: {g}");
        }
        // Shifted by 1/8 px: the partly covered rows get coverage 0.5.
        let img = render_polylines(&[vec![DVec2::new(-1.0, 5.125), DVec2::new(11.0, 5.125)]], region(), &o, &mut Progress::none()).unwrap();
        let g = |j| img.value(20, j).unwrap();
        assert!(
            (g(18) - 0.5).abs() < 1e-12 && (g(19) - 0.15).abs() < 1e-12 && (g(20) - 0.5).abs() < 1e-12,
            "{} {} {}",
            g(18),
            g(19),
            g(20)
        );
    }

    #[test]
    fn layers_and_crossings_darken_and_output_is_deterministic() {
        let o = RenderOptions::default();
        let cross = [vec![DVec2::new(0.0, 5.0), DVec2::new(10.0, 5.0)], vec![DVec2::new(5.0, 0.0), DVec2::new(5.0, 10.0)]];
        let a = render_polylines(&cross, region(), &o, &mut Progress::none()).unwrap();
        let b = render_polylines(&cross, region(), &o, &mut Progress::none()).unwrap();
        assert_eq!(a, b);
        let at = |x: f64, y: f64| {
            let (i, j) = ((x / 0.25) as u32, ((10.0 - y) / 0.25) as u32);
            a.value(i, j).unwrap()
        };
        // One bead, two layers: T = 0.4² = 0.16; the crossing: 0.16² .
        let one = 0.16 * 0.85 + 0.84 * 0.15;
        let two = 0.0256 * 0.85 + 0.9744 * 0.15;
        assert!((at(2.1, 5.1) - one).abs() < 1e-12, "{}", at(2.1, 5.1));
        assert!((at(5.1, 5.1) - two).abs() < 1e-12, "{}", at(5.1, 5.1));
        assert!((at(2.1, 2.1) - 0.85).abs() < 1e-12);
        // A joint of one polyline does not double.
        let l = [vec![DVec2::new(0.0, 5.0), DVec2::new(5.0, 5.0), DVec2::new(5.0, 10.0)]];
        let c = render_polylines(&l, region(), &o, &mut Progress::none()).unwrap();
        assert!((c.value(20, 19).unwrap() - one).abs() < 1e-12);
        // Noise is seeded.
        let n1 = render_polylines(&cross, region(), &o.with_noise(0.01, 7), &mut Progress::none()).unwrap();
        let n2 = render_polylines(&cross, region(), &o.with_noise(0.01, 7), &mut Progress::none()).unwrap();
        let n3 = render_polylines(&cross, region(), &o.with_noise(0.01, 8), &mut Progress::none()).unwrap();
        assert_eq!(n1, n2);
        assert_ne!(n1, n3);
    }

    #[test]
    fn far_away_and_huge_segments_cost_nothing() {
        assert_eq!(
            clip_segment(DVec2::new(-1.0, 0.5), DVec2::new(2.0, 0.5), DVec2::ZERO, DVec2::ONE),
            Some((DVec2::new(0.0, 0.5), DVec2::new(1.0, 0.5)))
        );
        assert_eq!(clip_segment(DVec2::new(-1.0, 2.0), DVec2::new(2.0, 2.0), DVec2::ZERO, DVec2::ONE), None);
        let o = RenderOptions::default().with_layers(1).with_bead_opacity(1.0);
        let far = [vec![DVec2::new(-1e7, 5.0), DVec2::new(1e7, 5.0)], vec![DVec2::new(1e6, 1e6), DVec2::new(2e6, 1e6)]];
        let img = render_polylines(&far, region(), &o, &mut Progress::none()).unwrap();
        assert!((img.value(3, 19).unwrap() - 0.15).abs() < 1e-12);
        let e = render_polylines(&[vec![DVec2::new(-1e300, 5.0)]], region(), &o, &mut Progress::none()).unwrap_err();
        assert!(e.to_string().contains("points[0]"), "{e}");
    }

    #[test]
    fn film_extent_and_bad_input() {
        let o = RenderOptions::default().with_film(Rect::new(DVec2::new(2.0, 2.0), 6.0, 6.0));
        let img = render_polylines(&[], region(), &o, &mut Progress::none()).unwrap();
        assert_eq!(img.value(0, 0), Some(0.0));
        assert_eq!(img.value(20, 20), Some(0.85));
        let p = &mut Progress::none();
        let e = |pts: &[DVec2], off: &[u32], o: &RenderOptions| {
            render_deposition(pts, off, region(), o, &mut Progress::none()).unwrap_err().to_string()
        };
        let d = RenderOptions::default();
        assert!(e(&[], &[], &d).contains("offsets"));
        assert!(e(&[DVec2::ZERO], &[1, 1], &d).contains("offsets[0]"));
        assert!(e(&[DVec2::ZERO], &[0, 2], &d).contains("points.len() = 1"));
        assert!(e(&[DVec2::new(f64::NAN, 0.0)], &[0, 1], &d).contains("points[0].x"));
        assert!(e(&[], &[0], &d.with_mm_per_px(0.0)).contains("options.mm_per_px"));
        assert!(e(&[], &[0], &d.with_bead_width(f64::NAN)).contains("options.bead_width_mm"));
        assert!(e(&[], &[0], &d.with_layers(0)).contains("options.layers"));
        assert!(e(&[], &[0], &d.with_bead_opacity(1.5)).contains("options.bead_opacity"));
        assert!(e(&[], &[0], &d.with_mm_per_px(1e-6)).contains("pixel"));
        assert!(render_deposition(&[], &[0], Rect::new(DVec2::ZERO, 0.0, 1.0), &d, p).unwrap_err().to_string().contains("region.width_mm"));
    }
}
