// Direction fields: a cross (an angle defined modulo 90°) at every point of the plane, and their
// smoothing into a per-vertex cross field on a mesh (decayfab_field_*).
using System;
using System.Runtime.InteropServices;
using Decayfab.Interop;

namespace Decayfab
{
    /// <summary>A managed stress function (x, y in mm) → (σxx, σyy, σxy) as a decayfab_stress_fn;
    /// an exception inside it makes the sample NaN and is re-thrown by the call that evaluated
    /// the field.</summary>
    public sealed class StressFunction : CallbackHolder
    {
        public delegate void Evaluate(double x, double y, out double sxx, out double syy, out double sxy);

        [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
        delegate void Thunk(IntPtr userData, double x, double y, IntPtr out3);

        readonly Evaluate function;
        readonly Thunk thunk;
        internal readonly IntPtr Pointer;

        public StressFunction(Evaluate function)
        {
            if (function == null) throw new ArgumentNullException("function");
            this.function = function;
            thunk = Invoke;
            Pointer = Marshal.GetFunctionPointerForDelegate(thunk);
        }

        void Invoke(IntPtr userData, double x, double y, IntPtr out3)
        {
            var s = new[] { double.NaN, double.NaN, double.NaN };
            if (!Failed)
            {
                try
                {
                    function(x, y, out s[0], out s[1], out s[2]);
                }
                catch (Exception e)
                {
                    Fail(e);
                    s = new[] { double.NaN, double.NaN, double.NaN };
                }
            }
            Marshal.Copy(s, 0, out3, 3);
        }
    }

    /// <summary>A direction field (immutable). Fields made on a mesh (MeshAngles, Smoothed) also
    /// give their per-vertex angles and singularities.</summary>
    public sealed class Field : IDisposable
    {
        internal readonly FieldHandle Handle;

        internal Field(FieldHandle handle) { Handle = handle; }

        static Field Make(DecayfabHandle.Constructor constructor, object[] keep = null)
        {
            return new Field(DecayfabHandle.Create<FieldHandle>(constructor, keep));
        }

        /// <summary>The same cross everywhere, <paramref name="angleDeg"/> from +x.</summary>
        public static Field Constant(double angleDeg)
        {
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_constant(angleDeg, out p));
        }

        /// <summary>Pointing away from the centre (mm).</summary>
        public static Field Radial(double centerX, double centerY)
        {
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_radial(centerX, centerY, out p));
        }

