//! OBJ/OFF round trips and malformed files; SVG structure and determinism.

use decayfab::io::{self, Svg, SvgStyle};
use decayfab::mesh::PolyMesh;
use decayfab::shape::TargetShape;
use decayfab::triangulation::{triangulate, TriangulationOptions};
use decayfab::{DVec2, Error, Progress};
use rand::{Rng, SeedableRng};

fn v(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}

fn tri_mesh() -> (TargetShape, PolyMesh) {
    let s =
        TargetShape::new(&[v(0., 0.), v(10., 0.), v(10., 10.), v(0., 10.)], &[vec![v(4., 4.), v(6., 4.), v(6., 6.), v(4., 6.)]]).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    // awkward decimals: exercise shortest round-trip formatting
    let pts: Vec<DVec2> = (0..300).map(|_| v(rng.random::<f64>() * 10.0, rng.random::<f64>() * 10.0 / 3.0)).collect();
    let t = triangulate(&s, &pts, &|_| 0.7, &TriangulationOptions::default(), &mut Progress::none()).unwrap();
    (s, t.mesh)
}

fn mixed_mesh() -> PolyMesh {
    let p = vec![v(0., 0.), v(1.0 / 3.0, 0.), v(1.0 / 3.0, 0.1), v(0., 0.1), v(0.7, 0.05), v(0.5, 0.3), v(0.1, 0.25)];
    PolyMesh::from_polygons(p, &[vec![0, 1, 2, 3], vec![1, 4, 2], vec![2, 4, 5, 6, 3]]).unwrap()
}

fn tmp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("decayfab-mesh-io-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

#[test]
fn obj_and_off_round_trip_exactly() {
    let (_, t) = tri_mesh();
    for m in [t, mixed_mesh()] {
        let obj = io::read_obj_str(&io::write_obj_string(&m), "mem.obj").unwrap();
        assert_eq!(obj.positions(), m.positions(), "positions bit-exact");
        assert_eq!(obj.to_faces(), m.to_faces());
        let off = io::read_off_str(&io::write_off_string(&m), "mem.off").unwrap();
        assert_eq!(off.positions(), m.positions());
        assert_eq!(off.to_faces(), m.to_faces());
        // a from_faces mesh is reproduced completely
        assert_eq!(io::read_obj_str(&io::write_obj_string(&obj), "x").unwrap(), obj);
        // files
        let (po, pf) = (tmp("m.obj"), tmp("m.off"));
        io::write_obj(&m, &po).unwrap();
        io::write_off(&m, &pf).unwrap();
        assert_eq!(io::read_obj(&po).unwrap().to_faces(), m.to_faces());
        assert_eq!(io::read_off(&pf).unwrap().to_faces(), m.to_faces());
    }
    let m = mixed_mesh();
    assert_eq!(io::read_obj(tmp("m.obj")).unwrap().face_degree_histogram(), vec![0, 0, 0, 1, 1, 1]);
    let _ = m;
}

#[test]
fn obj_extras_are_tolerated() {
    let text = "# c\no square\nv 0 0 0\nv 1 0 0\nv 1 1\nvn 0 0 1\nv 0 1 0\nf 1/1/1 2//1 3 -1\n";
    let m = io::read_obj_str(text, "x.obj").unwrap();
    assert_eq!(m.to_faces().face(0), &[0, 1, 2, 3]);
}

fn format_err(r: decayfab::Result<PolyMesh>) -> String {
    match r {
        Err(e @ Error::Format { .. }) => e.to_string(),
        Err(e) => panic!("expected a Format error, got {e}"),
        Ok(_) => panic!("malformed file accepted"),
    }
}

#[test]
fn malformed_obj_files() {
    let cases = [
        ("v 0 0 0\nv 1 x 0\n", "line 2"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "out of range"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", "at least 3"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a\n", "line 4"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 3 2\n", "clockwise"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n", "directed edge"),
        ("v 0 0 1\n", "z = 1"),
        ("v 0 inf 0\n", "not finite"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 0\nf 1 2 3\n", "not used"),
        ("v 0 0 0\n", "not used"),
        ("v\n", "missing x"),
    ];
    for (text, want) in cases {
        let e = format_err(io::read_obj_str(text, "bad.obj"));
        assert!(e.contains("bad.obj") && e.contains(want), "{text:?}: {e}");
    }
    assert!(matches!(io::read_obj("/nonexistent/dir/x.obj"), Err(Error::Io { .. })));
}

#[test]
fn malformed_off_files() {
    let cases = [
        ("", "empty"),
        ("PLY\n", "expected `OFF`"),
        ("OFF\n", "counts"),
        ("OFF\n3 x 0\n", "face count"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n", "vertices"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "out of range"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "fewer"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "at least 3"),
        ("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n", "after 1 faces"),
        ("OFF\n3 1 0\n0 0 0\n1 q 0\n0 1 0\n3 0 1 2\n", "line 4"),
        ("OFF\n3 1 0\n0 0 0\n1 0 2\n0 1 0\n3 0 1 2\n", "z = 2"),
        ("OFF\n99999999999 1 0\n", "exceed"),
        ("OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 0\n3 0 1 2\n3 0 2 3\n3 0 3 1\n", "after 2 faces"),
        ("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 1 3\n", "directed edge"),
    ];
    for (text, want) in cases {
        let e = format_err(io::read_off_str(text, "bad.off"));
        assert!(e.contains("bad.off") && e.contains(want), "{text:?}: {e}");
    }
    assert!(matches!(io::read_off("/nonexistent/dir/x.off"), Err(Error::Io { .. })));
    // header on one line with counts, and comments
    let m = io::read_off_str("OFF 3 1 0 # c\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ok.off").unwrap();
    assert_eq!(m.num_faces(), 1);
}

/// Minimal XML well-formedness: tags balance, attributes quoted; returns element names.
fn xml_elements(s: &str) -> Vec<String> {
    let mut stack: Vec<String> = Vec::new();
    let mut names = Vec::new();
    let mut rest = s;
    while let Some(i) = rest.find('<') {
        let j = rest[i..].find('>').expect("unclosed tag") + i;
        let tag = &rest[i + 1..j];
        rest = &rest[j + 1..];
        if tag.starts_with('?') {
            continue;
        }
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name), "mismatched </{name}>");
            continue;
        }
        assert_eq!(tag.matches('"').count() % 2, 0, "unbalanced quotes in <{tag}>");
        let name = tag.split_whitespace().next().unwrap().trim_end_matches('/').to_string();
        names.push(name.clone());
        if !tag.ends_with('/') {
            stack.push(name);
        }
    }
    assert!(stack.is_empty(), "unclosed elements {stack:?}");
    names
}

