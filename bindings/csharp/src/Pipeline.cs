// The whole pipeline (decayfab_pipeline_run), its result with every stage's output and the
// toolpath exports, and the paper's embedded samples (decayfab_sample_*).
using System;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;
using Decayfab.Interop;

namespace Decayfab
{
    /// <summary>Runs decayfab_pipeline_run.</summary>
    public static class Pipeline
    {
        /// <summary>The pipeline defaults (decayfab_pipeline_options_default).</summary>
        public static decayfab_pipeline_options DefaultOptions()
        {
            NativeLibraryLoader.Initialize();
            return RawDefaultOptions();
        }

        // Mono resolves a P/Invoke when it compiles the calling method: the native calls live in
        // methods of their own, compiled after NativeLibraryLoader.Initialize has run.
        [MethodImpl(MethodImplOptions.NoInlining)]
        static decayfab_pipeline_options RawDefaultOptions()
        {
            decayfab_pipeline_options o;
            Errors.Check(NativeMethods.decayfab_pipeline_options_default(out o));
            return o;
        }

        /// <summary>Runs every stage on <paramref name="shape"/> with <paramref name="material"/>
        /// along <paramref name="field"/> (null: constant 0°). <paramref name="options"/>: null for the
        /// defaults. <paramref name="progress"/> gets the fraction done and returns false to cancel
        /// (DecayfabCancelledException); an exception inside it cancels and is re-thrown here.</summary>
        public static PipelineResult Run(Shape shape, Material material, Field field = null,
            decayfab_pipeline_options? options = null, Func<double, bool> progress = null)
        {
            if (shape == null) throw new ArgumentNullException("shape");
            if (material == null) throw new ArgumentNullException("material");
            var o = options.HasValue ? options.Value : DefaultOptions();
            var cb = new ProgressCallback(progress);
            var keep = Callbacks.Union(material.Handle.Keep, new object[] { cb });
            using (var s = shape.Handle.Borrow())
            using (var m = material.Handle.Borrow())
            {
                IntPtr f = IntPtr.Zero;
                var fieldUse = field == null ? (DecayfabHandle.Use?)null : field.Handle.Borrow();
                try
                {
                    if (fieldUse.HasValue) f = fieldUse.Value.Ptr;
                    var sp = s.Ptr;
                    var mp = m.Ptr;
                    var h = DecayfabHandle.Create<PipelineResultHandle>((out IntPtr p) =>
                        NativeMethods.decayfab_pipeline_run(sp, mp, f, ref o, cb.Pointer, IntPtr.Zero, out p), keep);
                    GC.KeepAlive(cb);
                    return new PipelineResult(h, shape);
                }
                finally
                {
                    if (fieldUse.HasValue) fieldUse.Value.Dispose();
                }
            }
        }
    }

    /// <summary>What decayfab_pipeline_run made: metrics, the tour and the toolpath with its exports.</summary>
    public sealed class PipelineResult : IDisposable
    {
        internal readonly PipelineResultHandle Handle;
        readonly TourHandle tour;
        readonly ToolpathHandle toolpath;
        readonly Shape shape;

        internal PipelineResult(PipelineResultHandle handle, Shape shape)
        {
            Handle = handle;
            this.shape = shape;
            using (var h = handle.Borrow())
            {
                var p = h.Ptr;
                tour = DecayfabHandle.Create<TourHandle>((out IntPtr t) => NativeMethods.decayfab_pipeline_result_tour(p, out t));
                toolpath = DecayfabHandle.Create<ToolpathHandle>((out IntPtr t) => NativeMethods.decayfab_pipeline_result_toolpath(p, out t));
            }
        }

