// Point sets and meshes, and the stages between them: dithering, the constrained Delaunay
// triangulation, alignment to a field and quadrangulation. Points are interleaved double[2 * n]
// (x, y) or double[3 * n] (x, y, z: RhinoCommon's Point3d layout); faces int[4 * m] with a
// triangle repeating its third index (RhinoCommon's MeshFace), or offsets and indices (CSR).
using System;
using System.Runtime.InteropServices;
using Decayfab.Interop;

namespace Decayfab
{
    /// <summary>A point set (decayfab_points): dithered by <see cref="Stages.Dither"/>, or the
    /// host's own points.</summary>
    public sealed class PointSet : IDisposable
    {
        internal readonly PointsHandle Handle;

        internal PointSet(PointsHandle handle) { Handle = handle; }

        /// <summary>The host's own points, xy = double[2 * n] (mm).</summary>
        public static PointSet FromXy(double[] xy)
        {
            var n = Sizes.Count(xy, "xy");
            return new PointSet(DecayfabHandle.Create<PointsHandle>((out IntPtr p) => NativeMethods.decayfab_points_new(xy, n, out p)));
        }

        public int Count
        {
            get
            {
                UIntPtr n;
                using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_points_count(h.Ptr, out n));
                return Arrays.Count(n, 1);
            }
        }

        /// <summary>The points as double[2 * n].</summary>
        public double[] Xy() { return Arrays.Doubles(Handle, NativeMethods.decayfab_points_xy, 2); }

        /// <summary>The report of the dithering that made the points.</summary>
        public decayfab_dither_report DitherReport
        {
            get { return Arrays.Struct<decayfab_dither_report>(Handle, NativeMethods.decayfab_points_dither_report); }
        }

