// The pattern graph, its tour and the printable toolpath with its per-point arrays, segments,
// metrics and exports; the zero-copy copy of the points into caller memory (a pinned double[],
// a RhinoCommon Point3d[], a Span<double>).
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;
using Decayfab.Interop;

namespace Decayfab
{
    /// <summary>A plane pattern graph (decayfab_graph).</summary>
    public sealed class Graph : IDisposable
    {
        internal readonly GraphHandle Handle;

        internal Graph(GraphHandle handle) { Handle = handle; }

        /// <summary>The medial graph of the mesh: a vertex per mesh edge, a cycle per face.</summary>
        public static Graph Medial(Mesh mesh)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            using (var m = mesh.Handle.Borrow())
            {
                var mp = m.Ptr;
                return new Graph(DecayfabHandle.Create<GraphHandle>((out IntPtr p) => NativeMethods.decayfab_graph_new_medial(mp, out p), mesh.Handle.Keep));
            }
        }

        /// <summary>The Eulerian dual graph of the mesh (for quad meshes).</summary>
        public static Graph Dual(Mesh mesh, decayfab_dual_options? options = null)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            var o = options.HasValue ? options.Value : Options.Dual();
            using (var m = mesh.Handle.Borrow())
            {
                var mp = m.Ptr;
                return new Graph(DecayfabHandle.Create<GraphHandle>((out IntPtr p) => NativeMethods.decayfab_graph_new_dual(mp, ref o, out p), mesh.Handle.Keep));
            }
        }

        /// <summary>From positions xy = double[2 * n] and edges as vertex pairs uint[2 * m].</summary>
        public static Graph FromEdges(double[] xy, uint[] edges)
        {
            var n = Sizes.Count(xy, "xy");
            if (edges == null) throw new ArgumentNullException("edges");
            if (edges.Length % 2 != 0) throw new ArgumentException("edges: expected vertex pairs (an even length), got " + edges.Length);
            return new Graph(DecayfabHandle.Create<GraphHandle>((out IntPtr p) =>
                NativeMethods.decayfab_graph_new(xy, n, edges, new UIntPtr((uint)(edges.Length / 2)), out p)));
        }

        public int VertexCount
        {
            get { UIntPtr n; using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_graph_vertex_count(h.Ptr, out n)); return Arrays.Count(n, 1); }
        }

        public int EdgeCount
        {
            get { UIntPtr n; using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_graph_edge_count(h.Ptr, out n)); return Arrays.Count(n, 1); }
        }

        public double[] Positions() { return Arrays.Doubles(Handle, NativeMethods.decayfab_graph_positions, 2); }

        public uint[] Edges() { return Arrays.UInts(Handle, NativeMethods.decayfab_graph_edges, 2); }

        public ulong[] DegreeHistogram()
        {
            return Array.ConvertAll(Arrays.Copied<UIntPtr>(Handle, NativeMethods.decayfab_graph_degree_histogram), v => v.ToUInt64());
        }

        /// <summary>Checks the invariants and gives the Euler report.</summary>
        public decayfab_graph_report Validate()
        {
            var r = new decayfab_graph_report { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_graph_report)) };
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_graph_validate(h.Ptr, ref r));
            return r;
        }

        public void Dispose() { Handle.Dispose(); }
    }

    /// <summary>A closed walk over every edge of a graph (decayfab_tour).</summary>
    public sealed class Tour : IDisposable
    {
        internal readonly TourHandle Handle;

        internal Tour(TourHandle handle) { Handle = handle; }

        public decayfab_tour_metrics Metrics
        {
            get
            {
                var m = new decayfab_tour_metrics { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_tour_metrics)) };
                using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_tour_metrics_get(h.Ptr, ref m));
                return m;
            }
        }

        /// <summary>vertices[i] is the vertex step i leaves from (each circuit closes at its first).</summary>
        public uint[] Vertices() { return Arrays.UInts(Handle, NativeMethods.decayfab_tour_vertices, 1); }

        /// <summary>The edge of each step, and whether it is walked from its first vertex to its second.</summary>
        public uint[] Steps(out bool[] forward)
        {
            using (var h = Handle.Borrow())
            {
                IntPtr e, f;
                UIntPtr n;
                Errors.Check(NativeMethods.decayfab_tour_steps(h.Ptr, out e, out f, out n));
                int count = Arrays.Count(n, 1);
                var edges = new int[count];
                var flags = new int[count];
                if (count > 0) { Marshal.Copy(e, edges, 0, count); Marshal.Copy(f, flags, 0, count); }
                forward = Array.ConvertAll(flags, v => v == 1);
                return Array.ConvertAll(edges, v => (uint)v);
            }
        }

        /// <summary>Circuit c is steps offsets[c] to offsets[c + 1] − 1.</summary>
        public uint[] CircuitOffsets() { return Arrays.UInts(Handle, NativeMethods.decayfab_tour_circuit_offsets, 1); }

        public void Dispose() { Handle.Dispose(); }
    }

    /// <summary>The segment kinds (DECAYFAB_SEGMENT_*).</summary>
    public enum SegmentKind
    {
        Pattern = (int)Constants.DECAYFAB_SEGMENT_PATTERN,
        Pass = (int)Constants.DECAYFAB_SEGMENT_PASS,
        Travel = (int)Constants.DECAYFAB_SEGMENT_TRAVEL,
    }

    /// <summary>One toolpath segment: points [Start, Start + Count) of the toolpath, on Layer
    /// (0 = bottom), of Kind; Extrude is false for travel.</summary>
    public struct Segment
    {
        public int Index, Layer, Start, Count;
        public SegmentKind Kind;
        public bool Extrude;
    }

    /// <summary>The printable toolpath (decayfab_toolpath).</summary>
    public sealed class Toolpath : IDisposable
    {
        internal readonly ToolpathHandle Handle;

        internal Toolpath(ToolpathHandle handle) { Handle = handle; }

        public int PointCount
        {
            get { UIntPtr n; using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_point_count(h.Ptr, out n)); return Arrays.Count(n, 1); }
        }

        /// <summary>The points as a new double[3 * n] (x, y, z mm, print order).</summary>
        public double[] Points() { return Arrays.Doubles(Handle, NativeMethods.decayfab_toolpath_points, 3); }

        /// <summary>Copies the points (x, y, z) straight into caller memory: a double[] (3 per
        /// point) or an array of 24-byte structs such as RhinoCommon's Point3d[], pinned for the
        /// call, from element startIndex. Returns the points copied; nothing is written (and
        /// DecayfabException BufferTooSmall is thrown) if the array is too small.</summary>
        public int CopyPointsTo<T>(T[] destination, int startIndex = 0) where T : struct
        {
            long capacity = Arrays.Capacity(destination, startIndex, "destination");
            var pin = GCHandle.Alloc(destination, GCHandleType.Pinned);
            try
            {
                return CopyPointsTo(Marshal.UnsafeAddrOfPinnedArrayElement(destination, startIndex), capacity);
            }
            finally
            {
                pin.Free();
            }
        }

