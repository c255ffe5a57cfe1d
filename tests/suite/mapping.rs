//! Image-source and preview tests through real files: synthetic images written as PNG (8 and
//! 16 bit, grey, RGB, RGBA), 16-bit TIFF and JPEG to a temporary directory and read back.

use decayfab::mapping::*;
use decayfab::shape::TargetShape;
use decayfab::{DVec2, Error};
use image::{ImageBuffer, Luma, LumaA, Rgb, Rgba};
use std::path::PathBuf;

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

/// A fresh directory for one test, removed when dropped.
struct TempDir(PathBuf);
impl TempDir {
    fn new(name: &str) -> Self {
        let d = std::env::temp_dir().join(format!("decayfab-mapping-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        TempDir(d)
    }
    fn path(&self, file: &str) -> PathBuf {
        self.0.join(file)
    }
}
impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// 4 × 3 px on 8 × 3 mm at (−4, 0): pixel (i, j) centre = (−3 + 2i, 2.5 − j).
fn rect() -> Rect {
    Rect::new(v(-4.0, 0.0), 8.0, 3.0)
}
fn centre(i: u32, j: u32) -> DVec2 {
    v(-3.0 + 2.0 * i as f64, 2.5 - j as f64)
}

const G8: [u8; 12] = [0, 10, 20, 30, 40, 50, 60, 70, 255, 128, 1, 254];
const G16: [u16; 12] = [0, 1000, 2000, 65535, 4000, 5000, 6000, 7000, 65534, 32768, 1, 12345];

fn check_grey(s: &ImageSource, vals: &[f64]) {
    assert_eq!((s.width(), s.height()), (4, 3));
    for j in 0..3 {
        for i in 0..4 {
            let want = vals[(j * 4 + i) as usize];
            assert_eq!(s.density(centre(i, j)), want, "pixel ({i}, {j})");
        }
    }
    // Bilinear midpoints: between (0,0) and (1,0); centre of (1..2, 0..1).
    let m = s.density(v(-2.0, 2.5));
    assert!((m - (vals[0] + vals[1]) / 2.0).abs() < 1e-15, "{m}");
    let m = s.density(v(0.0, 2.0));
    assert!((m - (vals[1] + vals[2] + vals[5] + vals[6]) / 4.0).abs() < 1e-15, "{m}");
}

#[test]
fn png_and_tiff_grey_8_and_16_bit_round_trip() {
    let dir = TempDir::new("grey");
    let g8: ImageBuffer<Luma<u8>, Vec<u8>> = ImageBuffer::from_raw(4, 3, G8.to_vec()).unwrap();
    let g16: ImageBuffer<Luma<u16>, Vec<u16>> = ImageBuffer::from_raw(4, 3, G16.to_vec()).unwrap();
    g8.save(dir.path("g8.png")).unwrap();
    g16.save(dir.path("g16.png")).unwrap();
    g16.save(dir.path("g16.tiff")).unwrap();
    g8.save(dir.path("g8.tif")).unwrap();
    let v8: Vec<f64> = G8.iter().map(|&x| x as f64 / 255.0).collect();
    let v16: Vec<f64> = G16.iter().map(|&x| x as f64 / 65535.0).collect();
    let o = ImageOptions::default();
    check_grey(&ImageSource::open(dir.path("g8.png"), rect(), o).unwrap(), &v8);
    check_grey(&ImageSource::open(dir.path("g8.tif"), rect(), o).unwrap(), &v8);
    check_grey(&ImageSource::open(dir.path("g16.png"), rect(), o).unwrap(), &v16);
    check_grey(&ImageSource::open(dir.path("g16.tiff"), rect(), o).unwrap(), &v16);
    // From bytes in memory, and the file name does not matter (content decides).
    let bytes = std::fs::read(dir.path("g16.tiff")).unwrap();
    check_grey(&ImageSource::from_bytes(&bytes, rect(), o).unwrap(), &v16);
    std::fs::copy(dir.path("g16.png"), dir.path("misnamed.jpg")).unwrap();
    check_grey(&ImageSource::open(dir.path("misnamed.jpg"), rect(), o).unwrap(), &v16);
    // Same as the raw-buffer constructors.
    let raw = ImageSource::from_gray16(4, 3, &G16, rect(), o).unwrap();
    check_grey(&raw, &v16);
    check_grey(&ImageSource::from_gray8(4, 3, &G8, rect(), o).unwrap(), &v8);
    // Invert.
    let inv = ImageSource::open(dir.path("g8.png"), rect(), o.with_invert(true)).unwrap();
    check_grey(&inv, &v8.iter().map(|x| 1.0 - x).collect::<Vec<_>>());
    // Outside: clamp vs fill.
    let s = ImageSource::open(dir.path("g8.png"), rect(), o).unwrap();
    assert_eq!(s.density(v(-100.0, 2.5)), 0.0);
    assert_eq!(s.density(v(100.0, -100.0)), 254.0 / 255.0);
    let s = ImageSource::open(dir.path("g8.png"), rect(), o.with_outside(Outside::Fill(0.75))).unwrap();
    assert_eq!(s.density(v(-4.01, 2.5)), 0.75);
    assert_eq!(s.density(v(-3.0, 2.5)), 0.0);
}

#[test]
fn colour_is_converted_with_rec709_luma_and_alpha_is_documented() {
    let dir = TempDir::new("colour");
    let px: [[u8; 3]; 4] = [[255, 0, 0], [0, 255, 0], [0, 0, 255], [10, 200, 30]];
    let rgb: ImageBuffer<Rgb<u8>, Vec<u8>> = ImageBuffer::from_raw(4, 1, px.concat()).unwrap();
    rgb.save(dir.path("rgb.png")).unwrap();
    let r = Rect::new(v(0.0, 0.0), 4.0, 1.0);
    let s = ImageSource::open(dir.path("rgb.png"), r, ImageOptions::default()).unwrap();
    for (i, c) in px.iter().enumerate() {
        let want = (LUMA_WEIGHTS[0] * c[0] as f64 + LUMA_WEIGHTS[1] * c[1] as f64 + LUMA_WEIGHTS[2] * c[2] as f64) / 255.0;
        let got = s.density(v(i as f64 + 0.5, 0.5));
        assert!((got - want).abs() <= 0.5 / 65535.0 + 1e-15, "pixel {i}: {got} vs {want}");
    }
    assert!((s.density(v(0.5, 0.5)) - 0.2126).abs() < 1e-5);
    assert!((s.density(v(1.5, 0.5)) - 0.7152).abs() < 1e-5);
    assert!((s.density(v(2.5, 0.5)) - 0.0722).abs() < 1e-5);
    // 16-bit colour.
    let rgb16: ImageBuffer<Rgb<u16>, Vec<u16>> = ImageBuffer::from_raw(1, 1, vec![65535, 65535, 0]).unwrap();
    rgb16.save(dir.path("rgb16.png")).unwrap();
    let s = ImageSource::open(dir.path("rgb16.png"), r, ImageOptions::default()).unwrap();
    assert!((s.density(v(1.0, 0.5)) - (0.2126 + 0.7152)).abs() < 1e-5);
    // RGBA: alpha ignored by default, composited over a background on request.
    let rgba: ImageBuffer<Rgba<u8>, Vec<u8>> = ImageBuffer::from_raw(2, 1, vec![255, 255, 255, 0, 255, 255, 255, 51]).unwrap();
    rgba.save(dir.path("rgba.png")).unwrap();
    let r2 = Rect::new(v(0.0, 0.0), 2.0, 1.0);
    let s = ImageSource::open(dir.path("rgba.png"), r2, ImageOptions::default()).unwrap();
    assert_eq!(s.density(v(0.5, 0.5)), 1.0);
    let s = ImageSource::open(dir.path("rgba.png"), r2, ImageOptions::default().with_alpha(Alpha::OverBackground(0.0))).unwrap();
    assert_eq!(s.density(v(0.5, 0.5)), 0.0, "fully transparent over black");
    assert!((s.density(v(1.5, 0.5)) - 0.2).abs() < 1e-5, "alpha 51/255 = 0.2 over black");
    let la: ImageBuffer<LumaA<u16>, Vec<u16>> = ImageBuffer::from_raw(1, 1, vec![0, 0]).unwrap();
    la.save(dir.path("la16.png")).unwrap();
    let s = ImageSource::open(dir.path("la16.png"), r2, ImageOptions::default().with_alpha(Alpha::OverBackground(0.5))).unwrap();
    assert!((s.density(v(1.0, 0.5)) - 0.5).abs() < 1e-5);
    // JPEG: lossy, so only approximately; a flat grey stays close.
    let flat: ImageBuffer<Rgb<u8>, Vec<u8>> = ImageBuffer::from_pixel(16, 16, Rgb([128, 128, 128]));
    flat.save(dir.path("flat.jpg")).unwrap();
    let s = ImageSource::open(dir.path("flat.jpg"), Rect::new(v(0.0, 0.0), 16.0, 16.0), ImageOptions::default()).unwrap();
    assert_eq!((s.width(), s.height()), (16, 16));
    assert!((s.density(v(8.0, 8.0)) - 128.0 / 255.0).abs() < 3.0 / 255.0);
}

/// A PNG signature, an IHDR chunk with the given size (correct CRC) and an empty IDAT chunk.
fn png_header(width: u32, height: u32) -> Vec<u8> {
    fn crc32(bytes: &[u8]) -> u32 {
        let mut c = 0xFFFF_FFFFu32;
        for &b in bytes {
            c ^= b as u32;
            for _ in 0..8 {
                c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            }
        }
        !c
    }
    let mut chunk = b"IHDR".to_vec();
    chunk.extend_from_slice(&width.to_be_bytes());
    chunk.extend_from_slice(&height.to_be_bytes());
    chunk.extend_from_slice(&[8, 0, 0, 0, 0]);
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0D, 0x0A, 0x1A, 0x0A];
    out.extend_from_slice(&13u32.to_be_bytes());
    out.extend_from_slice(&chunk);
    out.extend_from_slice(&crc32(&chunk).to_be_bytes());
    // An empty IDAT so the header is read completely before the data runs out.
    out.extend_from_slice(&0u32.to_be_bytes());
    out.extend_from_slice(b"IDAT");
    out.extend_from_slice(&crc32(b"IDAT").to_be_bytes());
    out
}

#[test]
fn bad_files_give_specific_errors_with_the_path() {
    let dir = TempDir::new("bad");
    let o = ImageOptions::default();
    let r = rect();
    let open = |name: &str| ImageSource::open(dir.path(name), r, o).unwrap_err();
    let is_format = |e: &Error, name: &str, what: &str| match e {
        Error::Format { path, message } => path.ends_with(name) && message.contains(what),
        _ => false,
    };
    // Missing file → Io with the path.
    let e = open("missing.png");
    assert!(matches!(&e, Error::Io { path, .. } if path.ends_with("missing.png")), "{e}");
    // A directory is not readable as a file → Io.
    std::fs::create_dir(dir.path("adir.png")).unwrap();
    assert!(matches!(open("adir.png"), Error::Io { .. }));
    // Empty.
    std::fs::write(dir.path("empty.png"), b"").unwrap();
    let e = open("empty.png");
    assert!(is_format(&e, "empty.png", "empty"), "{e}");
    // Garbage.
    std::fs::write(dir.path("garbage.png"), b"this is not an image at all, just text\n").unwrap();
    let e = open("garbage.png");
    assert!(is_format(&e, "garbage.png", "not a recognised image"), "{e}");
    // Truncated PNG, 16-bit TIFF and JPEG.
    let g16: ImageBuffer<Luma<u16>, Vec<u16>> = ImageBuffer::from_fn(64, 64, |x, y| Luma([(x * 1000 + y) as u16]));
    g16.save(dir.path("full.png")).unwrap();
    g16.save(dir.path("full.tiff")).unwrap();
    let rgb: ImageBuffer<Rgb<u8>, Vec<u8>> = ImageBuffer::from_fn(64, 64, |x, y| Rgb([x as u8, y as u8, 7]));
    rgb.save(dir.path("full.jpg")).unwrap();
    for name in ["full.png", "full.tiff", "full.jpg"] {
        let bytes = std::fs::read(dir.path(name)).unwrap();
        for keep in [bytes.len() / 2, 40, 9] {
            let t = format!("cut{keep}-{name}");
            std::fs::write(dir.path(&t), &bytes[..keep]).unwrap();
            let e = open(&t);
            assert!(is_format(&e, &t, ""), "{t}: {e}");
        }
        // Corrupt the middle.
        let mut bad = bytes.clone();
        let n = bad.len();
        for b in &mut bad[n / 3..n / 3 + 64.min(n / 3)] {
            *b ^= 0x5A;
        }
        let t = format!("corrupt-{name}");
        std::fs::write(dir.path(&t), &bad).unwrap();
        // Corruption inside image data may decode to other pixels (JPEG, uncompressed TIFF);
        // what matters is no panic and, on failure, a Format error naming the file.
        if let Err(e) = ImageSource::open(dir.path(&t), r, o) {
            assert!(is_format(&e, &t, ""), "{t}: {e}");
        }
    }
    // Other formats are recognised but unsupported.
    std::fs::write(dir.path("anim.png"), b"GIF89a\x01\x00\x01\x00\x00\x00\x00;").unwrap();
    let e = open("anim.png");
    assert!(is_format(&e, "anim.png", "unsupported image format"), "{e}");
    std::fs::write(dir.path("pic.bmp"), b"BM\x3a\x00\x00\x00\x00\x00\x00\x00\x36\x00\x00\x00").unwrap();
    assert!(is_format(&open("pic.bmp"), "pic.bmp", "unsupported"));
    // Zero-size PNG header, and a header claiming more than the pixel limit.
    std::fs::write(dir.path("zero.png"), png_header(0, 5)).unwrap();
    assert!(is_format(&open("zero.png"), "zero.png", ""));
    std::fs::write(dir.path("huge.png"), png_header(1 << 15, 1 << 14)).unwrap();
    let e = open("huge.png");
    assert!(is_format(&e, "huge.png", "exceeds the limit"), "{e}");
    // From memory: errors name "<memory>".
    let e = ImageSource::from_bytes(&[], r, o).unwrap_err();
    assert!(matches!(&e, Error::Format { path, .. } if path == "<memory>"), "{e}");
    let e = ImageSource::from_bytes(&png_header(3, 3), r, o).unwrap_err();
    assert!(matches!(&e, Error::Format { path, .. } if path == "<memory>"), "{e}");
    // Bad rectangle is checked before the file is read.
    let e = ImageSource::open(dir.path("missing.png"), Rect::new(v(0.0, 0.0), -1.0, 1.0), o).unwrap_err();
    assert!(e.to_string().contains("rect.width_mm"), "{e}");
}

#[test]
fn preview_png_files_have_known_pixels_and_stable_bytes() {
    let dir = TempDir::new("preview");
    // A point source at (5, 5), radius 5, linear: ρ(centre) = 1; 2.5 mm away = ½.
    let map = PointSource::new(v(5.0, 5.0), RadialProfile::new(5.0).with_falloff(Falloff::Linear)).unwrap();
    let r = Rect::new(v(0.0, 0.0), 10.0, 10.0);
    write_preview_png(dir.path("a.png"), &map, r, 0.5).unwrap();
    write_preview_png(dir.path("b.png"), &map, r, 0.5).unwrap();
    let a = std::fs::read(dir.path("a.png")).unwrap();
    assert_eq!(a, std::fs::read(dir.path("b.png")).unwrap(), "same bytes twice");
    let img = image::load_from_memory(&a).unwrap();
    assert_eq!(img.color(), image::ColorType::L8);
    let img = img.to_luma8();
    assert_eq!(img.dimensions(), (20, 20));
    // Pixel (9, 9) has centre (4.75, 5.25): distance √0.125 → ρ = 1 − 0.0707.
    let d = 0.125f64.sqrt();
    assert_eq!(img.get_pixel(9, 9).0[0], (255.0 * (1.0 - d / 5.0)).round() as u8);
    // Pixel (4, 9): centre (2.25, 5.25), distance √(2.75² + 0.25²).
    let d = (2.75f64 * 2.75 + 0.0625).sqrt();
    assert_eq!(img.get_pixel(4, 9).0[0], (255.0 * (1.0 - d / 5.0)).round() as u8);
    assert_eq!(img.get_pixel(0, 0).0[0], 0);
    // Shape preview: RGBA with transparent outside.
    let shape = TargetShape::circle(v(5.0, 5.0), 5.0, 128).unwrap();
    write_shape_preview_png(dir.path("s.png"), &map, &shape, 0.5).unwrap();
    let s = image::open(dir.path("s.png")).unwrap();
    assert_eq!(s.color(), image::ColorType::Rgba8);
    let s = s.to_rgba8();
    assert_eq!(s.dimensions(), (20, 20));
    assert_eq!(s.get_pixel(0, 0).0, [0, 0, 0, 0]);
    let g = img.get_pixel(9, 9).0[0];
    assert_eq!(s.get_pixel(9, 9).0, [g, g, g, 255]);
    // Writing into a missing directory → Io with the path.
    let e = write_preview_png(dir.path("no/such/dir.png"), &map, r, 0.5).unwrap_err();
    assert!(matches!(&e, Error::Io { path, .. } if path.ends_with("dir.png")), "{e}");
    // Previewing an image source reproduces its pixels when the pitches agree (2 mm pixels).
    let square_px = Rect::new(v(-4.0, 0.0), 8.0, 6.0);
    let src = ImageSource::from_gray8(4, 3, &G8, square_px, ImageOptions::default()).unwrap();
    let back = preview(&src, square_px, 2.0).unwrap();
    assert_eq!(back.dimensions(), (4, 3));
    assert_eq!(back.as_raw().as_slice(), &G8[..]);
    // At 1 mm/px each source pixel becomes 2 × 2, and the top-left one keeps its value.
    let fine = preview(&src, square_px, 1.0).unwrap();
    assert_eq!(fine.dimensions(), (8, 6));
    assert_eq!(fine.get_pixel(0, 0).0[0], G8[0]);
    assert_eq!(fine.get_pixel(7, 5).0[0], G8[11]);
}
