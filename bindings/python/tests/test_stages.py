"""Every stage of the C API from Python, one call after another as a host would chain them,
checked against invariants and known answers; and the pipeline result's stage outputs."""

import math
import os
import tempfile
import unittest
from array import array

import decayfab
from decayfab import constants as C
from decayfab._util import numpy_module


def square(size=60.0):
    return [(0, 0), (size, 0), (size, size), (0, size)]


class Chain(unittest.TestCase):
    """dither → triangulate → align → quadrangulate → medial graph → tour → toolpath."""

    @classmethod
    def setUpClass(cls):
        cls.shape = decayfab.Shape(square(), [[(25, 25), (25, 35), (35, 35), (35, 25)]])
        cls.rho = decayfab.Map.point((30, 30), radius=30, floor=0.2)
        cls.material = decayfab.Material(cls.rho, 1.5, 4.0)
        cls.field = decayfab.Field.constant(10.0)
        cls.medial_field = cls.field.rotated(45.0)
        cls.fractions = []
        cls.points = decayfab.dither(cls.shape, cls.material, progress=cls.fractions.append, seed=7)
        cls.triangles = decayfab.triangulate(cls.shape, cls.points, even_boundary=1)
        cls.aligned = decayfab.align(cls.triangles, cls.shape, cls.medial_field)
        cls.quads = decayfab.quadrangulate(cls.aligned, cls.medial_field)
        cls.graph = decayfab.Graph.medial(cls.quads)
        cls.tour = decayfab.tour(cls.graph)
        cls.path = decayfab.toolpath(cls.graph, cls.tour, cls.shape, layers=3, layer_height_mm=0.8, extra_pass=C.DECAYFAB_EXTRA_PASS_BOUNDING_BOX)

    @classmethod
    def tearDownClass(cls):
        for h in (cls.path, cls.tour, cls.graph, cls.quads, cls.aligned, cls.triangles, cls.points, cls.medial_field, cls.field, cls.material, cls.rho, cls.shape):
            h.close()

    def test_dithered_points_lie_in_the_shape_and_repeat_for_the_seed(self):
        xy = self.points.xy(numpy=False)
        self.assertEqual(len(xy), len(self.points))
        self.assertGreater(len(xy), 100)
        self.assertTrue(all(self.shape.contains(xy)))
        report = self.points.dither_report
        self.assertEqual(report["achieved_count"], len(xy))
        self.assertTrue(self.fractions and self.fractions[-1] <= 1.0)
        with decayfab.dither(self.shape, self.material, seed=7) as again:
            self.assertEqual(again.xy(numpy=False), xy)
        with decayfab.dither(self.shape, self.material, seed=8) as other:
            self.assertNotEqual(other.xy(numpy=False), xy)
        # The spacing sampled for is smaller where the map is dense (the centre of the ring).
        near, far = self.points.target_spacing([(30, 20), (2, 2)])
        self.assertLess(near, far)

    def test_triangulation_is_a_valid_triangle_mesh_keeping_the_points(self):
        report = self.triangles.validate()
        self.assertEqual(self.triangles.face_degree_histogram[3], self.triangles.face_count)
        self.assertEqual(report["faces"], self.triangles.face_count)
        self.assertEqual(self.triangles.boundary_loop_count, 2)
        vertices = self.triangles.vertices_xy(numpy=False)
        kept = [v for v in self.triangles.sample_vertices() if v >= 0]
        xy = self.points.xy(numpy=False)
        for i, v in enumerate(self.triangles.sample_vertices()):
            if v >= 0:
                self.assertEqual(vertices[v], xy[i])
        self.assertGreater(len(kept), 0.9 * len(xy))
        self.assertGreater(self.triangles.triangulation_report["boundary_vertex_count"], 0)
        # Euler: V − E + F = 2 − (boundary loops), one hole.
        self.assertEqual(self.triangles.vertex_count - self.triangles.edge_count + self.triangles.face_count, 0)

    def test_alignment_lowers_the_deviation_and_keeps_the_vertex_count(self):
        report = self.aligned.align_report
        self.assertEqual(self.aligned.vertex_count, self.triangles.vertex_count)
        self.assertLess(report["after"]["mean_deviation_deg"], report["before"]["mean_deviation_deg"])
        self.assertEqual(sum(self.aligned.align_histogram(after=True)), sum(self.aligned.align_histogram(after=False)))

    def test_quadrangulation_removes_one_diagonal_per_quad(self):
        report = self.quads.quad_report
        histogram = self.quads.face_degree_histogram
        quads = histogram[4] if len(histogram) > 4 else 0
        self.assertGreater(quads, 0)
        self.assertEqual(len(self.quads.quad_removed_edges()), quads)
        self.assertEqual(self.quads.face_count + quads, self.aligned.face_count)
        self.assertEqual(report["quads"], quads)
        faces4 = self.quads.faces4(numpy=False)
        for face, f4 in zip(self.quads.faces, faces4):
            self.assertEqual(tuple(f4[: len(face)]), face)
            if len(face) == 3:
                self.assertEqual(f4[3], f4[2])

    def test_medial_graph_is_eulerian_with_a_vertex_per_mesh_edge(self):
        self.assertEqual(self.graph.vertex_count, self.quads.edge_count)
        histogram = self.graph.degree_histogram
        self.assertTrue(all(n == 0 for d, n in enumerate(histogram) if d % 2 == 1), histogram)
        self.assertEqual(sum(d * n for d, n in enumerate(histogram)), 2 * self.graph.edge_count)
        report = self.graph.validate()
        self.assertEqual(report["odd_vertices"], 0)
        # Vertex v sits at the midpoint of mesh edge v.
        vertices = self.quads.vertices_xy(numpy=False)
        for v, ((a, b), p) in enumerate(zip(self.quads.edges(numpy=False), self.graph.positions(numpy=False))):
            mid = ((vertices[a][0] + vertices[b][0]) / 2, (vertices[a][1] + vertices[b][1]) / 2)
            self.assertAlmostEqual(p[0], mid[0], places=9, msg=v)
            self.assertAlmostEqual(p[1], mid[1], places=9, msg=v)

    def test_tour_walks_every_edge_once_as_a_connected_walk(self):
        steps = self.tour.steps()
        self.assertEqual(len(steps), self.graph.edge_count)
        self.assertEqual(sorted(e for e, _f in steps), list(range(self.graph.edge_count)))
        edges = self.graph.edges(numpy=False)
        vertices = self.tour.vertices()
        offsets = self.tour.circuit_offsets()
        self.assertEqual(offsets[0], 0)
        self.assertEqual(offsets[-1], len(steps))
        self.assertEqual(self.tour.metrics["circuits"], len(offsets) - 1)
        self.assertEqual(len(vertices), len(steps))
        for c in range(len(offsets) - 1):
            first, last = offsets[c], offsets[c + 1]
            for i in range(first, last):
                e, forward = steps[i]
                a, b = edges[e] if forward else edges[e][::-1]
                self.assertEqual(vertices[i], a)
                # Each step ends where the next leaves; the circuit closes at its first vertex.
                self.assertEqual(vertices[i + 1] if i + 1 < last else vertices[first], b)

    def test_toolpath_segments_partition_the_points(self):
        points = self.path.points(numpy=False)
        segments = self.path.segments()
        self.assertEqual(sum(len(s.points) for s in segments), len(points))
        self.assertEqual(len(points), len(self.path))
        self.assertEqual({s.layer for s in segments}, {0, 1, 2})
        self.assertEqual({s.kind for s in segments}, {"pattern", "pass", "travel"})
        for s in segments:
            self.assertEqual(s.extrude, s.kind != "travel")
            self.assertEqual(list(s.points), points[s.start : s.stop])
            if s.kind != "travel":
                self.assertTrue(all(abs(p[2] - (0.8 * s.layer + self.path.options["nozzle_height_mm"])) < 1e-9 for p in s.points))
        m = self.path.metrics
        self.assertEqual(m["layers"], 3)
        per_layer = [self.path.layer_metrics(i) for i in range(3)]
        self.assertAlmostEqual(sum(l["pattern_length_mm"] for l in per_layer), m["pattern_length_mm"], places=6)
        self.assertEqual(self.path.options["layers"], 3)
        with self.assertRaises(decayfab.OutOfRangeError):
            self.path.layer_metrics(3)

    def test_copy_points_into_caller_memory_without_a_second_copy(self):
        points = self.path.points(numpy=False)
        flat = [v for p in points for v in p]
        buffer = array("d", bytes(8 * len(flat)))
        self.assertEqual(self.path.copy_points_into(buffer), len(flat))
        self.assertEqual(buffer.tolist(), flat)
        small = array("d", [7.0] * 6)
        with self.assertRaises(decayfab.BufferTooSmallError):
            self.path.copy_points_into(small)
        self.assertEqual(small.tolist(), [7.0] * 6)  # untouched on error
        with self.assertRaises(TypeError):
            self.path.copy_points_into(b"read-only bytes")
        np = numpy_module()
        if np is not None:
            target = np.zeros((len(points), 3))
            before = target.ctypes.data
            self.path.copy_points_into(target)
            self.assertEqual(target.ctypes.data, before)
            self.assertTrue((target == np.asarray(points)).all())
        raw = (decayfab.mesh.c_double * len(flat))()
        import ctypes

        self.assertEqual(self.path.copy_points_to_address(ctypes.addressof(raw), len(flat)), len(flat))
        self.assertEqual(list(raw), flat)
        with self.assertRaises(ValueError):
            self.path.copy_points_to_address(0, 3)

    def test_exports_agree_with_the_points(self):
        csv = self.path.csv_text().splitlines()
        self.assertEqual(len(csv), len(self.path) + 1)
        gcode = self.path.gcode_text(decimals=3)
        self.assertIn("G1 X", gcode)
        json_text = self.path.json_text(self.tour)
        self.assertIn('"layers"', json_text)
        self.assertTrue(self.path.svg_text(self.shape).lstrip().startswith("<"))
        with tempfile.TemporaryDirectory() as d:
            self.path.write_gcode(os.path.join(d, "t.gcode"), decimals=3)
            with open(os.path.join(d, "t.gcode"), encoding="utf-8") as f:
                self.assertEqual(f.read(), gcode)
            for name, write in (("m.obj", self.quads.write_obj), ("m.off", self.quads.write_off)):
                path = os.path.join(d, name)
                write(path)
                with (decayfab.Mesh.read_obj if name.endswith("obj") else decayfab.Mesh.read_off)(path) as back:
                    self.assertEqual(back.faces, self.quads.faces)
                    self.assertEqual(back.vertices_xy(numpy=False), self.quads.vertices_xy(numpy=False))
            self.quads.write_svg(os.path.join(d, "m.svg"), self.shape)
            self.points.write_svg(os.path.join(d, "p.svg"), self.shape, radius_mm=0.3)
            self.assertGreater(os.path.getsize(os.path.join(d, "m.svg")), 1000)