#if !DECAYFAB_NO_SPAN
        /// <summary>Copies the points into a Span of doubles (3 per point); returns the points copied.
        /// (netstandard2.0 and net48 builds take Span from the System.Memory package.)</summary>
        public unsafe int CopyPointsTo(Span<double> destination)
        {
            fixed (double* p = &MemoryMarshal.GetReference(destination))
                return CopyPointsTo((IntPtr)p, destination.Length);
        }
#endif

        /// <summary>Copies the points to <paramref name="capacityDoubles"/> doubles of native or
        /// pinned memory at <paramref name="destination"/>; returns the points copied.</summary>
        public int CopyPointsTo(IntPtr destination, long capacityDoubles)
        {
            if (capacityDoubles < 0) throw new ArgumentOutOfRangeException("capacityDoubles");
            UIntPtr n;
            using (var h = Handle.Borrow())
                Errors.Check(NativeMethods.decayfab_toolpath_copy_points(h.Ptr, destination, new UIntPtr((ulong)capacityDoubles), out n));
            return Arrays.Count(n, 1) / 3;
        }

        int[] PointArray(uint which)
        {
            return Arrays.Ints(Handle, (IntPtr t, out IntPtr p, out UIntPtr n) => NativeMethods.decayfab_toolpath_point_array(t, which, out p, out n), 1);
        }

        /// <summary>Per point: 1 on extrusion segments, 0 on travel.</summary>
        public int[] ExtrudeFlags() { return PointArray(Constants.DECAYFAB_POINT_ARRAY_EXTRUDE); }

        /// <summary>Per point: the layer index (0 = bottom).</summary>
        public int[] Layers() { return PointArray(Constants.DECAYFAB_POINT_ARRAY_LAYER); }

        /// <summary>Per point: the segment index across all layers.</summary>
        public int[] SegmentIndices() { return PointArray(Constants.DECAYFAB_POINT_ARRAY_SEGMENT); }

        /// <summary>Per point: the segment kind.</summary>
        public SegmentKind[] Kinds() { return Array.ConvertAll(PointArray(Constants.DECAYFAB_POINT_ARRAY_KIND), v => (SegmentKind)v); }

        /// <summary>Segment s is points offsets[s] to offsets[s + 1] − 1 (segments + 1 entries).</summary>
        public int[] SegmentOffsets()
        {
            var segment = SegmentIndices();
            var offsets = new List<int> { 0 };
            for (int i = 1; i < segment.Length; i++)
                if (segment[i] != segment[i - 1]) offsets.Add(i);
            if (segment.Length > 0) offsets.Add(segment.Length);
            return offsets.ToArray();
        }

        /// <summary>Every segment in print order.</summary>
        public Segment[] Segments()
        {
            var offsets = SegmentOffsets();
            var layers = Layers();
            var kinds = Kinds();
            var extrude = ExtrudeFlags();
            var s = new Segment[Math.Max(0, offsets.Length - 1)];
            for (int i = 0; i < s.Length; i++)
            {
                int a = offsets[i];
                s[i] = new Segment { Index = i, Layer = layers[a], Kind = kinds[a], Extrude = extrude[a] == 1, Start = a, Count = offsets[i + 1] - a };
            }
            return s;
        }

        public decayfab_toolpath_metrics Metrics
        {
            get
            {
                var m = new decayfab_toolpath_metrics { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_toolpath_metrics)) };
                using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_metrics_get(h.Ptr, ref m));
                return m;
            }
        }

        public decayfab_layer_metrics LayerMetrics(int layer)
        {
            if (layer < 0) throw new ArgumentOutOfRangeException("layer");
            var m = new decayfab_layer_metrics { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_layer_metrics)) };
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_layer_metrics_get(h.Ptr, new UIntPtr((uint)layer), ref m));
            return m;
        }

        /// <summary>The options the toolpath was built with.</summary>
        public decayfab_toolpath_options BuiltWith
        {
            get
            {
                var o = new decayfab_toolpath_options { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_toolpath_options)) };
                using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_options_get(h.Ptr, ref o));
                return o;
            }
        }

        // Exports.
        internal delegate int TextCall(IntPtr handle, byte[] buffer, UIntPtr capacity, out UIntPtr length);

        internal static string Text(DecayfabHandle handle, TextCall call)
        {
            using (var h = handle.Borrow())
            {
                UIntPtr n;
                int status = call(h.Ptr, null, UIntPtr.Zero, out n);
                if (status != Constants.DECAYFAB_ERROR_BUFFER_TOO_SMALL) Errors.Check(status);
                var buffer = new byte[Arrays.Count(n, 1) + 1];
                Errors.Check(call(h.Ptr, buffer, new UIntPtr((ulong)buffer.Length), out n));
                return System.Text.Encoding.UTF8.GetString(buffer, 0, Arrays.Count(n, 1));
            }
        }

        static IntPtr Ptr(DecayfabHandle.Use? use) { return use.HasValue ? use.Value.Ptr : IntPtr.Zero; }

        public string GcodeText(decayfab_gcode_options? options = null)
        {
            var o = options.HasValue ? options.Value : Options.Gcode();
            return Text(Handle, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_toolpath_gcode_text(p, ref o, b, c, out n));
        }

        public void WriteGcode(string path, decayfab_gcode_options? options = null)
        {
            var o = options.HasValue ? options.Value : Options.Gcode();
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_write_gcode(h.Ptr, ref o, Utf8.Encode(path)));
        }

        public string CsvText()
        {
            return Text(Handle, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_toolpath_csv_text(p, b, c, out n));
        }

        public void WriteCsv(string path)
        {
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_write_csv(h.Ptr, Utf8.Encode(path)));
        }

        /// <summary>The JSON report (with the tour's metrics if a tour is given).</summary>
        public string JsonText(Tour tour = null)
        {
            using (var t = tour == null ? (DecayfabHandle.Use?)null : tour.Handle.Borrow())
            {
                var tp = Ptr(t);
                return Text(Handle, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_toolpath_json_text(p, tp, b, c, out n));
            }
        }

        public void WriteJson(string path, Tour tour = null)
        {
            using (var h = Handle.Borrow())
            using (var t = tour == null ? (DecayfabHandle.Use?)null : tour.Handle.Borrow())
                Errors.Check(NativeMethods.decayfab_toolpath_write_json(h.Ptr, Ptr(t), Utf8.Encode(path)));
        }

        /// <summary>The SVG preview (over the shape's outline if a shape is given).</summary>
        public string SvgText(Shape shape = null, decayfab_svg_options? options = null)
        {
            var o = options.HasValue ? options.Value : Options.Svg();
            using (var s = shape == null ? (DecayfabHandle.Use?)null : shape.Handle.Borrow())
            {
                var sp = Ptr(s);
                return Text(Handle, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_toolpath_svg_text(p, sp, ref o, b, c, out n));
            }
        }

        public void WriteSvg(string path, Shape shape = null, decayfab_svg_options? options = null)
        {
            var o = options.HasValue ? options.Value : Options.Svg();
            using (var h = Handle.Borrow())
            using (var s = shape == null ? (DecayfabHandle.Use?)null : shape.Handle.Borrow())
                Errors.Check(NativeMethods.decayfab_toolpath_write_svg(h.Ptr, Ptr(s), ref o, Utf8.Encode(path)));
        }

        public void Dispose() { Handle.Dispose(); }
    }
}
