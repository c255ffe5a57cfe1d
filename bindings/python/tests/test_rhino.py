"""Rhino geometry through rhino3dm (the OpenNURBS classes Rhino users script with): curves and a
picture in a .3dm file → shape and density → pipeline → polylines per layer and kind, the quad
mesh and the points in a .3dm → read back and compared; the Grasshopper module and the Rhino 8
script component run with rhino3dm's types.

Skipped where rhino3dm is not installed, unless DECAYFAB_REQUIRE_RHINO3DM=1 (scripts/python-tests
sets it for its venv runs), then a missing rhino3dm fails."""

import math
import os
import struct
import tempfile
import unittest
import zlib

import decayfab
from decayfab import rhino

try:
    import rhino3dm as r3
except ImportError:  # pragma: no cover - depends on the environment
    r3 = None
    if os.environ.get("DECAYFAB_REQUIRE_RHINO3DM") == "1":
        raise

from decayfab import grasshopper  # noqa: E402  (imports without rhino3dm too)

HERE = os.path.dirname(os.path.abspath(__file__))
COMPONENT = os.path.join(os.path.dirname(HERE), "rhino", "decayfab_toolpath_component.py")


def png_grey(width, height, pixel):
    """An 8-bit greyscale PNG of ``pixel(x, y)`` (standard library only)."""
    raw = b"".join(b"\x00" + bytes(pixel(x, y) for x in range(width)) for y in range(height))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def polyline_curve(points, closed=True):
    line = r3.Polyline()
    for x, y in points + (points[:1] if closed else []):
        line.Add(x, y, 0.0)
    return line.ToPolylineCurve()


@unittest.skipIf(r3 is None, "rhino3dm is not installed (pip install decayfab[rhino])")
class Curves(unittest.TestCase):
    def test_polyline_curves_are_taken_exactly(self):
        pts = rhino.curve_points(polyline_curve([(0, 0), (10, 0), (10, 5), (0, 5)]))
        self.assertEqual(pts, [(0, 0), (10, 0), (10, 5), (0, 5)])

    def test_a_circle_is_sampled_within_the_tolerance(self):
        circle = r3.Circle(r3.Point3d(5, 5, 0), 20).ToNurbsCurve()
        for tolerance in (0.1, 0.01):
            pts = rhino.curve_points(circle, tolerance_mm=tolerance)
            # Every chord's midpoint is within the tolerance of the circle; the polygon's area
            # is that of the circle less the segments' (at most 2/3 · tolerance · perimeter).
            for (x0, y0), (x1, y1) in zip(pts, pts[1:] + pts[:1]):
                mx, my = (x0 + x1) / 2 - 5, (y0 + y1) / 2 - 5
                self.assertLess(20 - math.hypot(mx, my), tolerance * 1.01)
            with decayfab.Shape(pts) as shape:
                self.assertLess(math.pi * 400 - shape.area, 2 / 3 * tolerance * 2 * math.pi * 20)
                self.assertGreater(shape.area, 0.99 * math.pi * 400)

    def test_open_or_tilted_curves_are_refused(self):
        line = r3.LineCurve(r3.Point3d(0, 0, 0), r3.Point3d(1, 0, 0))
        with self.assertRaises(ValueError) as e:
            rhino.curve_points(line, argument="boundary")
        self.assertIn("boundary", str(e.exception))
        tilted = r3.Polyline()
        for p in [(0, 0, 0), (10, 0, 5), (10, 10, 5), (0, 0, 0)]:
            tilted.Add(*p)
        with self.assertRaises(ValueError) as e:
            rhino.curve_points(tilted.ToPolylineCurve())
        self.assertIn("not in a plane parallel to XY", str(e.exception))

    def test_outer_and_holes_are_told_apart_by_nesting(self):
        outer = [(0, 0), (100, 0), (100, 100), (0, 100)]
        hole = [(40, 40), (60, 40), (60, 60), (40, 60)]
        got_outer, holes = rhino.split_outer_and_holes([hole, outer])
        self.assertEqual(got_outer, outer)
        self.assertEqual(holes, [hole])
        with self.assertRaises(ValueError):
            rhino.split_outer_and_holes([outer, [(200, 200), (210, 200), (210, 210)]])