class MeshesAndGraphsOfTheHost(unittest.TestCase):
    def test_delaunay_of_a_square_and_its_centre(self):
        with decayfab.delaunay([(0, 0), (2, 0), (2, 2), (0, 2), (1, 1)]) as mesh:
            self.assertEqual(mesh.face_count, 4)
            self.assertEqual(mesh.edge_count, 8)
            self.assertTrue(all(len(f) == 3 for f in mesh.faces))
            self.assertEqual(mesh.vertices_xy(numpy=False)[4], (1.0, 1.0))

    def test_mesh_from_faces_and_faces4_agree(self):
        vertices = [(0, 0), (1, 0), (2, 0), (0, 1), (1, 1), (2, 1), (2, 2)]
        faces = [(0, 1, 4, 3), (1, 2, 5, 4), (4, 5, 6)]
        with decayfab.Mesh(vertices, faces) as a, decayfab.Mesh.from_faces4(vertices, [(0, 1, 4, 3), (1, 2, 5, 4), (4, 5, 6, 6)]) as b:
            self.assertEqual(a.faces, b.faces)
            self.assertEqual(a.faces, faces)
            self.assertEqual(a.face_degree_histogram, [0, 0, 0, 1, 2])
            self.assertEqual(a.validate()["boundary_loops"], 1)
            out = array("d", bytes(8 * 3 * len(vertices)))
            self.assertEqual(a.copy_vertices_xyz_into(out), 3 * len(vertices))
            self.assertEqual(out.tolist()[3:6], [1.0, 0.0, 0.0])

    def test_bad_meshes_are_refused_with_the_face_named(self):
        with self.assertRaises(decayfab.InvalidArgumentError) as e:
            decayfab.Mesh([(0, 0), (1, 0), (0, 1)], [(0, 2, 1)])  # clockwise
        self.assertIn("face", str(e.exception))
        with self.assertRaises(ValueError):
            decayfab.Mesh.from_faces4([(0, 0), (1, 0), (0, 1)], [(0, 1, 2)])

    def test_graph_of_the_host_and_its_tour(self):
        # Two triangles sharing vertex 0: every degree even, one closed walk of 6 edges.
        positions = [(0, 0), (1, 0), (1, 1), (-1, 0), (-1, -1)]
        edges = [(0, 1), (1, 2), (2, 0), (0, 3), (3, 4), (4, 0)]
        with decayfab.Graph(positions, edges) as g, decayfab.tour(g) as t:
            self.assertEqual(g.degree_histogram, [0, 0, 4, 0, 1])
            self.assertEqual(sorted(e for e, _ in t.steps()), list(range(6)))
            self.assertEqual(t.metrics["jumps"], 0)
            with decayfab.toolpath(g, t, decayfab.Shape([(-2, -2), (2, -2), (2, 2), (-2, 2)]), layers=1) as path:
                xy = {(round(p[0], 9), round(p[1], 9)) for p in path.points(numpy=False)}
                self.assertTrue({(0, 0), (1, 0), (1, 1), (-1, 0), (-1, -1)} <= xy)
        with decayfab.Graph([(0, 0), (1, 0), (0, 1)], [(0, 1), (1, 2)]) as odd:
            self.assertEqual(odd.validate()["odd_vertices"], 2)
            with self.assertRaises(decayfab.InvalidArgumentError):
                decayfab.tour(odd)

    def test_dual_graph_of_a_quad_grid(self):
        vertices = [(x, y) for y in range(3) for x in range(3)]
        faces = [(0, 1, 4, 3), (1, 2, 5, 4), (3, 4, 7, 6), (4, 5, 8, 7)]
        with decayfab.Mesh(vertices, faces) as mesh, decayfab.Graph.dual(mesh) as dual:
            self.assertEqual(dual.vertex_count, 4)
            positions = dual.positions(numpy=False)
            self.assertEqual(positions[0], (0.5, 0.5))
            self.assertEqual(dual.validate()["odd_vertices"], 0)


