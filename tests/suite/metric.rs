//! The dissociation metric (issue 6): closed forms, rendered grids, time series, calibration,
//! and bad input. Each closed-form test prints its relative error (`cargo test -- --nocapture`).

use decayfab::grid::{grid_sample, GridOptions};
use decayfab::mapping::{Alpha, Rect, StrandFamilies};
use decayfab::metric::{
    calibrate_grids, decay_series, gaussian_blur, measure, measure_series, plot_png, plot_svg, render_grid_sample, render_polylines,
    resample, Calibration, CalibrationAbscissa, CalibrationResponse, Channels, DecayModel, Derivative, GreyImage, GridCalibrationOptions,
    Interpolation, MetricOptions, PlotOptions, PlotPanel, Quantity, RenderOptions, Roi, SeriesOptions, PAPER_T1_S, PAPER_T2_S,
};
use decayfab::shape::TargetShape;
use decayfab::{DVec2, Error, Progress};
use std::f64::consts::{PI, TAU};

/// `f` point-sampled at the pixel centres of a `w_mm × h_mm` image (lower-left at the origin).
fn sampled(w_mm: f64, h_mm: f64, p: f64, f: impl Fn(f64, f64) -> f64) -> GreyImage {
    let (w, h) = ((w_mm / p).round() as u32, (h_mm / p).round() as u32);
    let mut v = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        for i in 0..w {
            let (x, y) = ((i as f64 + 0.5) * p, h_mm - (j as f64 + 0.5) * p);
            v.push(f(x, y));
        }
    }
    GreyImage::from_values(w, h, v, p).unwrap()
}