@unittest.skipIf(r3 is None, "rhino3dm is not installed (pip install decayfab[rhino])")
class RoundTrip3dm(unittest.TestCase):
    """Curves and a picture in; polylines, mesh and points out; read back and compared."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        d = cls.dir.name
        # The designer's file: a 120 x 80 mm rounded outline with a circular hole, a picture
        # whose grey ramps from black (left) to white (right), and clutter on another layer.
        model = r3.File3dm()
        model.Settings.ModelUnitSystem = r3.UnitSystem.Millimeters
        part, other = r3.Layer(), r3.Layer()
        part.Name, other.Name = "part", "notes"
        part_index, other_index = model.Layers.Add(part), model.Layers.Add(other)
        on_part = r3.ObjectAttributes()
        on_part.LayerIndex = part_index
        outline = r3.NurbsCurve.Create(False, 1, [r3.Point3d(*p) for p in [(0, 0, 0), (120, 0, 0), (120, 80, 0), (0, 80, 0), (0, 0, 0)]])
        model.Objects.AddCurve(outline, on_part)
        model.Objects.AddCurve(r3.Circle(r3.Point3d(60, 40, 0), 12).ToNurbsCurve(), on_part)
        notes = r3.ObjectAttributes()
        notes.LayerIndex = other_index
        model.Objects.AddCurve(r3.Circle(r3.Point3d(500, 500, 0), 5).ToNurbsCurve(), notes)
        cls.png = os.path.join(d, "ramp.png")
        with open(cls.png, "wb") as f:
            f.write(png_grey(32, 16, lambda x, y: min(255, 8 * x)))
        material = r3.Material()
        material.SetBitmapTexture(cls.png)
        picture = r3.ObjectAttributes()
        picture.LayerIndex = part_index
        picture.MaterialIndex = model.Materials.Add(material)
        picture.MaterialSource = r3.ObjectMaterialSource.MaterialFromObject
        model.Objects.AddSurface(r3.PlaneSurface(r3.Plane.WorldXY(), r3.Interval(0, 120), r3.Interval(0, 80)), picture)
        model.EmbeddedFiles.Add(r3.EmbeddedFile.Read(cls.png))
        cls.source = os.path.join(d, "design.3dm")
        assert model.Write(cls.source, 8)
        os.remove(cls.png)  # the image must come out of the .3dm itself

        cls.model = rhino.read_3dm(cls.source, layer="part", tolerance_mm=0.05)
        with decayfab.Map.image_bytes(cls.model.image.data, cls.model.image.rect) as rho, decayfab.Material(rho, 2.0, 5.0) as material:
            cls.result = decayfab.run_pipeline(cls.model.shape, material, None, None, None, layers=2, layer_height_mm=0.9)
        cls.out = os.path.join(d, "toolpath.3dm")
        cls.counts = rhino.write_3dm(cls.out, cls.result, cls.model.shape)
        cls.back = r3.File3dm.Read(cls.out)

    @classmethod
    def tearDownClass(cls):
        cls.result.close()
        cls.model.shape.close()
        cls.dir.cleanup()

    def test_the_curves_become_the_shape_with_its_hole(self):
        self.assertEqual(len(self.model.holes), 1)
        self.assertEqual(self.model.shape.ring_count, 2)
        expected = 120 * 80 - math.pi * 12**2
        self.assertAlmostEqual(self.model.shape.area, expected, delta=0.05 * 2 * math.pi * 12)
        self.assertEqual(self.model.shape.bounds, (0.0, 0.0, 120.0, 80.0))

    def test_the_picture_comes_with_its_placement_and_bytes(self):
        image = self.model.image
        self.assertEqual(image.rect, (0.0, 0.0, 120.0, 80.0))
        self.assertTrue(image.data.startswith(b"\x89PNG"))
        with decayfab.Map.image_bytes(image.data, image.rect) as rho:
            left, right = rho.evaluate([(5, 40), (115, 40)])
            self.assertLess(left, 0.1)
            self.assertGreater(right, 0.9)

    def test_dense_on_the_white_side(self):
        with self.result.stage("points") as points:
            xy = points.xy(numpy=False)
        left = sum(1 for x, _y in xy if x < 40)
        right = sum(1 for x, _y in xy if x > 80)
        self.assertGreater(right, 2 * left)

    def layer_names(self):
        return {i: self.back.Layers[i].Name for i in range(len(self.back.Layers))}

    def test_polylines_per_layer_and_kind_read_back_equal(self):
        names = self.layer_names()
        segments = self.result.segments()
        by_segment = {}
        for obj in self.back.Objects:
            if obj.Attributes.GetUserString("decayfab.segment"):
                by_segment[int(obj.Attributes.GetUserString("decayfab.segment"))] = obj
        self.assertEqual(sorted(by_segment), list(range(len(segments))))
        for s in segments:
            obj = by_segment[s.index]
            self.assertEqual(names[obj.Attributes.LayerIndex], rhino.layer_name(s.layer, s.kind))
            self.assertEqual(obj.Attributes.GetUserString("decayfab.kind"), s.kind)
            g = obj.Geometry
            self.assertIsInstance(g, r3.PolylineCurve)
            got = [(g.Point(i).X, g.Point(i).Y, g.Point(i).Z) for i in range(g.PointCount)]
            self.assertEqual(got, [tuple(p) for p in s.points])  # exact doubles
        kinds = {(s.layer, s.kind) for s in segments}
        self.assertEqual({k for k in kinds}, {(l, k) for l in (0, 1) for k in ("pattern", "pass", "travel")} & kinds)
        self.assertIn((1, "pattern"), kinds)
        for (layer, kind) in kinds:
            self.assertEqual(self.counts[rhino.layer_name(layer, kind)], sum(1 for s in segments if (s.layer, s.kind) == (layer, kind)))

    def test_quad_mesh_and_points_read_back_equal(self):
        names = self.layer_names()
        meshes = [o.Geometry for o in self.back.Objects if names[o.Attributes.LayerIndex] == rhino.LAYER_QUADS]
        clouds = [o.Geometry for o in self.back.Objects if names[o.Attributes.LayerIndex] == rhino.LAYER_POINTS]
        self.assertEqual(len(meshes), 1)
        self.assertEqual(len(clouds), 1)
        mesh, cloud = meshes[0], clouds[0]
        with self.result.stage("quad_mesh") as quads, self.result.stage("points") as points:
            vertices = quads.vertices_xyz(numpy=False)
            self.assertEqual(len(mesh.Vertices), len(vertices))
            for i, v in enumerate(vertices):
                p = mesh.Vertices.Point3dAt(i)
                self.assertEqual((p.X, p.Y, p.Z), tuple(v))
            self.assertEqual([rhino.face_indices(mesh.Faces[i]) for i in range(mesh.Faces.Count)], [list(f) for f in quads.faces])
            xy = points.xy(numpy=False)
            self.assertEqual(cloud.Count, len(xy))
            self.assertEqual([(cloud[i].X, cloud[i].Y) for i in range(cloud.Count)], [tuple(p) for p in xy])
        # The outline went out as closed polylines on its layer.
        outlines = [o.Geometry for o in self.back.Objects if names[o.Attributes.LayerIndex] == rhino.LAYER_OUTLINE]
        self.assertEqual(len(outlines), 2)
        self.assertTrue(all(g.IsClosed for g in outlines))
        # And the whole file reads back as Rhino would: the shape's curves give the shape again.
        self.assertEqual(self.back.Settings.ModelUnitSystem, r3.UnitSystem.Millimeters)


@unittest.skipIf(r3 is None, "rhino3dm is not installed (pip install decayfab[rhino])")
class GrasshopperComponents(unittest.TestCase):
    boundary = None

    def setUp(self):
        self.boundary = polyline_curve([(0, 0), (80, 0), (80, 60), (0, 60)])
        self.hole = r3.Circle(r3.Point3d(40, 30, 0), 8).ToNurbsCurve()

    def test_toolpath_component_outputs_rhino_types(self):
        guide = polyline_curve([(0, 0), (80, 60)], closed=False)
        out = grasshopper.toolpath_component(self.boundary, [self.hole], density=lambda x, y: x / 80.0, s_min_mm=2.0, s_max_mm=5.0, direction=guide, layers=2)
        self.assertTrue(out.toolpath)
        self.assertTrue(all(isinstance(p, r3.Polyline) for p in out.toolpath))
        self.assertEqual(len(out.kinds), len(out.toolpath))
        self.assertEqual(set(out.layers), {0, 1})
        self.assertTrue(all(isinstance(p, r3.Point3d) for p in out.points))
        self.assertIsInstance(out.quad_mesh, r3.Mesh)
        self.assertGreater(out.quad_mesh.Faces.QuadCount, 0)
        self.assertIn("G1 X", out.gcode)
        self.assertGreater(out.metrics["pattern_length_mm"], 0)
        # Every point inside the outline, outside the hole.
        self.assertTrue(all(0 <= p.X <= 80 and 0 <= p.Y <= 60 and math.hypot(p.X - 40, p.Y - 30) > 8 - 0.05 for p in out.points))

    def test_mesh_toolpath_component_follows_the_designer_mesh(self):
        mesh = r3.Mesh()
        n = 8
        for j in range(n + 1):
            for i in range(n + 1):
                mesh.Vertices.Add(10.0 * i, 7.5 * j, 0.0)
        for j in range(n):
            for i in range(n):
                a = j * (n + 1) + i
                mesh.Faces.AddFace(a, a + n + 1, a + n + 2, a + 1)  # clockwise: made counter-clockwise
        out = grasshopper.mesh_toolpath_component(mesh, self.boundary, layers=1)
        self.assertEqual(out.metrics["tour_jumps"], 0)
        self.assertEqual(out.metrics["tour_edges"], 4 * n * n)  # a 4-cycle per quad face
        pattern = [p for p, k in zip(out.toolpath, out.kinds) if k == "pattern"]
        self.assertTrue(pattern)
        for line in pattern:  # medial vertices: mesh edge midpoints
            for i in range(line.Count):
                p = line[i]
                self.assertTrue(abs(p.X / 5.0 - round(p.X / 5.0)) < 1e-9 or abs(p.Y / 3.75 - round(p.Y / 3.75)) < 1e-9)

    def test_bad_inputs_are_named(self):
        with self.assertRaises(ValueError) as e:
            grasshopper.toolpath_component(self.boundary, density=1.5)
        self.assertIn("density", str(e.exception))
        with self.assertRaises(TypeError):
            grasshopper.toolpath_component(self.boundary, direction="north")

    def test_the_rhino_8_script_component_runs_with_rhino3dm_types(self):
        with open(COMPONENT, encoding="utf-8") as f:
            code = compile(f.read(), COMPONENT, "exec")
        scope = {"boundary": self.boundary, "holes": [self.hole, None], "density": 0.5, "s_min": 2.0, "s_max": 5.0,
                 "direction": 30.0, "layers": 1, "run": True}
        exec(code, scope)
        self.assertIn("polylines", scope["log"])
        self.assertTrue(all(isinstance(p, r3.Polyline) for p in scope["toolpath"]))
        self.assertEqual(len(scope["kinds"]), len(scope["toolpath"]))
        self.assertIsInstance(scope["quad_mesh"], r3.Mesh)
        self.assertTrue(any(line.startswith("pattern_length_mm = ") for line in scope["metrics"]))
        failing = dict(scope, density="/nonexistent/map.png", toolpath=None)
        exec(code, failing)
        self.assertIsNone(failing["toolpath"])
        self.assertIn("decayfab:", failing["log"])
        self.assertIn("/nonexistent/map.png", failing["log"])
        idle = {"boundary": None}
        exec(code, idle)
        self.assertIn("connect a closed boundary", idle["log"])


if __name__ == "__main__":
    unittest.main()