fn count(names: &[String], n: &str) -> usize {
    names.iter().filter(|x| *x == n).count()
}

#[test]
fn svg_previews() {
    let (s, m) = tri_mesh();
    let a = io::mesh_svg(&s, &m, 0.05);
    assert_eq!(a, io::mesh_svg(&s, &m, 0.05), "deterministic");
    let names = xml_elements(&a);
    assert_eq!(count(&names, "svg"), 1);
    assert_eq!(count(&names, "polygon"), m.num_faces());
    assert_eq!(count(&names, "path"), 1, "shape with holes as one evenodd path");
    assert!(a.contains("fill-rule=\"evenodd\"") && a.contains("viewBox=\"-0.5 -10.5 11 11\"") && a.contains("width=\"11mm\""));
    assert!(a.contains("id=\"triangles\"") && a.contains("id=\"quads\""));
    // mixed: tri and quad tinted differently
    let mx = mixed_mesh();
    let b = io::mesh_svg(&s, &mx, 0.05);
    let names = xml_elements(&b);
    assert_eq!(count(&names, "polygon"), 3);
    let tri_group = &b[b.find("id=\"triangles\"").unwrap()..b.find("id=\"quads\"").unwrap()];
    assert_eq!(tri_group.matches("<polygon").count(), 1);
    assert!(tri_group.contains(io::svg::FACE_COLORS[0]));
    // y flipped: the vertex (1/3, 0.1) is written at y = -0.1
    assert!(b.contains("0.3333,-0.1"));
    let pts = vec![v(1., 1.), v(2., 3.), v(5., 5.)];
    let p = io::points_svg(&s, &pts, 0.1);
    assert_eq!(count(&xml_elements(&p), "circle"), 3);
    let f = tmp("p.svg");
    io::write_points_svg(&f, &s, &pts, 0.1).unwrap();
    assert_eq!(std::fs::read_to_string(&f).unwrap(), p);
    io::write_mesh_svg(tmp("m.svg"), &s, &m, 0.05).unwrap();
}

#[test]
fn svg_builder() {
    let mut svg = Svg::new(v(0., 0.), v(10., 5.), 1.0);
    svg.begin_group("layer-1", Some(&SvgStyle::stroke("red", 0.3)))
        .polyline(&[v(0., 0.), v(10., 5.)], false, None)
        .circle(v(1., 2.), 0.5, Some(&SvgStyle::fill("blue").with_opacity(0.5)))
        .text(v(1., 1.), 2.0, "a<b & \"c\"");
    svg.begin_group("nested", None).polyline(&[v(0., 0.), v(1., 0.), v(0., 1.)], true, None);
    let out = svg.finish();
    let names = xml_elements(&out);
    assert_eq!(count(&names, "g"), 2);
    assert_eq!((count(&names, "polyline"), count(&names, "polygon"), count(&names, "circle"), count(&names, "text")), (1, 1, 1, 1));
    assert!(out.contains("a&lt;b &amp; &quot;c&quot;"));
    assert!(out.contains("stroke-width=\"0.3\"") && out.contains("opacity=\"0.5\""));
    assert!(out.contains("viewBox=\"-1 -6 12 7\""));
    assert_eq!(io::svg::num(-0.00001), "0");
    assert_eq!(io::svg::num(2.50), "2.5");
}
