// Arrays and structs out of the library, and options filled by their C defaults. Every copy
// happens here once, from library memory into a managed array the caller owns; the zero-copy
// paths (CopyPointsTo) write straight into caller memory instead.
using System;
using System.Runtime.InteropServices;
using Decayfab.Interop;

namespace Decayfab
{
    static class Arrays
    {
        internal delegate int BorrowFn(IntPtr handle, out IntPtr data, out UIntPtr count);
        internal delegate int CopyFn<T>(IntPtr handle, T[] buffer, UIntPtr capacity, out UIntPtr length);
        internal delegate int StructFn(IntPtr handle, out IntPtr value);

        internal static int Count(UIntPtr n, int width)
        {
            ulong total = n.ToUInt64() * (ulong)width;
            if (total > int.MaxValue) throw new OverflowException("decayfab: an array of " + total + " elements does not fit a .NET array");
            return (int)total;
        }

        static IntPtr Borrow(DecayfabHandle handle, BorrowFn fn, int width, out int length)
        {
            using (var h = handle.Borrow())
            {
                IntPtr p;
                UIntPtr n;
                Errors.Check(fn(h.Ptr, out p, out n), handle.Keep);
                length = Count(n, width);
                return p;
            }
        }

        /// <summary>Copies a const double[width * count] the library lends out.</summary>
        internal static double[] Doubles(DecayfabHandle handle, BorrowFn fn, int width)
        {
            int n;
            var p = Borrow(handle, fn, width, out n);
            var a = new double[n];
            if (n > 0) Marshal.Copy(p, a, 0, n);
            return a;
        }

        internal static int[] Ints(DecayfabHandle handle, BorrowFn fn, int width)
        {
            int n;
            var p = Borrow(handle, fn, width, out n);
            var a = new int[n];
            if (n > 0) Marshal.Copy(p, a, 0, n);
            return a;
        }

        internal static uint[] UInts(DecayfabHandle handle, BorrowFn fn, int width)
        {
            var signed = Ints(handle, fn, width);
            var a = new uint[signed.Length];
            Buffer.BlockCopy(signed, 0, a, 0, 4 * signed.Length);
            return a;
        }

        internal static ulong[] ULongs(DecayfabHandle handle, BorrowFn fn)
        {
            int n;
            var p = Borrow(handle, fn, 1, out n);
            var signed = new long[n];
            if (n > 0) Marshal.Copy(p, signed, 0, n);
            var a = new ulong[n];
            Buffer.BlockCopy(signed, 0, a, 0, 8 * n);
            return a;
        }

        /// <summary>Runs a caller-buffer function twice (size, then values).</summary>
        internal static T[] Copied<T>(DecayfabHandle handle, CopyFn<T> fn)
        {
            using (var h = handle.Borrow())
            {
                UIntPtr n;
                int status = fn(h.Ptr, null, UIntPtr.Zero, out n);
                if (status != Constants.DECAYFAB_ERROR_BUFFER_TOO_SMALL) Errors.Check(status, handle.Keep);
                var a = new T[Count(n, 1)];
                if (a.Length > 0) Errors.Check(fn(h.Ptr, a, n, out n), handle.Keep);
                return a;
            }
        }

        /// <summary>A copy of the struct a const S ** accessor points to.</summary>
        internal static T Struct<T>(DecayfabHandle handle, StructFn fn) where T : struct
        {
            using (var h = handle.Borrow())
            {
                IntPtr p;
                Errors.Check(fn(h.Ptr, out p), handle.Keep);
                return (T)Marshal.PtrToStructure(p, typeof(T));
            }
        }