        /// <summary>Circling the centre (mm) counter-clockwise.</summary>
        public static Field Tangential(double centerX, double centerY)
        {
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_tangential(centerX, centerY, out p));
        }

        /// <summary>Tangent to the polyline xy (double[2 * n], n ≥ 2, mm); blendMm &gt; 0 blends the
        /// segments' crosses into a continuous field.</summary>
        public static Field Polyline(double[] xy, bool closed = false, double blendMm = 0)
        {
            var n = Sizes.Count(xy, "xy");
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_polyline(xy, n, closed ? 1u : 0u, blendMm, out p));
        }

        /// <summary>Along the gradient of the map (options: null for the defaults).</summary>
        public static Field Gradient(DensityMap map, decayfab_gradient_options? options = null)
        {
            return FromMap(map, options, false);
        }

        /// <summary>Along the isolines of the map.</summary>
        public static Field Isoline(DensityMap map, decayfab_gradient_options? options = null)
        {
            return FromMap(map, options, true);
        }

        static Field FromMap(DensityMap map, decayfab_gradient_options? options, bool isoline)
        {
            if (map == null) throw new ArgumentNullException("map");
            var o = options.HasValue ? options.Value : Decayfab.Options.Gradient();
            using (var m = map.Handle.Borrow())
            {
                var mp = m.Ptr;
                return Make((out IntPtr p) => isoline ? NativeMethods.decayfab_field_new_isoline(mp, ref o, out p)
                    : NativeMethods.decayfab_field_new_gradient(mp, ref o, out p), map.Handle.Keep);
            }
        }

        /// <summary>The dominant isoline direction of 8-bit grey pixels (row 0 at the top)
        /// stretched over the rectangle (mm), structure tensor smoothed by sigmaMm.</summary>
        public static Field FromGrayPixels(byte[] pixels, uint width, uint height, double minX, double minY, double widthMm, double heightMm,
            double sigmaMm)
        {
            if (pixels == null) throw new ArgumentNullException("pixels");
            if ((ulong)width * height != (ulong)pixels.Length)
                throw new ArgumentException("pixels: expected width * height = " + ((ulong)width * height) + " values, got " + pixels.Length);
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_gray_pixels(pixels, width, height, 8, minX, minY, widthMm, heightMm, sigmaMm, out p));
        }

        /// <summary>Crosses given at sample points (xy double[2 * n], angles in degrees),
        /// interpolated by inverse-distance weighting with exponent power.</summary>
        public static Field FromSamples(double[] xy, double[] anglesDeg, double power = 2)
        {
            var n = Sizes.Count(xy, "xy");
            if (anglesDeg == null) throw new ArgumentNullException("anglesDeg");
            if ((ulong)anglesDeg.Length != n.ToUInt64()) throw new ArgumentException("anglesDeg: expected one angle per point (" + n + "), got " + anglesDeg.Length);
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_samples(xy, anglesDeg, n, power, out p));
        }

        /// <summary>The first principal stress direction of a managed stress function, called
        /// (on the calling thread, one call at a time) by later calls that evaluate the field.</summary>
        public static Field PrincipalStress(StressFunction.Evaluate function)
        {
            var holder = new StressFunction(function);
            return Make((out IntPtr p) => NativeMethods.decayfab_field_new_principal_stress(holder.Pointer, IntPtr.Zero, out p), new object[] { holder });
        }

        /// <summary>This field turned by offsetDeg counter-clockwise (the medial pattern meshes with
        /// the field rotated by 45°).</summary>
        public Field Rotated(double offsetDeg)
        {
            using (var h = Handle.Borrow())
            {
                var ptr = h.Ptr;
                return Make((out IntPtr p) => NativeMethods.decayfab_field_new_rotated(ptr, offsetDeg, out p), Handle.Keep);
            }
        }

        /// <summary>One cross angle per vertex of the mesh (degrees), blended inside its faces.</summary>
        public static Field MeshAngles(Mesh mesh, double[] anglesDeg)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            if (anglesDeg == null) throw new ArgumentNullException("anglesDeg");
            using (var m = mesh.Handle.Borrow())
            {
                var mp = m.Ptr;
                return Make((out IntPtr p) => NativeMethods.decayfab_field_new_mesh_angles(mp, anglesDeg, Sizes.Length(anglesDeg), out p), mesh.Handle.Keep);
            }
        }

        /// <summary>The field sampled at the vertices of the mesh and smoothed into a per-vertex
        /// cross field (options: null for the defaults).</summary>
        public static Field Smoothed(Mesh mesh, Field field, decayfab_cross_field_options? options = null, Func<double, bool> progress = null)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            if (field == null) throw new ArgumentNullException("field");
            var o = options.HasValue ? options.Value : Decayfab.Options.CrossField();
            var cb = new ProgressCallback(progress);
            var keep = Callbacks.Union(mesh.Handle.Keep, field.Handle.Keep, new object[] { cb });
            using (var m = mesh.Handle.Borrow())
            using (var f = field.Handle.Borrow())
            {
                IntPtr mp = m.Ptr, fp = f.Ptr;
                var result = Make((out IntPtr p) => NativeMethods.decayfab_field_new_smoothed(mp, fp, ref o, cb.Pointer, IntPtr.Zero, out p), keep);
                GC.KeepAlive(cb);
                return result;
            }
        }

        /// <summary>The cross angle (degrees) at each point of xy (double[2 * n]).</summary>
        public double[] Evaluate(double[] xy)
        {
            var n = Sizes.Count(xy, "xy");
            var angles = new double[xy.Length / 2];
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_field_evaluate(h.Ptr, xy, n, angles), Handle.Keep);
            return angles;
        }

        /// <summary>How well the field is defined at each point, in [0, 1].</summary>
        public double[] Confidence(double[] xy)
        {
            var n = Sizes.Count(xy, "xy");
            var c = new double[xy.Length / 2];
            using (var h = Handle.Borrow()) Errors.Check(NativeMethods.decayfab_field_confidence(h.Ptr, xy, n, c), Handle.Keep);
            return c;
        }

        /// <summary>The per-vertex angles (degrees) of a field made on a mesh.</summary>
        public double[] VertexAngles()
        {
            return Arrays.Doubles(Handle, NativeMethods.decayfab_field_vertex_angles, 1);
        }

        /// <summary>The singular faces of a field made on a mesh.</summary>
        public Singularity[] Singularities()
        {
            return Singularity.Read(Handle, NativeMethods.decayfab_field_singularities);
        }

        /// <summary>The solver report of Smoothed.</summary>
        public decayfab_cross_field_report CrossReport
        {
            get { return Arrays.Struct<decayfab_cross_field_report>(Handle, NativeMethods.decayfab_field_cross_report); }
        }

        public void Dispose() { Handle.Dispose(); }
    }
}