        /// <summary>The spacing the dithering sampled for (mm) at each point of xy.</summary>
        public double[] TargetSpacing(double[] xy)
        {
            var n = Sizes.Count(xy, "xy");
            var d = new double[xy.Length / 2];
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_points_target_spacing(h.Ptr, xy, n, d), Handle.Keep);
            return d;
        }

        public void WriteSvg(string path, Shape shape, double radiusMm = 0.5)
        {
            using (var h = Handle.Borrow())
            using (var s = shape.Handle.Borrow())
                Errors.Check(NativeMethods.decayfab_points_write_svg(h.Ptr, s.Ptr, radiusMm, Utf8.Encode(path)));
        }

        public void Dispose() { Handle.Dispose(); }
    }

    /// <summary>A planar polygon mesh (decayfab_mesh): triangles, quads or mixed faces,
    /// counter-clockwise. Stage outputs also carry their stage's report.</summary>
    public sealed class Mesh : IDisposable
    {
        internal readonly MeshHandle Handle;

        internal Mesh(MeshHandle handle) { Handle = handle; }

        /// <summary>From vertices xy = double[2 * n] and faces as offsets (int[faces + 1], from 0)
        /// into indices (counter-clockwise, any degree ≥ 3).</summary>
        public static Mesh FromFaces(double[] xy, int[] faceOffsets, int[] faceIndices)
        {
            var n = Sizes.Count(xy, "xy");
            if (faceOffsets == null || faceOffsets.Length == 0) throw new ArgumentException("faceOffsets: expected face count + 1 offsets");
            if (faceIndices == null) throw new ArgumentNullException("faceIndices");
            return new Mesh(DecayfabHandle.Create<MeshHandle>((out IntPtr p) => NativeMethods.decayfab_mesh_new(xy, n, faceOffsets,
                new UIntPtr((uint)(faceOffsets.Length - 1)), faceIndices, Sizes.Length(faceIndices), out p)));
        }

        /// <summary>From vertices xy = double[2 * n] and faces int[4 * m] (RhinoCommon MeshFace:
        /// a triangle repeats its third index).</summary>
        public static Mesh FromFaces4(double[] xy, int[] faces4)
        {
            var n = Sizes.Count(xy, "xy");
            if (faces4 == null) throw new ArgumentNullException("faces4");
            if (faces4.Length % 4 != 0) throw new ArgumentException("faces4: expected 4 indices per face, got " + faces4.Length + " indices");
            return new Mesh(DecayfabHandle.Create<MeshHandle>((out IntPtr p) =>
                NativeMethods.decayfab_mesh_new_faces4(xy, n, faces4, new UIntPtr((uint)(faces4.Length / 4)), out p)));
        }

        public static Mesh ReadObj(string path)
        {
            var utf8 = Utf8.Encode(path);
            return new Mesh(DecayfabHandle.Create<MeshHandle>((out IntPtr p) => NativeMethods.decayfab_mesh_read_obj(utf8, out p)));
        }

        public static Mesh ReadOff(string path)
        {
            var utf8 = Utf8.Encode(path);
            return new Mesh(DecayfabHandle.Create<MeshHandle>((out IntPtr p) => NativeMethods.decayfab_mesh_read_off(utf8, out p)));
        }

        delegate int CountFn(IntPtr mesh, out UIntPtr count);

        int CountOf(CountFn fn)
        {
            UIntPtr n;
            using (var h = Handle.Borrow()) Errors.Check(fn(h.Ptr, out n));
            return Arrays.Count(n, 1);
        }

        public int VertexCount { get { return CountOf(NativeMethods.decayfab_mesh_vertex_count); } }
        public int FaceCount { get { return CountOf(NativeMethods.decayfab_mesh_face_count); } }
        public int EdgeCount { get { return CountOf(NativeMethods.decayfab_mesh_edge_count); } }
        public int BoundaryLoopCount { get { return CountOf(NativeMethods.decayfab_mesh_boundary_loop_count); } }

        /// <summary>The vertices as double[2 * n].</summary>
        public double[] VerticesXy() { return Arrays.Doubles(Handle, NativeMethods.decayfab_mesh_vertices_xy, 2); }

        /// <summary>The vertices as double[3 * n] (z = 0; RhinoCommon Point3d layout).</summary>
        public double[] VerticesXyz() { return Arrays.Doubles(Handle, NativeMethods.decayfab_mesh_vertices_xyz, 3); }

        /// <summary>Copies the vertices (x, y, z) straight into caller memory: a double[] (3 per
        /// vertex) or a Point3d[] (24-byte structs), pinned for the call, from element
        /// startIndex; returns the vertices copied. Nothing is written if the array is too small.</summary>
        public int CopyVerticesTo<T>(T[] destination, int startIndex = 0) where T : struct
        {
            long capacity = Arrays.Capacity(destination, startIndex, "destination");
            var pin = GCHandle.Alloc(destination, GCHandleType.Pinned);
            try
            {
                var at = Marshal.UnsafeAddrOfPinnedArrayElement(destination, startIndex);
                UIntPtr n;
                using (var h = Handle.Borrow())
                    Errors.Check(NativeMethods.decayfab_mesh_copy_vertices_xyz(h.Ptr, at, new UIntPtr((ulong)capacity), out n));
                return Arrays.Count(n, 1) / 3;
            }
            finally
            {
                pin.Free();
            }
        }

        /// <summary>The faces as int[4 * m] (a triangle repeats its third index); fails for faces
        /// of more than four vertices.</summary>
        public int[] Faces4() { return Arrays.Ints(Handle, NativeMethods.decayfab_mesh_faces4, 4); }

        /// <summary>Face f is FaceIndices()[FaceOffsets()[f] .. FaceOffsets()[f + 1]).</summary>
        public int[] FaceOffsets() { return Arrays.Ints(Handle, NativeMethods.decayfab_mesh_face_offsets, 1); }

        public int[] FaceIndices() { return Arrays.Ints(Handle, NativeMethods.decayfab_mesh_face_indices, 1); }

        /// <summary>The edges as vertex pairs, int[2 * edges].</summary>
        public int[] Edges() { return Arrays.Copied<int>(Handle, NativeMethods.decayfab_mesh_copy_edges); }

        /// <summary>histogram[d] = the number of faces with d vertices.</summary>
        public ulong[] FaceDegreeHistogram()
        {
            return Array.ConvertAll(Arrays.Copied<UIntPtr>(Handle, NativeMethods.decayfab_mesh_face_degree_histogram), v => v.ToUInt64());
        }

        /// <summary>Checks every invariant and gives the report.</summary>
        public decayfab_mesh_report Validate() { return Arrays.Struct<decayfab_mesh_report>(Handle, NativeMethods.decayfab_mesh_validate); }

        public void WriteObj(string path) { using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_mesh_write_obj(h.Ptr, Utf8.Encode(path))); }

        public void WriteOff(string path) { using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_mesh_write_off(h.Ptr, Utf8.Encode(path))); }

        public void WriteSvg(string path, Shape shape, double strokeWidthMm = 0.2)
        {
            using (var h = Handle.Borrow())
            using (var s = shape.Handle.Borrow())
                Errors.Check(NativeMethods.decayfab_mesh_write_svg(h.Ptr, s.Ptr, strokeWidthMm, Utf8.Encode(path)));
        }

        // Stage reports.
        public decayfab_triangulation_report TriangulationReport
        {
            get { return Arrays.Struct<decayfab_triangulation_report>(Handle, NativeMethods.decayfab_mesh_triangulation_report); }
        }

        /// <summary>For each point given to the triangulation, its vertex here (−1: dropped).</summary>
        public int[] SampleVertices() { return Arrays.Ints(Handle, NativeMethods.decayfab_mesh_sample_vertices, 1); }

        public decayfab_align_report AlignReport
        {
            get { return Arrays.Struct<decayfab_align_report>(Handle, NativeMethods.decayfab_mesh_align_report); }
        }

        /// <summary>The deviation histogram after (or before) the alignment that made the mesh.</summary>
        public ulong[] AlignHistogram(bool after = true)
        {
            uint which = after ? Constants.DECAYFAB_ALIGN_AFTER : Constants.DECAYFAB_ALIGN_BEFORE;
            return Arrays.ULongs(Handle, (IntPtr m, out IntPtr p, out UIntPtr n) => NativeMethods.decayfab_mesh_align_histogram(m, which, out p, out n));
        }

        public Singularity[] AlignSingularities() { return Singularity.Read(Handle, NativeMethods.decayfab_mesh_align_singularities); }

        public decayfab_quad_report QuadReport
        {
            get { return Arrays.Struct<decayfab_quad_report>(Handle, NativeMethods.decayfab_mesh_quad_report); }
        }

        /// <summary>The input mesh's edges the quadrangulation removed (one diagonal per quad).</summary>
        public int[] QuadRemovedEdges() { return Arrays.Ints(Handle, NativeMethods.decayfab_mesh_quad_removed_edges, 1); }

        public void Dispose() { Handle.Dispose(); }
    }

    /// <summary>The stages one at a time, as a host chains them. Options: null for the
    /// defaults (<see cref="Options"/> gives them to change); progress gets the fraction done and
    /// returns false to cancel (DecayfabCancelledException).</summary>
    public static class Stages
    {
        internal delegate int StageCall(IntPtr progress, IntPtr userData, out IntPtr created);

        static T Run<T>(object[] keep, Func<double, bool> progress, StageCall call) where T : DecayfabHandle, new()
        {
            var cb = new ProgressCallback(progress);
            var all = Callbacks.Union(keep, new object[] { cb });
            var h = DecayfabHandle.Create<T>((out IntPtr p) => call(cb.Pointer, IntPtr.Zero, out p), all);
            GC.KeepAlive(cb);
            return h;
        }

        /// <summary>Points inside the shape whose density follows the material.</summary>
        public static PointSet Dither(Shape shape, Material material, decayfab_dither_options? options = null, Func<double, bool> progress = null)
        {
            if (shape == null) throw new ArgumentNullException("shape");
            if (material == null) throw new ArgumentNullException("material");
            var o = options.HasValue ? options.Value : Options.Dither();
            using (var s = shape.Handle.Borrow())
            using (var m = material.Handle.Borrow())
            {
                IntPtr sp = s.Ptr, mp = m.Ptr;
                return new PointSet(Run<PointsHandle>(material.Handle.Keep, progress, (IntPtr cb, IntPtr ud, out IntPtr p) =>
                    NativeMethods.decayfab_dither(sp, mp, ref o, cb, ud, out p)));
            }
        }

        /// <summary>The constrained Delaunay triangulation of the points and the shape's resampled
        /// boundary; material (may be null) gives the spacing with DECAYFAB_SPACING_MATERIAL.</summary>
        public static Mesh Triangulate(Shape shape, PointSet points, Material material = null, decayfab_triangulation_options? options = null,
            Func<double, bool> progress = null)
        {
            if (shape == null) throw new ArgumentNullException("shape");
            if (points == null) throw new ArgumentNullException("points");
            var o = options.HasValue ? options.Value : Options.Triangulation();
            using (var s = shape.Handle.Borrow())
            using (var pt = points.Handle.Borrow())
            using (var m = material == null ? default(DecayfabHandle.Use) : material.Handle.Borrow())
            {
                IntPtr sp = s.Ptr, pp = pt.Ptr, mp = material == null ? IntPtr.Zero : m.Ptr;
                var keep = Callbacks.Union(points.Handle.Keep, material == null ? null : material.Handle.Keep);
                return new Mesh(Run<MeshHandle>(keep, progress, (IntPtr cb, IntPtr ud, out IntPtr p) =>
                    NativeMethods.decayfab_triangulate(sp, pp, mp, ref o, cb, ud, out p)));
            }
        }

        /// <summary>The plain Delaunay triangulation of bare points xy (double[2 * n]).</summary>
        public static Mesh Delaunay(double[] xy, Func<double, bool> progress = null)
        {
            var n = Sizes.Count(xy, "xy");
            return new Mesh(Run<MeshHandle>(null, progress, (IntPtr cb, IntPtr ud, out IntPtr p) => NativeMethods.decayfab_delaunay(xy, n, cb, ud, out p)));
        }

        /// <summary>The triangle mesh with its vertices moved and edges flipped to run along the
        /// field (for the medial pattern: the field rotated by 45°).</summary>
        public static Mesh Align(Mesh mesh, Shape shape, Field field, Material material = null, decayfab_align_options? options = null,
            Func<double, bool> progress = null)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            if (shape == null) throw new ArgumentNullException("shape");
            if (field == null) throw new ArgumentNullException("field");
            var o = options.HasValue ? options.Value : Options.Align();
            using (var me = mesh.Handle.Borrow())
            using (var s = shape.Handle.Borrow())
            using (var f = field.Handle.Borrow())
            using (var m = material == null ? default(DecayfabHandle.Use) : material.Handle.Borrow())
            {
                IntPtr mep = me.Ptr, sp = s.Ptr, fp = f.Ptr, mp = material == null ? IntPtr.Zero : m.Ptr;
                var keep = Callbacks.Union(mesh.Handle.Keep, field.Handle.Keep, material == null ? null : material.Handle.Keep);
                return new Mesh(Run<MeshHandle>(keep, progress, (IntPtr cb, IntPtr ud, out IntPtr p) =>
                    NativeMethods.decayfab_align(mep, sp, fp, mp, ref o, cb, ud, out p)));
            }
        }

        /// <summary>The mesh's triangles paired into convex quads across the field.</summary>
        public static Mesh Quadrangulate(Mesh mesh, Field field, decayfab_quad_options? options = null, Func<double, bool> progress = null)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            if (field == null) throw new ArgumentNullException("field");
            var o = options.HasValue ? options.Value : Options.Quad();
            using (var me = mesh.Handle.Borrow())
            using (var f = field.Handle.Borrow())
            {
                IntPtr mep = me.Ptr, fp = f.Ptr;
                var keep = Callbacks.Union(mesh.Handle.Keep, field.Handle.Keep);
                return new Mesh(Run<MeshHandle>(keep, progress, (IntPtr cb, IntPtr ud, out IntPtr p) =>
                    NativeMethods.decayfab_quadrangulate(mep, fp, ref o, cb, ud, out p)));
            }
        }

        /// <summary>A tour over every edge of the graph.</summary>
        public static Tour Tour(Graph graph, decayfab_tour_options? options = null, Func<double, bool> progress = null)
        {
            if (graph == null) throw new ArgumentNullException("graph");
            var o = options.HasValue ? options.Value : Options.Tour();
            using (var g = graph.Handle.Borrow())
            {
                var gp = g.Ptr;
                return new Tour(Run<TourHandle>(graph.Handle.Keep, progress, (IntPtr cb, IntPtr ud, out IntPtr p) =>
                    NativeMethods.decayfab_tour_new(gp, ref o, cb, ud, out p)));
            }
        }

        /// <summary>The printable toolpath of the tour over the graph (extra pass and start corner
        /// from the shape).</summary>
        public static Toolpath Toolpath(Graph graph, Tour tour, Shape shape, decayfab_toolpath_options? options = null, Func<double, bool> progress = null)
        {
            if (graph == null) throw new ArgumentNullException("graph");
            if (tour == null) throw new ArgumentNullException("tour");
            if (shape == null) throw new ArgumentNullException("shape");
            var o = options.HasValue ? options.Value : Options.Toolpath();
            using (var g = graph.Handle.Borrow())
            using (var t = tour.Handle.Borrow())
            using (var s = shape.Handle.Borrow())
            {
                IntPtr gp = g.Ptr, tp = t.Ptr, sp = s.Ptr;
                var keep = Callbacks.Union(graph.Handle.Keep, tour.Handle.Keep);
                return new Toolpath(Run<ToolpathHandle>(keep, progress, (IntPtr cb, IntPtr ud, out IntPtr p) =>
                    NativeMethods.decayfab_toolpath_new(gp, tp, sp, ref o, cb, ud, out p)));
            }
        }
    }
}