class Fields(unittest.TestCase):
    def test_known_angles(self):
        with decayfab.Field.constant(100.0) as f:
            self.assertAlmostEqual(f.evaluate([(3, 4)])[0] % 90, 10.0, places=9)
        with decayfab.Field.polyline([(0, 0), (10, 0)]) as f:
            self.assertAlmostEqual(f.evaluate([(5, 3)])[0] % 90, 0.0, places=9)
        with decayfab.Field.radial((0, 0)) as f:
            self.assertAlmostEqual(f.evaluate([(1, 1)])[0] % 90, 45.0, places=9)
            self.assertEqual(f.confidence([(0, 0)])[0], 0.0)
        with decayfab.Field.samples([(0, 0), (10, 0)], [20.0, 20.0]) as f:
            self.assertAlmostEqual(f.evaluate([(5, 5)])[0] % 90, 20.0, places=6)
        with decayfab.Field.tangential((0, 0)) as t, t.rotated(30) as r:
            a, b = t.evaluate([(3, 1)])[0], r.evaluate([(3, 1)])[0]
            self.assertAlmostEqual((b - a) % 90, 30.0, places=9)

    def test_image_and_map_fields(self):
        # Vertical stripes: the isolines run along y (90°), so the structure tensor field is 0/90.
        pixels = [255 if (x // 4) % 2 else 0 for y in range(32) for x in range(32)]
        with decayfab.Field.gray_pixels(pixels, 32, 32, (0, 0, 32, 32), sigma_mm=2.0) as f:
            self.assertAlmostEqual(f.evaluate([(16, 16)])[0] % 90, 0.0, delta=1e-6)
        with decayfab.Map.point((0, 0), radius=50) as m, decayfab.Field.gradient(m) as g, decayfab.Field.isoline(m) as i:
            self.assertAlmostEqual(g.evaluate([(10, 10)])[0] % 90, 45.0, places=3)
            self.assertAlmostEqual(i.evaluate([(10, 10)])[0] % 90, 45.0, places=3)

    def test_principal_stress_callback_and_its_exception(self):
        with decayfab.Field.principal_stress(lambda x, y: (1.0, 0.0, 0.0)) as f:
            self.assertAlmostEqual(f.evaluate([(1, 2)])[0] % 90, 0.0, places=9)

        def broken(x, y):
            raise RuntimeError("stress model failed")

        with decayfab.Field.principal_stress(broken) as f:
            with self.assertRaises(RuntimeError):
                f.evaluate([(1, 2)])

    def test_smoothed_field_on_a_mesh(self):
        with decayfab.Shape.square(40) as shape, decayfab.Map.constant(0.5) as m, decayfab.Material(m, 2, 4) as mat, \
                decayfab.dither(shape, mat) as pts, decayfab.triangulate(shape, pts) as mesh, decayfab.Field.tangential((20, 20)) as t:
            fractions = []
            with decayfab.Field.smoothed(mesh, t, progress=fractions.append) as s:
                angles = s.vertex_angles(numpy=False)
                self.assertEqual(len(angles), mesh.vertex_count)
                self.assertTrue(s.cross_report["iterations"] > 0)
                self.assertTrue(all(-45 - 1e-9 < a <= 45 + 1e-9 for a in angles), (min(angles), max(angles)))
                self.assertIsInstance(s.singularities(), list)
                with decayfab.Field.mesh_angles(mesh, angles) as again:
                    xy = mesh.vertices_xy(numpy=False)[:5]
                    for a, b in zip(again.evaluate(xy), angles[:5]):
                        self.assertAlmostEqual(a % 90, b % 90, places=6)
            self.assertTrue(fractions)


class PipelineStages(unittest.TestCase):
    def test_every_stage_output_of_a_run(self):
        with decayfab.Sample.point() as sample, sample.run() as result:
            with result.stage("points") as points, result.stage("triangle_mesh") as tri, result.stage("aligned_mesh") as al, \
                    result.stage("quad_mesh") as quads, result.stage("graph") as graph, result.stage("tour") as tour, result.stage("toolpath") as path:
                m = result.metrics
                self.assertEqual(len(points), m["points"])
                self.assertEqual(tri.face_count, m["triangles"])
                self.assertEqual(al.validate()["faces"], al.face_count)
                self.assertEqual(graph.edge_count, len(tour))
                self.assertEqual(path.points(numpy=False), result.toolpath_points(numpy=False))
                self.assertEqual(quads.validate()["faces"], quads.face_count)
                self.assertEqual(result.quad_mesh[1], quads.faces)
                self.assertEqual([s.points for s in result.segments()], [s.points for s in path.segments()])
            with self.assertRaises(ValueError):
                result.stage("nothing")


if __name__ == "__main__":
    unittest.main()