        /// <summary>The run's metrics.</summary>
        public decayfab_pipeline_metrics Metrics
        {
            get
            {
                var m = new decayfab_pipeline_metrics { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_pipeline_metrics)) };
                using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_pipeline_result_metrics(h.Ptr, ref m));
                return m;
            }
        }

        /// <summary>The tour's metrics (jumps, turns, circuits...).</summary>
        public decayfab_tour_metrics TourMetrics
        {
            get
            {
                var m = new decayfab_tour_metrics { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_tour_metrics)) };
                using (var h = tour.Borrow()) Errors.Check(NativeMethods.decayfab_tour_metrics_get(h.Ptr, ref m));
                return m;
            }
        }

        /// <summary>The toolpath's metrics.</summary>
        public decayfab_toolpath_metrics ToolpathMetrics
        {
            get
            {
                var m = new decayfab_toolpath_metrics { struct_size = (uint)Marshal.SizeOf(typeof(decayfab_toolpath_metrics)) };
                using (var h = toolpath.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_metrics_get(h.Ptr, ref m));
                return m;
            }
        }

        delegate int StageFn(IntPtr result, out IntPtr created);

        T Stage<T>(StageFn fn) where T : DecayfabHandle, new()
        {
            using (var h = Handle.Borrow())
            {
                var p = h.Ptr;
                return DecayfabHandle.Create<T>((out IntPtr created) => fn(p, out created), Handle.Keep);
            }
        }

        // Each stage's output as a new object holding a copy (dispose it).
        public PointSet Points() { return new PointSet(Stage<PointsHandle>(NativeMethods.decayfab_pipeline_result_points)); }
        public Mesh TriangleMesh() { return new Mesh(Stage<MeshHandle>(NativeMethods.decayfab_pipeline_result_triangle_mesh)); }
        public Mesh AlignedMesh() { return new Mesh(Stage<MeshHandle>(NativeMethods.decayfab_pipeline_result_aligned_mesh)); }
        public Mesh QuadMesh() { return new Mesh(Stage<MeshHandle>(NativeMethods.decayfab_pipeline_result_quad_mesh)); }
        public Graph Graph() { return new Graph(Stage<GraphHandle>(NativeMethods.decayfab_pipeline_result_graph)); }
        public Tour Tour() { return new Tour(Stage<TourHandle>(NativeMethods.decayfab_pipeline_result_tour)); }
        public Toolpath Toolpath() { return new Toolpath(Stage<ToolpathHandle>(NativeMethods.decayfab_pipeline_result_toolpath)); }

        /// <summary>Every toolpath segment in print order.</summary>
        public Segment[] Segments() { return new Toolpath(toolpath).Segments(); }

        /// <summary>Copies the toolpath points into caller memory (see Toolpath.CopyPointsTo).</summary>
        public int CopyPointsTo<T>(T[] destination, int startIndex = 0) where T : struct
        {
            return new Toolpath(toolpath).CopyPointsTo(destination, startIndex);
        }

        /// <summary>The toolpath points as double[3 * n] (x, y, z mm; RhinoCommon Point3d layout).</summary>
        public double[] ToolpathPoints()
        {
            using (var h = toolpath.Borrow())
            {
                UIntPtr n;
                int status = NativeMethods.decayfab_toolpath_copy_points(h.Ptr, null, UIntPtr.Zero, out n);
                if (status != Constants.DECAYFAB_ERROR_BUFFER_TOO_SMALL) Errors.Check(status);
                var xyz = new double[(int)n.ToUInt64()];
                Errors.Check(NativeMethods.decayfab_toolpath_copy_points(h.Ptr, xyz, new UIntPtr((ulong)xyz.Length), out n));
                return xyz;
            }
        }

        internal delegate int TextCall(IntPtr handle, byte[] buffer, UIntPtr capacity, out UIntPtr length);

        static string Text(DecayfabHandle handle, TextCall call)
        {
            using (var h = handle.Borrow())
            {
                UIntPtr n;
                int status = call(h.Ptr, null, UIntPtr.Zero, out n);
                if (status != Constants.DECAYFAB_ERROR_BUFFER_TOO_SMALL) Errors.Check(status);
                var buffer = new byte[(int)n.ToUInt64() + 1];
                Errors.Check(call(h.Ptr, buffer, new UIntPtr((ulong)buffer.Length), out n));
                return System.Text.Encoding.UTF8.GetString(buffer, 0, (int)n.ToUInt64());
            }
        }

        static decayfab_gcode_options GcodeDefaults()
        {
            decayfab_gcode_options o;
            Errors.Check(NativeMethods.decayfab_gcode_options_default(out o));
            return o;
        }

        static decayfab_svg_options SvgDefaults()
        {
            decayfab_svg_options o;
            Errors.Check(NativeMethods.decayfab_svg_options_default(out o));
            return o;
        }

        /// <summary>Writes G-code (options: null for the defaults).</summary>
        public void WriteGcode(string path, decayfab_gcode_options? options = null)
        {
            var o = options.HasValue ? options.Value : GcodeDefaults();
            using (var h = toolpath.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_write_gcode(h.Ptr, ref o, Utf8.Encode(path)));
        }

        public string GcodeText(decayfab_gcode_options? options = null)
        {
            var o = options.HasValue ? options.Value : GcodeDefaults();
            return Text(toolpath, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_toolpath_gcode_text(p, ref o, b, c, out n));
        }

        /// <summary>Writes the SVG preview over the outline of the run's shape.</summary>
        public void WriteSvg(string path, decayfab_svg_options? options = null)
        {
            var o = options.HasValue ? options.Value : SvgDefaults();
            using (var h = toolpath.Borrow())
            using (var s = shape.Handle.Borrow())
                Errors.Check(NativeMethods.decayfab_toolpath_write_svg(h.Ptr, s.Ptr, ref o, Utf8.Encode(path)));
        }

        public void WriteCsv(string path)
        {
            using (var h = toolpath.Borrow()) Errors.Check(NativeMethods.decayfab_toolpath_write_csv(h.Ptr, Utf8.Encode(path)));
        }

        public string CsvText()
        {
            return Text(toolpath, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_toolpath_csv_text(p, b, c, out n));
        }

        /// <summary>Writes the toolpath's JSON report with the tour's metrics.</summary>
        public void WriteJson(string path)
        {
            using (var h = toolpath.Borrow())
            using (var t = tour.Borrow())
                Errors.Check(NativeMethods.decayfab_toolpath_write_json(h.Ptr, t.Ptr, Utf8.Encode(path)));
        }

        /// <summary>The run's JSON report (toolpath document plus the "pipeline" object).</summary>
        public string ReportJson()
        {
            return Text(Handle, (IntPtr p, byte[] b, UIntPtr c, out UIntPtr n) => NativeMethods.decayfab_pipeline_result_report_json(p, b, c, out n));
        }

        public void Dispose()
        {
            toolpath.Dispose();
            tour.Dispose();
            Handle.Dispose();
        }
    }

    /// <summary>One of the paper's embedded samples: shape, material, field, lengths, options.</summary>
    public sealed class Sample : IDisposable
    {
        public const uint PointSource = 0, LineSource = 1, Gyroid = 2, Image = 3;

        public readonly uint Id;
        public readonly string Name;
        /// <summary>The printed length the paper reports (bounding-box pass included), mm.</summary>
        public readonly double PaperLengthMm;
        /// <summary>The pattern length alone (the pipeline's target), mm.</summary>
        public readonly double PatternLengthMm;
        public readonly Shape Shape;
        public readonly Material Material;
        public readonly Field Field;

        public Sample(uint id)
        {
            NativeLibraryLoader.Initialize();
            Id = id;
            Name = RawInfo(id, out PaperLengthMm, out PatternLengthMm);
            Shape = new Shape(DecayfabHandle.Create<ShapeHandle>((out IntPtr p) => NativeMethods.decayfab_sample_shape(id, out p)));
            Material = new Material(DecayfabHandle.Create<MaterialHandle>((out IntPtr p) => NativeMethods.decayfab_sample_material(id, out p)));
            Field = new Field(DecayfabHandle.Create<FieldHandle>((out IntPtr p) => NativeMethods.decayfab_sample_field(id, out p)));
        }

        // A method of its own (see Pipeline.RawDefaultOptions).
        [MethodImpl(MethodImplOptions.NoInlining)]
        static string RawInfo(uint id, out double paperLengthMm, out double patternLengthMm)
        {
            IntPtr name;
            Errors.Check(NativeMethods.decayfab_sample_name(id, out name));
            Errors.Check(NativeMethods.decayfab_sample_lengths(id, out paperLengthMm, out patternLengthMm));
            return Utf8.Decode(name);
        }

        public static Sample Point() { return new Sample(PointSource); }

        /// <summary>The options the paper prints the sample with.</summary>
        public decayfab_pipeline_options Options
        {
            get
            {
                var o = new decayfab_pipeline_options();
                Errors.Check(NativeMethods.decayfab_sample_pipeline_options(Id, ref o));
                return o;
            }
        }

        /// <summary>Runs the pipeline as the paper prints the sample (options: null for <see cref="Options"/>).</summary>
        public PipelineResult Run(decayfab_pipeline_options? options = null, Func<double, bool> progress = null)
        {
            return Pipeline.Run(Shape, Material, Field, options.HasValue ? options.Value : Options, progress);
        }

        public void Dispose()
        {
            Shape.Dispose();
            Material.Dispose();
            Field.Dispose();
        }
    }
}