        /// <summary>Sizes of caller memory for a copy of <paramref name="doubles"/> doubles into
        /// <paramref name="destination"/> (an array of T) from element <paramref name="start"/>.</summary>
        internal static long Capacity<T>(T[] destination, int start, string argument) where T : struct
        {
            if (destination == null) throw new ArgumentNullException(argument);
            if (start < 0 || start > destination.Length) throw new ArgumentOutOfRangeException("startIndex", start, "outside the array");
            int size = Marshal.SizeOf(typeof(T));
            if (size % 8 != 0) throw new ArgumentException(argument + ": elements of " + size + " bytes do not hold whole doubles (Point3d is 24, double 8)");
            return (long)(destination.Length - start) * (size / 8);
        }
    }

    /// <summary>The options structs filled with the library's defaults (decayfab_*_default), to
    /// change before a call; pass null to a stage for the defaults unchanged.</summary>
    public static class Options
    {
        delegate int Fill<T>(out T value);

        static T Get<T>(Fill<T> fill) where T : struct
        {
            NativeLibraryLoader.Initialize();
            T value;
            Errors.Check(fill(out value)); // the lambda is compiled when called: after loading (Mono)
            return value;
        }

        public static decayfab_dither_options Dither() { return Get((out decayfab_dither_options o) => NativeMethods.decayfab_dither_options_default(out o)); }
        public static decayfab_triangulation_options Triangulation() { return Get((out decayfab_triangulation_options o) => NativeMethods.decayfab_triangulation_options_default(out o)); }
        public static decayfab_align_options Align() { return Get((out decayfab_align_options o) => NativeMethods.decayfab_align_options_default(out o)); }
        public static decayfab_quad_options Quad() { return Get((out decayfab_quad_options o) => NativeMethods.decayfab_quad_options_default(out o)); }
        public static decayfab_dual_options Dual() { return Get((out decayfab_dual_options o) => NativeMethods.decayfab_dual_options_default(out o)); }
        public static decayfab_tour_options Tour() { return Get((out decayfab_tour_options o) => NativeMethods.decayfab_tour_options_default(out o)); }
        public static decayfab_toolpath_options Toolpath() { return Get((out decayfab_toolpath_options o) => NativeMethods.decayfab_toolpath_options_default(out o)); }
        public static decayfab_gradient_options Gradient() { return Get((out decayfab_gradient_options o) => NativeMethods.decayfab_gradient_options_default(out o)); }
        public static decayfab_cross_field_options CrossField() { return Get((out decayfab_cross_field_options o) => NativeMethods.decayfab_cross_field_options_default(out o)); }
        public static decayfab_svg_options Svg() { return Get((out decayfab_svg_options o) => NativeMethods.decayfab_svg_options_default(out o)); }
        public static decayfab_gcode_options Gcode() { return Get((out decayfab_gcode_options o) => NativeMethods.decayfab_gcode_options_default(out o)); }
        public static decayfab_pipeline_options Pipeline() { return Get((out decayfab_pipeline_options o) => NativeMethods.decayfab_pipeline_options_default(out o)); }
    }

    /// <summary>A singular face of a cross field: its centroid (mm), index in turns (±0.25...)
    /// and face number.</summary>
    public struct Singularity
    {
        public double X, Y, Index;
        public int Face;

        internal delegate int Fn(IntPtr handle, out IntPtr xy, out IntPtr quarters, out IntPtr faces, out UIntPtr count);

        internal static Singularity[] Read(DecayfabHandle handle, Fn fn)
        {
            using (var h = handle.Borrow())
            {
                IntPtr xy, quarters, faces;
                UIntPtr n;
                Errors.Check(fn(h.Ptr, out xy, out quarters, out faces, out n), handle.Keep);
                int count = Arrays.Count(n, 1);
                var c = new double[2 * count];
                var q = new int[count];
                var f = new int[count];
                if (count > 0)
                {
                    Marshal.Copy(xy, c, 0, 2 * count);
                    Marshal.Copy(quarters, q, 0, count);
                    Marshal.Copy(faces, f, 0, count);
                }
                var s = new Singularity[count];
                for (int i = 0; i < count; i++) s[i] = new Singularity { X = c[2 * i], Y = c[2 * i + 1], Index = q[i] / 4.0, Face = f[i] };
                return s;
            }
        }
    }
}