fn m_of(img: &GreyImage, roi: &Roi, o: &MetricOptions) -> decayfab::metric::Measurement {
    measure(img, roi, o, &mut Progress::none()).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Roi {
    Roi::Rect(Rect::new(DVec2::new(x0, y0), x1 - x0, y1 - y0))
}

#[test]
fn sinusoid_gives_a2k2_area_over_2_and_its_blur_multiplies_m_by_exp_minus_k2_sigma2() {
    let (a, period, p) = (0.3, 10.0, 0.1);
    let k = TAU / period;
    let img = sampled(100.0, 60.0, p, |x, _| 0.5 + a * (k * x).sin());
    // 6 periods × 40 mm, 4σ_max inside the image.
    let roi = rect(20.0, 10.0, 80.0, 50.0);
    let area = 60.0 * 40.0;
    let exact = a * a * k * k * area / 2.0;
    let cd = m_of(&img, &roi, &MetricOptions::default());
    assert_eq!(cd.pixels, 600 * 400);
    assert!(rel(cd.area_mm2, area) < 1e-12);
    // Central differences see k·sin(kp)/(kp): the only error left after that factor is rounding.
    let sinc = (k * p).sin() / (k * p);
    let e_raw = rel(cd.m, exact);
    let e_cd = rel(cd.m, exact * sinc * sinc);
    println!("sinusoid, central differences: rel. error {e_raw:.3e} (vs sin(kp)/kp model {e_cd:.3e})");
    assert!(e_raw < 1.5e-3, "{e_raw}");
    assert!(e_cd < 1e-9, "{e_cd}");
    // m per area and m̃ = k² (whatever A).
    assert!(rel(cd.m_per_area, exact / area) < 1.5e-3);
    assert!(rel(cd.m_tilde, k * k * sinc * sinc) < 1e-9, "m̃ {} vs k² {}", cd.m_tilde, k * k);
    // Gaussian blur σ multiplies m by e^{−k²σ²}.
    for sigma in [0.5, 1.0, 2.0] {
        let b = gaussian_blur(&img, sigma).unwrap();
        let ratio = m_of(&b, &roi, &MetricOptions::default()).m / cd.m;
        let want = (-k * k * sigma * sigma).exp();
        let e = rel(ratio, want);
        println!("sinusoid, blur σ = {sigma} mm: m ratio {ratio:.6} vs e^(-k²σ²) {want:.6}, rel. error {e:.3e}");
        assert!(e < 1e-4, "σ {sigma}: {e}");
    }
    // The derivative of a Gaussian at σ gives the blurred value directly.
    for sigma in [0.5, 1.0, 2.0] {
        let g = m_of(&img, &roi, &MetricOptions::default().with_gaussian_derivative(sigma));
        let want = exact * (-k * k * sigma * sigma).exp();
        let e = rel(g.m, want);
        println!("sinusoid, derivative of Gaussian σ = {sigma} mm: rel. error {e:.3e}");
        assert!(e < 1e-4, "σ {sigma}: {e}");
    }
}

#[test]
fn blurred_step_follows_the_one_over_sigma_law() {
    // Step of Δ = 0.5 at x = 50 mm (a pixel boundary); per unit edge length
    // m = Δ²/(2√π σ) once blurred to σ.
    let (delta, p) = (0.5, 0.1);
    let img = sampled(100.0, 10.0, p, |x, _| if x < 50.0 { 0.25 } else { 0.25 + delta });
    let roi = rect(25.0, 1.0, 75.0, 9.0);
    let edge = 8.0;
    let mut logs = Vec::new();
    for sigma in [0.5, 1.0, 2.0, 4.0] {
        let b = gaussian_blur(&img, sigma).unwrap();
        let m = m_of(&b, &roi, &MetricOptions::default()).m / edge;
        let want = delta * delta / (2.0 * PI.sqrt() * sigma);
        let e = rel(m, want);
        println!("blurred step σ = {sigma} mm: m per edge length {m:.6} vs Δ²/(2√πσ) {want:.6}, rel. error {e:.3e}");
        assert!(e < 1e-2, "σ {sigma}: {e}");
        logs.push((sigma.ln(), m.ln()));
    }
    // Least-squares slope of log m against log σ.
    let n = logs.len() as f64;
    let (mx, my) = (logs.iter().map(|l| l.0).sum::<f64>() / n, logs.iter().map(|l| l.1).sum::<f64>() / n);
    let slope = logs.iter().map(|l| (l.0 - mx) * (l.1 - my)).sum::<f64>() / logs.iter().map(|l| (l.0 - mx).powi(2)).sum::<f64>();
    println!("blurred step: log-log slope {slope:.5} (law: -1)");
    assert!((slope + 1.0).abs() < 5e-3, "slope {slope}");
}

#[test]
fn m_tilde_is_invariant_to_gain_and_offset() {
    let grid = grid_sample(DVec2::ZERO, 40.0, 40.0, &GridOptions::default().with_spacing(5.0)).unwrap();
    let img =
        render_polylines(&grid.polylines, Rect::new(DVec2::splat(-5.0), 50.0, 50.0), &RenderOptions::default(), &mut Progress::none())
            .unwrap();
    let roi = Roi::ErodedOutline { outline: TargetShape::square(40.0).unwrap(), margin_mm: 3.0 };
    for o in [MetricOptions::default(), MetricOptions::default().with_gaussian_derivative(0.5)] {
        let base = m_of(&img, &roi, &o);
        for (gain, offset) in [(0.37, 0.21), (2.5, -0.4), (1.0, 0.3)] {
            let other = m_of(&img.map(|g| gain * g + offset).unwrap(), &roi, &o);
            let e = rel(other.m_tilde, base.m_tilde);
            assert!(e < 1e-12, "gain {gain} offset {offset}: m̃ {} vs {} ({e:e})", other.m_tilde, base.m_tilde);
            assert!(rel(other.m, gain * gain * base.m) < 1e-12, "m scales with gain²");
        }
    }
}

#[test]
fn m_per_area_does_not_change_with_resolution_on_band_limited_images() {
    let (k1, k2, k3) = (TAU / 20.0, TAU / 20.0, TAU / 40.0);
    let (a1, a2) = (0.2, 0.15);
    let fine = sampled(100.0, 60.0, 0.05, |x, y| 0.5 + a1 * (k1 * x).sin() + a2 * (k2 * y + k3 * x).cos());
    // Whole periods in x and y, on every grid below.
    let roi = rect(10.0, 10.0, 90.0, 50.0);
    // Components (amplitude, kx, ky).
    let comps = [(a1, k1, 0.0), (a2, k3, k2)];
    let exact: f64 = comps.iter().map(|(a, kx, ky)| a * a * (kx * kx + ky * ky) / 2.0).sum();
    let sigma = 1.0;
    let exact_dog: f64 =
        comps.iter().map(|(a, kx, ky)| a * a * (kx * kx + ky * ky) / 2.0 * (-(kx * kx + ky * ky) * sigma * sigma).exp()).sum();
    // What central differences must give after n × n block means of the 0.05 mm point samples:
    // each component × D_n(k·0.05)² per axis (the block mean) and sin(kp)/(kp) on its derivative.
    let block = |k: f64, n: f64| if k == 0.0 { 1.0 } else { (n * k * 0.05 / 2.0).sin() / (n * (k * 0.05 / 2.0).sin()) };
    let sinc = |t: f64| if t == 0.0 { 1.0 } else { t.sin() / t };
    let model = |p: f64| -> f64 {
        let n = (p / 0.05f64).round();
        comps
            .iter()
            .map(|(a, kx, ky)| {
                a * a / 2.0 * (block(*kx, n) * block(*ky, n)).powi(2) * ((kx * sinc(kx * p)).powi(2) + (ky * sinc(ky * p)).powi(2))
            })
            .sum()
    };
    for (name, derivative, spread_tol, closed, closed_tol) in [
        ("central differences", Derivative::CentralDifferences, 1.2e-2, exact, 1.2e-2),
        ("derivative of Gaussian σ = 1 mm", Derivative::DerivativeOfGaussian { sigma_mm: sigma }, 3e-3, exact_dog, 3e-3),
    ] {
        let mut values = Vec::new();
        for p in [0.05, 0.1, 0.2, 0.4, 0.5] {
            let o = MetricOptions { mm_per_px: Some(p), derivative, noise_patch: None };
            let m = m_of(&fine, &roi, &o);
            assert!(rel(m.area_mm2, 3200.0) < 1e-9, "p {p}: area {}", m.area_mm2);
            assert_eq!(m.mm_per_px, p);
            if derivative == Derivative::CentralDifferences {
                let e = rel(m.m_per_area, model(p));
                assert!(e < 1e-9, "p {p}: {} vs the block-mean + central-difference model {} ({e:e})", m.m_per_area, model(p));
            }
            values.push((p, m.m_per_area));
        }
        let lo = values.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
        let hi = values.iter().map(|v| v.1).fold(0.0, f64::max);
        let spread = (hi - lo) / lo;
        let worst = values.iter().map(|v| rel(v.1, closed)).fold(0.0, f64::max);
        println!(
            "band-limited, {name}: m/A over 0.05..0.5 mm/px {values:?}; spread {spread:.3e}, worst rel. error vs closed form {worst:.3e}"
        );
        assert!(spread < spread_tol, "{name}: spread {spread}");
        assert!(worst < closed_tol, "{name}: {worst}");
    }
}

fn grid_image(spacing: f64, size: f64, p: f64) -> (GreyImage, Roi) {
    let o = GridCalibrationOptions {
        size_mm: size,
        border_mm: 10.0,
        render: RenderOptions::default().with_mm_per_px(p),
        roi_margin_mm: 8.0,
        ..Default::default()
    };
    render_grid_sample(spacing, &o, &mut Progress::none()).unwrap()
}

#[test]
fn m_decreases_monotonically_under_increasing_blur_of_a_rendered_grid() {
    let (img, roi) = grid_image(5.0, 60.0, 0.25);
    let mut last = (f64::INFINITY, f64::INFINITY);
    let k0 = TAU / 5.0;
    for sigma in [0.0, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 3.0] {
        let m = m_of(&gaussian_blur(&img, sigma).unwrap(), &roi, &MetricOptions::default());
        println!("grid 5 mm, blur σ = {sigma}: m = {:.4}, m̃ = {:.4} /mm²", m.m, m.m_tilde);
        assert!(m.m < last.0, "σ {sigma}: m {} not below {}", m.m, last.0);
        if sigma <= 1.0 {
            // m̃ falls while the harmonics die ...
            assert!(m.m_tilde < last.1, "σ {sigma}: m̃ {} not below {}", m.m_tilde, last.1);
        } else if sigma <= 2.0 {
            // ... then holds at the fundamental's k0².
            assert!(rel(m.m_tilde, k0 * k0) < 1e-2, "σ {sigma}: m̃ {} vs k0² {}", m.m_tilde, k0 * k0);
        }
        last = (m.m, m.m_tilde);
    }
}

#[test]
fn denser_rendered_grids_give_larger_m_tilde() {
    // The paper's four grids on its 150 mm square.
    let mut last = f64::INFINITY;
    for s in [1.0, 5.0, 15.0, 30.0] {
        let (img, roi) = grid_image(s, 150.0, 0.25);
        let m = m_of(&img, &roi, &MetricOptions::default());
        println!("grid {s} mm: m = {:.1}, m/A = {:.4} /mm², m̃ = {:.4} /mm²", m.m, m.m_per_area, m.m_tilde);
        assert!(m.m_tilde < last, "spacing {s}: m̃ {} not below the denser grid's {last}", m.m_tilde);
        last = m.m_tilde;
    }
}

#[test]
fn noise_floor_correction_recovers_the_clean_measurement() {
    let o = GridCalibrationOptions {
        size_mm: 60.0,
        border_mm: 15.0,
        roi_margin_mm: 8.0,
        render: RenderOptions::default(),
        ..Default::default()
    };
    let (clean, roi) = render_grid_sample(5.0, &o, &mut Progress::none()).unwrap();
    let noisy_o = GridCalibrationOptions { render: o.render.with_noise(0.1, 11), ..o.clone() };
    let (noisy, _) = render_grid_sample(5.0, &noisy_o, &mut Progress::none()).unwrap();
    // A flat patch of bare substrate in the border.
    let patch = Rect::new(DVec2::new(-14.0, -14.0), 12.0, 70.0);
    let c = m_of(&clean, &roi, &MetricOptions::default());
    let raw = m_of(&noisy, &roi, &MetricOptions::default());
    let cor = m_of(&noisy, &roi, &MetricOptions::default().with_noise_patch(patch));
    let nf = cor.noise.unwrap();
    // White noise of σ_n under central differences: E|∇n|² = 2·(2σ_n²)/(4p²) = σ_n²/p².
    let want = 0.1f64.powi(2) / 0.25f64.powi(2);
    println!(
        "noise floor: ê_n = {:.5} /mm² (white-noise model {want:.5}), v̂_n = {:.3e} (σ_n² = 1e-2); m clean {:.2}, noisy {:.2}, corrected {:.2}; m̃ clean {:.4}, noisy {:.4}, corrected {:.4}",
        nf.gradient_energy_per_area, nf.variance, c.m, raw.m, cor.m, c.m_tilde, raw.m_tilde, cor.m_tilde
    );
    assert!(rel(nf.gradient_energy_per_area, want) < 0.05);
    assert!(rel(nf.variance, 1e-2) < 0.05);
    assert!(rel(raw.m, c.m) > 0.05, "the noise must matter for this test to mean anything");
    assert!(rel(cor.m, c.m) < 0.2 * rel(raw.m, c.m), "corrected m {} vs clean {} (raw {})", cor.m, c.m, raw.m);
    assert!(rel(cor.m_tilde, c.m_tilde) < 0.2 * rel(raw.m_tilde, c.m_tilde));
    assert_eq!(cor.m_raw, raw.m);
}

#[test]
fn files_and_buffers_measure_the_same() {
    let (img, roi) = grid_image(5.0, 40.0, 0.25);
    let dir = std::env::temp_dir().join(format!("decayfab-metric-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("grid16.png");
    img.write_png16(&path).unwrap();
    let back = GreyImage::open(&path, 0.25, Alpha::Ignore).unwrap().with_origin(img.rect().min).unwrap();
    let a = m_of(&img, &roi, &MetricOptions::default());
    let b = m_of(&back, &roi, &MetricOptions::default());
    assert!(rel(b.m, a.m) < 1e-4 && rel(b.m_tilde, a.m_tilde) < 1e-4, "{} vs {}", b.m, a.m);
    // The same as an RGBA 16-bit buffer (grey in all three channels, alpha ignored).
    let g16 = img.to_gray16();
    let rgba: Vec<u16> = g16.as_raw().iter().flat_map(|&v| [v, v, v, 65535]).collect();
    let c = GreyImage::from_u16(img.width(), img.height(), Channels::Rgba, &rgba, 0.25, Alpha::Ignore)
        .unwrap()
        .with_origin(img.rect().min)
        .unwrap();
    let mc = m_of(&c, &roi, &MetricOptions::default());
    assert!(rel(mc.m, b.m) < 1e-4);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn time_series_of_blurred_photos_fits_the_paper_times() {
    let (img, roi) = grid_image(5.0, 60.0, 0.25);
    let model = DecayModel::pure_diffusion(1e-5);
    let times = [PAPER_T1_S, PAPER_T2_S / 2.0, PAPER_T2_S];
    let photos: Vec<GreyImage> = times.iter().map(|&t| model.evolve(&img, 0.0, t).unwrap()).collect();
    let d = MetricOptions::default();
    let none = &mut Progress::none();
    let (s, ms) = measure_series("b2", &photos, &times, &roi, &d, &SeriesOptions::default().with_quantity(Quantity::M), none).unwrap();
    assert_eq!(ms.len(), 3);
    assert_eq!(s.ratios[0], 1.0);
    assert!(s.ratios[1] < 1.0 && s.ratios[2] < s.ratios[1], "{:?}", s.ratios);
    assert!(s.fit.rate_per_s > 0.0 && s.fit.half_life_s.is_finite());
    // m̃ stops falling once only the fundamental is left: it tends to (2π/s)².
    let (t, _) = measure_series("b2", &photos, &times, &roi, &d, &SeriesOptions::default(), none).unwrap();
    let k0 = TAU / 5.0;
    println!("5 mm grid under diffusion: m ratios {:?}; m̃ {:?} /mm² (k0² = {:.4})", s.ratios, t.values, k0 * k0);
    assert!(rel(t.values[2], k0 * k0) < 1e-2, "m̃ at T2 {} vs k0² {}", t.values[2], k0 * k0);
    let panel = PlotPanel::new("grid", vec![s.clone(), t]);
    let svg = plot_svg(std::slice::from_ref(&panel), &PlotOptions::default()).unwrap();
    assert!(svg.contains("b2"));
    let png = plot_png(&[panel], &PlotOptions::default()).unwrap();
    assert!(png.width() > 0);
    // Mismatched lengths.
    let e = measure_series("x", &photos[..2], &times, &roi, &d, &SeriesOptions::default(), none).unwrap_err();
    assert!(e.to_string().contains("images"), "{e}");
}

#[test]
fn calibration_from_simulated_grids_round_trips_and_refuses_out_of_range() {
    let o = GridCalibrationOptions {
        size_mm: 60.0,
        border_mm: 10.0,
        roi_margin_mm: 8.0,
        render: RenderOptions::default().with_mm_per_px(0.25),
        ..Default::default()
    };
    let model = DecayModel::pure_diffusion(1e-6);
    let times = [0.0, PAPER_T2_S / 4.0, PAPER_T2_S / 2.0, PAPER_T2_S];
    let cal = calibrate_grids(&[2.0, 5.0, 15.0], &times, &model, &o, &mut Progress::none()).unwrap();
    let c = &cal.calibration;
    let (lo, hi) = c.half_life_range_s();
    println!("simulated calibration (pure diffusion): L {:?} /mm → t½ {:?} s", c.points().0, c.points().1);
    for k in 0..=20 {
        let t = lo + (hi - lo) * k as f64 / 20.0;
        let back = c.half_life_s(c.length_density(t).unwrap()).unwrap();
        assert!(rel(back, t) < 1e-9, "{t} → {back}");
    }
    for (&l, &t) in c.points().0.iter().zip(c.points().1) {
        assert!(rel(c.length_density(t).unwrap(), l) < 1e-12);
    }
    assert!(!c.increasing(), "pure diffusion: finer grids blur away first");
    // The default stand-in model (fade and blur slowed by the deposited fraction) orders the
    // grids as the paper observed: denser lasts longer.
    let d = GridCalibrationOptions { size_mm: 60.0, border_mm: 10.0, roi_margin_mm: 8.0, ..Default::default() };
    let paper_like = calibrate_grids(&[1.0, 5.0, 15.0], &times, &DecayModel::default(), &d, &mut Progress::none()).unwrap();
    println!(
        "simulated calibration (default model): L {:?} /mm → t½ {:?} s",
        paper_like.calibration.points().0,
        paper_like.calibration.points().1
    );
    assert!(paper_like.calibration.increasing());
    assert!(paper_like.series.iter().all(|s| s.fit.r_squared > 0.99), "the default model decays close to exponentially");
    let e = c.length_density(hi * 1.01).unwrap_err();
    assert!(matches!(e, Error::OutOfRange { .. }), "{e}");
    assert!(c.length_density(lo * 0.99).is_err());
    assert!(c.half_life_s(c.length_density_range().1 * 1.5).is_err());
}

#[test]
fn user_calibration_inverse_round_trips() {
    let c = Calibration::new(
        CalibrationAbscissa::SpacingMm,
        &[1.0, 5.0, 15.0, 30.0],
        CalibrationResponse::RatePerS,
        &[1e-6, 3e-6, 6e-6, 8e-6],
        StrandFamilies::Two,
        Interpolation::Linear,
    )
    .unwrap();
    assert!(c.increasing(), "denser (smaller spacing, slower rate) lasts longer");
    let (lo, hi) = c.half_life_range_s();
    for k in 0..=50 {
        let t = lo + (hi - lo) * k as f64 / 50.0;
        let s = c.spacing_mm(t).unwrap();
        assert!((1.0..=30.0).contains(&s));
        assert!(rel(c.half_life_at_spacing_s(s).unwrap(), t) < 1e-9);
    }
    assert!(c.spacing_mm(hi * 2.0).is_err());
    assert!(c.spacing_mm(f64::NAN).is_err());
}

#[test]
fn bad_input_gives_specific_errors() {
    let ok = sampled(10.0, 10.0, 1.0, |x, _| x / 10.0);
    let none = &mut Progress::none();
    let d = MetricOptions::default();
    let msg = |r: decayfab::Result<decayfab::metric::Measurement>| r.unwrap_err().to_string();
    // Buffers.
    assert!(matches!(GreyImage::from_values(2, 1, vec![0.0, f64::NAN], 1.0), Err(Error::NonFinite { .. })));
    assert!(GreyImage::from_values(2, 1, vec![0.0, 0.5], 0.0).unwrap_err().to_string().contains("mm_per_px"));
    assert!(GreyImage::from_values(0, 0, vec![], 1.0).unwrap_err().to_string().contains("width"));
    assert!(GreyImage::from_u8(3, 3, Channels::Grey, &[], 1.0, Alpha::Ignore).unwrap_err().to_string().contains("got 0"));
    assert!(GreyImage::from_u8(3, 3, Channels::Rgb, &[0; 9], 1.0, Alpha::Ignore).unwrap_err().to_string().contains("27"));
    // Options.
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_mm_per_px(0.0), none)).contains("options.mm_per_px"));
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_mm_per_px(f64::NAN), none)).contains("options.mm_per_px"));
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_mm_per_px(20.0), none)).contains("options.mm_per_px"));
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_gaussian_derivative(0.0), none)).contains("sigma_mm"));
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_gaussian_derivative(0.2), none)).contains("sigma_mm"));
    // ROI outside the image, empty, or with a bad margin; bad noise patch.
    assert!(msg(measure(&ok, &rect(5.0, 5.0, 12.0, 8.0), &d, none)).contains("outside the image"));
    assert!(msg(measure(&ok, &rect(-20.0, -20.0, -10.0, -10.0), &d, none)).contains("roi"));
    assert!(msg(measure(&ok, &rect(2.1, 2.1, 2.2, 2.2), &d, none)).contains("no pixel centre"));
    let sq = TargetShape::square(10.0).unwrap();
    assert!(msg(measure(&ok, &Roi::ErodedOutline { outline: sq.clone(), margin_mm: f64::NAN }, &d, none)).contains("roi.margin_mm"));
    assert!(msg(measure(&ok, &Roi::Polygon(TargetShape::square(11.0).unwrap()), &d, none)).contains("outside the image"));
    let patch = Rect::new(DVec2::new(8.0, 8.0), 5.0, 1.0);
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_noise_patch(patch), none)).contains("noise_patch"));
    let patch = Rect::new(DVec2::new(1.0, 1.0), 0.0, 1.0);
    assert!(msg(measure(&ok, &Roi::Whole, &d.with_noise_patch(patch), none)).contains("noise_patch.width_mm"));
    // Resampling and blur.
    assert!(resample(&ok, 0.0).is_err());
    assert!(gaussian_blur(&ok, f64::NAN).is_err());
    // A constant region has no m̃ (NaN), but m = 0.
    let flat = sampled(10.0, 10.0, 1.0, |_, _| 0.5);
    let m = m_of(&flat, &Roi::Whole, &d);
    assert_eq!(m.m, 0.0);
    assert!(m.m_tilde.is_nan());
    // A series cannot take it.
    assert!(decay_series("flat", &[0.0, 1.0], &[m.m_tilde, 1.0], &SeriesOptions::default()).is_err());
    // Cancellation.
    let mut stop = |_f: f64| false;
    assert_eq!(measure(&ok, &Roi::Whole, &d, &mut Progress::new(&mut stop)), Err(Error::Cancelled));
}
