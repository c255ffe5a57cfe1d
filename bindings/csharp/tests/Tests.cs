// The C# bindings' test program: compiled with Mono's mcs together with ../src/*.cs and run with
// mono by scripts/csharp-tests.
//
//   mono DecayfabTests.exe HEADER            every test (HEADER: include/decayfab.h)
//   mono DecayfabTests.exe --smoke           load, version, one shape (for the loader runs)
//   mono DecayfabTests.exe --list            the test names
//   DECAYFAB_TEST_ONLY=NAME mono ...          only the test NAME (or those whose name contains it)
//
// Ends with one line "csharp: N passed, N failed"; the exit status is 1 on any failure.
using System;
using System.Collections.Generic;
using System.IO;
using System.Linq;
using System.Reflection;
using System.Runtime.CompilerServices;
using System.Runtime.InteropServices;
using System.Text.RegularExpressions;
using System.Threading;
using Decayfab;
using Decayfab.Interop;

static class Tests
{
    static int passed, failed;
    static string headerText;

    static readonly KeyValuePair<string, Action>[] All =
    {
        new KeyValuePair<string, Action>("declarations: every header function, with blittable matching types", Declarations),
        new KeyValuePair<string, Action>("declarations: structs field by field", Structs),
        new KeyValuePair<string, Action>("declarations: constants and header version", ConstantsMatch),
        new KeyValuePair<string, Action>("loader: candidates, version rule, one library per process", Loader),
        new KeyValuePair<string, Action>("version", VersionMatches),
        new KeyValuePair<string, Action>("errors carry status and message", ErrorsCarryMessages),
        new KeyValuePair<string, Action>("errors: freed, foreign and disposed handles", BadHandles),
        new KeyValuePair<string, Action>("errors: the last error is per thread", PerThreadErrors),
        new KeyValuePair<string, Action>("shapes", Shapes),
        new KeyValuePair<string, Action>("maps: sources, images, previews", Maps),
        new KeyValuePair<string, Action>("maps: combine and transfer outlive their inputs", CombineOutlives),
        new KeyValuePair<string, Action>("materials", Materials),
        new KeyValuePair<string, Action>("callbacks: density function, its exception re-thrown", DensityCallbacks),
        new KeyValuePair<string, Action>("callbacks: progress goes on, cancels, re-throws", ProgressCallbacks),
        new KeyValuePair<string, Action>("finalizers free unreferenced handles", Finalizers),
        new KeyValuePair<string, Action>("declarations: struct sizes match the library's struct_size", StructSizes),
        new KeyValuePair<string, Action>("pipeline: the point-source sample, metrics, G-code", PipelineSample),
        new KeyValuePair<string, Action>("pipeline: bad struct_size and NaN option name the field", PipelineErrors),
        new KeyValuePair<string, Action>("pipeline: a cancelling progress callback throws", PipelineCancels),
        new KeyValuePair<string, Action>("metric: sinusoid closed form, blur law, pixels", MetricClosedForms),
        new KeyValuePair<string, Action>("metric: decay fit and the calibration round trip", DecayAndCalibration),
        new KeyValuePair<string, Action>("pipeline: a managed density function runs on the calling thread", PipelineManagedDensity),
        new KeyValuePair<string, Action>("loader: an assembly loaded from memory, relative paths refused", LoaderEdges),
        new KeyValuePair<string, Action>("stages: dither, triangulate, align, quadrangulate, graph, tour, toolpath", StageChain),
        new KeyValuePair<string, Action>("stages: host meshes, Delaunay, host graphs, dual graph", HostMeshesAndGraphs),
        new KeyValuePair<string, Action>("stages: every field source", FieldSources),
        new KeyValuePair<string, Action>("toolpath: zero-copy into double[], Point3d[] and Span<double>", ZeroCopy),
        new KeyValuePair<string, Action>("pipeline: every stage's output of a run", PipelineStages),
    };

    static int Main(string[] args)
    {
        if (args.Length == 1 && args[0] == "--list")
        {
            foreach (var t in All) Console.WriteLine(t.Key);
            return 0;
        }
        if (args.Length == 1 && args[0] == "--smoke")
        {
            Test("smoke: load, version, a shape", Smoke);
        }
        else
        {
            if (args.Length != 1) { Console.Error.WriteLine("usage: DecayfabTests.exe include/decayfab.h | --smoke | --list"); return 2; }
            headerText = StripComments(File.ReadAllText(args[0]));
            foreach (var t in All) Test(t.Key, t.Value);
        }
        Console.WriteLine("csharp: {0} passed, {1} failed", passed, failed);
        return failed == 0 && passed > 0 ? 0 : 1;
    }

    static readonly string Only = Environment.GetEnvironmentVariable("DECAYFAB_TEST_ONLY");

    static void Test(string name, Action body)
    {
        if (!string.IsNullOrEmpty(Only) && name != Only && (All.Any(t => t.Key == Only) || !name.Contains(Only))) return;
        try
        {
            body();
            passed++;
            Console.WriteLine("ok   " + name);
        }
        catch (Exception e)
        {
            failed++;
            Console.WriteLine("FAIL " + name + ": " + e);
        }
    }

    static void Check(bool condition, string what)
    {
        if (!condition) throw new Exception("check failed: " + what);
    }

    static void Near(double a, double b, double tolerance, string what)
    {
        if (!(Math.Abs(a - b) <= tolerance)) throw new Exception(string.Format("check failed: {0}: {1} != {2}", what, a, b));
    }

    static T Throws<T>(Action a, string needle = null) where T : Exception
    {
        try
        {
            a();
        }
        catch (T e)
        {
            if (needle != null && !e.Message.Contains(needle))
                throw new Exception(string.Format("{0} message \"{1}\" lacks \"{2}\"", typeof(T).Name, e.Message, needle));
            return e;
        }
        throw new Exception("expected " + typeof(T).Name);
    }

    static DecayfabException ThrowsStatus(Status status, Action a, string needle = null)
    {
        var e = Throws<DecayfabException>(a, needle);
        Check(e.Status == status, "status " + e.Status + " == " + status);
        return e;
    }

    static void Smoke()
    {
        var path = Library.Initialize();
        Console.WriteLine("     loaded " + path + ", version " + Library.VersionString);
        using (var s = Shape.Rectangle(0, 0, 10, 20)) Near(s.Area, 200, 1e-12, "area");
    }

    // -----------------------------------------------------------------------------------------
    // Declarations against the header

    static string StripComments(string text)
    {
        text = Regex.Replace(text, @"/\*.*?\*/", "", RegexOptions.Singleline);
        return Regex.Replace(text, @"//[^\n]*", "");
    }

    static HashSet<string> Opaque()
    {
        return new HashSet<string>(Regex.Matches(headerText, @"typedef struct (decayfab_\w+) \1;").Cast<Match>().Select(m => m.Groups[1].Value));
    }

    static readonly Dictionary<string, Type> Scalars = new Dictionary<string, Type>
    {
        { "double", typeof(double) }, { "float", typeof(float) }, { "int32_t", typeof(int) }, { "uint32_t", typeof(uint) },
        { "uint64_t", typeof(ulong) }, { "size_t", typeof(UIntPtr) }, { "uint8_t", typeof(byte) }, { "uint16_t", typeof(ushort) },
    };

    static readonly Type[] NotBlittable = { typeof(bool), typeof(string), typeof(char), typeof(System.Text.StringBuilder), typeof(object) };

    /// <summary>Whether the C# parameter type may stand for the C type.</summary>
    static bool Accepts(string cType, Type t, HashSet<string> opaque)
    {
        var words = cType.Replace("*", " * ").Split(new[] { ' ' }, StringSplitOptions.RemoveEmptyEntries);
        int stars = words.Count(w => w == "*");
        var bases = words.Where(w => w != "const" && w != "struct" && w != "*").ToArray();
        var b = bases.Single();
        if (stars == 0)
        {
            if (b.EndsWith("_fn")) return t == typeof(IntPtr); // callbacks: Marshal.GetFunctionPointerForDelegate
            if (b == "void") return t == typeof(void);
            return Scalars.ContainsKey(b) && Scalars[b] == t;
        }
        if (t == typeof(IntPtr)) return true;                        // any pointer
        if (t.IsByRef)                                              // out/ref T = T *
        {
            var e = t.GetElementType();
            if (stars == 1 && Scalars.ContainsKey(b)) return Scalars[b] == e;
            if (stars == 1 && !opaque.Contains(b)) return e.IsValueType && e.Name == b;  // options struct
            return e == typeof(IntPtr);                               // T ** out: a handle or pointer
        }
        if (t.IsArray)                                              // T[] = T *
        {
            var e = t.GetElementType();
            if (b == "char" || b == "void") return e == typeof(byte) || e == typeof(ushort);
            if (opaque.Contains(b)) return e == typeof(IntPtr) && stars == 2;
            return stars == 1 && Scalars.ContainsKey(b) && Scalars[b] == e;
        }
        return false;
    }

    static void Declarations()
    {
        var opaque = Opaque();
        var body = headerText.Substring(headerText.IndexOf("extern \"C\" {", StringComparison.Ordinal));
        var methods = typeof(NativeMethods).GetMethods(BindingFlags.Public | BindingFlags.Static)
            .Where(m => (m.Attributes & MethodAttributes.PinvokeImpl) != 0).ToList();
        var byEntry = new Dictionary<string, List<MethodInfo>>();
        foreach (var m in methods)
        {
            var import = (DllImportAttribute)m.GetCustomAttributes(typeof(DllImportAttribute), false).FirstOrDefault();
            var entry = import != null && import.EntryPoint != null ? import.EntryPoint : m.Name;
            if (import != null) Check(import.Value == NativeMethods.Library && import.CallingConvention == CallingConvention.Cdecl, m.Name + ": Cdecl");
            if (!byEntry.ContainsKey(entry)) byEntry[entry] = new List<MethodInfo>();
            byEntry[entry].Add(m);
        }
        var problems = new List<string>();
        var inHeader = new HashSet<string>();
        foreach (Match f in Regex.Matches(body, @"([A-Za-z_][\w \*]*?)\s*\b(decayfab_\w+)\(([^)]*)\);", RegexOptions.Singleline))
        {
            var name = f.Groups[2].Value;
            inHeader.Add(name);
            var ret = Regex.Replace(f.Groups[1].Value, @"\s+", " ").Trim();
            var parameters = Regex.Replace(f.Groups[3].Value, @"\s+", " ").Trim();
            var cTypes = parameters == "void" || parameters == "" ? new string[0]
                : parameters.Split(',').Select(p => Regex.Replace(p.Trim(), @"\w+$", "").Trim()).ToArray();
            List<MethodInfo> overloads;
            if (!byEntry.TryGetValue(name, out overloads)) { problems.Add("missing in NativeMethods: " + name + "(" + parameters + ")"); continue; }
            foreach (var m in overloads)
            {
                var ps = m.GetParameters();
                if (ps.Length != cTypes.Length) { problems.Add(m.Name + ": " + ps.Length + " parameters, the header has " + cTypes.Length); continue; }
                var retOk = ret == "int32_t" ? m.ReturnType == typeof(int) : ret == "void" ? m.ReturnType == typeof(void)
                    : ret == "uint32_t" ? m.ReturnType == typeof(uint) : m.ReturnType == typeof(IntPtr);
                if (!retOk) problems.Add(m.Name + ": return type " + m.ReturnType.Name + " for " + ret);
                for (int i = 0; i < ps.Length; i++)
                {
                    var t = ps[i].ParameterType;
                    var inner = t.IsByRef || t.IsArray ? t.GetElementType() : t;
                    if (NotBlittable.Contains(inner) || typeof(Delegate).IsAssignableFrom(inner) || typeof(SafeHandle).IsAssignableFrom(inner))
                        problems.Add(m.Name + ": parameter " + ps[i].Name + " is not blittable (" + t.Name + ")");
                    else if (!Accepts(cTypes[i], t, opaque))
                        problems.Add(m.Name + ": parameter " + ps[i].Name + " is " + t.Name + ", the header has " + cTypes[i]);
                }
            }
        }
        foreach (var entry in byEntry.Keys)
            if (!inHeader.Contains(entry)) problems.Add("declared but not in the header: " + entry);
        if (problems.Count > 0) throw new Exception("\n  " + string.Join("\n  ", problems));
        Check(inHeader.Count > 40, "the header parses");
    }

    static void Structs()
    {
        var found = Regex.Matches(headerText, @"typedef struct (decayfab_\w+) \{(.*?)\} \1;", RegexOptions.Singleline);
        Check(found.Count >= 3, "structs found");
        foreach (Match s in found)
        {
            var type = typeof(NativeMethods).Assembly.GetType("Decayfab.Interop." + s.Groups[1].Value);
            Check(type != null, s.Groups[1].Value + " is declared");
            Check(type.IsLayoutSequential, type.Name + " is sequential");
            var fields = type.GetFields(BindingFlags.Public | BindingFlags.Instance);
            var decls = s.Groups[2].Value.Split(';').Select(d => Regex.Replace(d.Replace("*", " * "), @"\s+", " ").Trim()).Where(d => d.Length > 0).ToArray();
            Check(fields.Length == decls.Length, type.Name + ": " + fields.Length + " fields, the header has " + decls.Length);
            for (int i = 0; i < decls.Length; i++)
            {
                var cut = decls[i].LastIndexOf(' ');
                var cType = decls[i].Substring(0, cut);
                var name = decls[i].Substring(cut + 1);
                Check(fields[i].Name == name, type.Name + " field " + i + " is " + name);
                Type want;
                if (cType.Contains("*")) want = typeof(IntPtr);                          // const char *: UTF-8 bytes
                else if (cType.StartsWith("struct ")) want = typeof(NativeMethods).Assembly.GetType("Decayfab.Interop." + cType.Substring(7));
                else want = Scalars[cType];
                Check(want == fields[i].FieldType, type.Name + "." + name + " is " + cType);
            }
        }
    }

    static void ConstantsMatch()
    {
        var defines = Regex.Matches(headerText, @"^#define\s+(DECAYFAB_\w+)\s+(.+?)\s*$", RegexOptions.Multiline);
        var version = new int[3];
        var missing = new List<string>();
        foreach (Match d in defines)
        {
            var name = d.Groups[1].Value;
            var text = d.Groups[2].Value.Trim();
            long value;
            if (text == "(size_t)INT32_MAX") value = int.MaxValue;
            else if (!long.TryParse(text, out value)) continue;
            if (name == "DECAYFAB_VERSION_MAJOR") { version[0] = (int)value; continue; }
            if (name == "DECAYFAB_VERSION_MINOR") { version[1] = (int)value; continue; }
            if (name == "DECAYFAB_VERSION_PATCH") { version[2] = (int)value; continue; }
            var field = typeof(Constants).GetField(name);
            if (field == null || Convert.ToInt64(field.GetValue(null)) != value) missing.Add(name + " = " + text);
        }
        if (missing.Count > 0) throw new Exception("Constants lacks or differs on: " + string.Join(", ", missing));
        Check(version[0] == NativeMethods.HeaderVersionMajor && version[1] == NativeMethods.HeaderVersionMinor
            && version[2] == NativeMethods.HeaderVersionPatch, "NativeMethods.HeaderVersion* match the header's DECAYFAB_VERSION_*");
    }

    // -----------------------------------------------------------------------------------------
    // Behaviour

    static void Loader()
    {
        var c = NativeLibraryLoader.Candidates("/x/libdecayfab.so");
        Check(c.Count == 1 && c[0].Key == "/x/libdecayfab.so", "an explicit path is the only candidate");
        Check(NativeLibraryLoader.Compatible(0, 1, 0, 1) && !NativeLibraryLoader.Compatible(0, 2, 0, 1), "before 1.0 a minor breaks the ABI");
        Check(NativeLibraryLoader.Compatible(1, 3, 1, 2) && !NativeLibraryLoader.Compatible(1, 1, 1, 2) && !NativeLibraryLoader.Compatible(2, 0, 1, 2),
            "from 1.0: same major, at least the minor");
        var path = Library.Initialize();
        Check(File.Exists(path), "the loaded path exists");
        Check(Library.Initialize() == path, "initialising again is a no-op");
        Throws<DecayfabLoadException>(() => Library.Initialize("/elsewhere/libdecayfab.so"), "already loaded");
    }

    static void VersionMatches()
    {
        Check(Library.Version == new Version(NativeMethods.HeaderVersionMajor, NativeMethods.HeaderVersionMinor, NativeMethods.HeaderVersionPatch),
            "library version " + Library.Version);
        Check(Library.VersionString == Library.Version.ToString(), "version string");
        Check(Library.StatusName(Status.Cancelled) == "cancelled", "status name");
    }

    static void ErrorsCarryMessages()
    {
        var e = ThrowsStatus(Status.NonFinite, () => Shape.FromRings(new[] { 0.0, 0, 10, 0, double.NaN, 10 }), "outer_xy[4]");
        Check(e.Message.Contains("decayfab_shape_new"), "the message names the function");
        ThrowsStatus(Status.InvalidArgument, () => Shape.FromRings(new double[] { 0, 0, 10, 10, 10, 0, 0, 10 }), "outer");
        ThrowsStatus(Status.OutOfRange, () => Shape.Circle(0, 0, 1, 2), "segments");
        ThrowsStatus(Status.Io, () => DensityMap.FromImageFile("/nonexistent/density.png", 0, 0, 10, 10), "density.png");
        ThrowsStatus(Status.Format, () => DensityMap.FromImageBytes(new byte[] { 1, 2, 3 }, 0, 0, 10, 10));
        using (var m = DensityMap.Constant(0.5))
        {
            ThrowsStatus(Status.InvalidArgument, () => new Material(m, 6, 1.5), "s_min");
            ThrowsStatus(Status.InvalidArgument, () => new Material(m, 1, 2, 3), "strand_families");
            ThrowsStatus(Status.NonFinite, () => m.Gamma(double.NaN));
        }
        Throws<ArgumentException>(() => Shape.FromRings(new double[] { 0, 0, 1 }), "even");
    }

    static void BadHandles()
    {
        var m = DensityMap.Constant(0.5);
        IntPtr raw;
        using (var h = m.Handle.Borrow()) raw = h.Ptr;
        m.Dispose();
        m.Dispose();
        Throws<ObjectDisposedException>(() => m.Evaluate(new double[] { 0, 0 }));
        int status = RawEvaluate(raw);
        Check(status == Constants.DECAYFAB_ERROR_INVALID_HANDLE, "a freed handle is rejected: " + status);
        RawFree(raw); // a double free is detected, not performed
        using (var s = Shape.Rectangle(0, 0, 1, 1))
        using (var h = s.Handle.Borrow())
        {
            status = RawLengthDensity(h.Ptr);
            Check(status == Constants.DECAYFAB_ERROR_INVALID_HANDLE, "a shape is not a material: " + status);
        }
    }

    // Raw NativeMethods calls live in methods of their own, run after the library is loaded
    // (Mono resolves P/Invokes when it compiles the calling method; see NativeLibraryLoader).
    [MethodImpl(MethodImplOptions.NoInlining)]
    static int RawEvaluate(IntPtr map)
    {
        return NativeMethods.decayfab_map_evaluate(map, new double[] { 0, 0 }, new UIntPtr(1), new double[1]);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    static void RawFree(IntPtr map) { NativeMethods.decayfab_map_free(map); }

    [MethodImpl(MethodImplOptions.NoInlining)]
    static int RawLengthDensity(IntPtr material)
    {
        return NativeMethods.decayfab_material_length_density(material, new double[] { 0, 0 }, new UIntPtr(1), new double[1]);
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    static int RawArea(IntPtr shape)
    {
        double area;
        return NativeMethods.decayfab_shape_area(shape, out area);
    }

    static void PerThreadErrors()
    {
        string a = null, b = null;
        var ta = new Thread(() => { try { Shape.Rectangle(0, 0, double.NaN, 1); } catch (DecayfabException e) { a = e.Message; } });
        var tb = new Thread(() => { try { Shape.Rectangle(0, 0, -1, 1); } catch (DecayfabException e) { b = e.Message; } });
        ta.Start(); tb.Start(); ta.Join(); tb.Join();
        Check(a != null && a.Contains("NaN"), "thread a: " + a);
        Check(b != null && b.Contains("-1"), "thread b: " + b);
    }

    static void Shapes()
    {
        var outer = new double[] { 0, 0, 10, 0, 10, 10, 0, 10 };
        var hole = new double[] { 4, 4, 6, 4, 6, 6, 4, 6 };
        using (var s = Shape.FromRings(outer, hole))
        {
            Near(s.Area, 96, 1e-12, "area");
            Near(s.Perimeter, 48, 1e-12, "perimeter");
            Check(s.Bounds.SequenceEqual(new double[] { 0, 0, 10, 10 }), "bounds");
            Check(s.RingCount == 2, "ring count");
            Check(s.GetRing(1).Length == 8, "hole ring");
            ThrowsStatus(Status.OutOfRange, () => s.GetRing(2), "ring");
            Check(s.Contains(new double[] { 5, 5, 1, 1, 20, 20 }).SequenceEqual(new[] { false, true, false }), "contains");
            var d = s.SignedDistance(new double[] { 1, 1, 5, 5 });
            Near(d[0], -1, 1e-12, "inside distance");
            Near(d[1], 1, 1e-12, "distance in the hole");
        }
        using (var c = Shape.Circle(0, 0, 10, 1024)) Near(c.Area, Math.PI * 100, 0.1, "circle area");
    }

    static void Maps()
    {
        using (var m = DensityMap.Point(0, 0, radiusMm: 10, falloff: Falloff.Linear))
        {
            var rho = m.Evaluate(new double[] { 5, 0, 0, 0, 20, 0 });
            Near(rho[0], 0.5, 1e-12, "half way");
            Near(rho[1], 1, 1e-12, "centre");
            Near(rho[2], 0, 1e-12, "outside");
        }
        using (var m = DensityMap.Line(new double[] { 0, 0, 100, 0 }, radiusMm: 10, falloff: Falloff.Linear))
            Near(m.Evaluate(new double[] { 50, 5 })[0], 0.5, 1e-12, "line");
        using (var m = DensityMap.Gyroid(periodMm: 20, rotationDeg: 15))
        {
            var xy = new double[200];
            for (int i = 0; i < 100; i++) { xy[2 * i] = i * 1.7; xy[2 * i + 1] = i * 0.3; }
            var rho = m.Evaluate(xy);
            Check(rho.All(v => v >= 0 && v <= 1) && rho.Max() - rho.Min() > 0.5, "gyroid range");
        }
        using (var m = DensityMap.FromGrayPixels(new byte[] { 0, 255 }, 2, 1, 0, 0, 20, 10))
            Near(m.Evaluate(new double[] { 19.9, 5 })[0], 1, 1e-12, "8-bit pixels");
        using (var m = DensityMap.FromGrayPixels(new ushort[] { 0, 65535 }, 2, 1, 0, 0, 20, 10, invert: true))
            Near(m.Evaluate(new double[] { 0.1, 5 })[0], 1, 1e-12, "16-bit pixels, inverted");
        Throws<ArgumentException>(() => DensityMap.FromGrayPixels(new byte[3], 2, 1, 0, 0, 1, 1), "width * height");
        var dir = Path.Combine(Path.GetTempPath(), "decayfab-csharp-" + Guid.NewGuid().ToString("N"));
        Directory.CreateDirectory(dir);
        try
        {
            var png = Path.Combine(dir, "ramp é.png");
            using (var ramp = DensityMap.FromGrayPixels(new byte[] { 0, 255 }, 2, 1, 0, 0, 2, 1))
                ramp.WritePreviewPng(png, 0, 0, 2, 1, 0.5);
            var bytes = File.ReadAllBytes(png);
            Check(bytes[1] == 'P' && bytes[2] == 'N' && bytes[3] == 'G', "a PNG");
            using (var fromFile = DensityMap.FromImageFile(png, 0, 0, 2, 1))
            using (var fromBytes = DensityMap.FromImageBytes(bytes, 0, 0, 2, 1, outsideFill: 0.5))
            {
                Check(fromFile.Evaluate(new double[] { 1.9, 0.5 })[0] > 0.6, "the preview read back");
                Near(fromBytes.Evaluate(new double[] { -10, 0.5 })[0], 0.5, 1e-12, "outside fill");
            }
            using (var s = Shape.Circle(50, 50, 40))
            using (var g = DensityMap.Gyroid())
            {
                var shapePng = Path.Combine(dir, "shape.png");
                g.WriteShapePreviewPng(shapePng, s, 2);
                Check(new FileInfo(shapePng).Length > 100, "shape preview written");
                ThrowsStatus(Status.Io, () => g.WritePreviewPng(Path.Combine(dir, "missing", "x.png"), 0, 0, 10, 10, 1));
            }
        }
        finally
        {
            Directory.Delete(dir, true);
        }
    }

    static void CombineOutlives()
    {
        var a = DensityMap.Point(0, 0, radiusMm: 10, falloff: Falloff.Linear);
        var b = DensityMap.Constant(0.3);
        var max = DensityMap.Combine(CombineOperation.Max, new[] { a, b });
        var blend = DensityMap.Combine(CombineOperation.Blend, new[] { a, b }, new double[] { 1, 3 });
        a.Dispose();
        b.Dispose();
        var xy = new double[] { 5, 0, 50, 0, 0, 0 };
        var rho = max.Evaluate(xy);
        Near(rho[0], 0.5, 1e-12, "max near");
        Near(rho[1], 0.3, 1e-12, "max far");
        Near(blend.Evaluate(xy)[2], (1 + 3 * 0.3) / 4, 1e-12, "blend");
        using (var inv = max.Invert()) Near(inv.Evaluate(xy)[1], 0.7, 1e-12, "invert");
        using (var g = max.Gamma(2)) Near(g.Evaluate(xy)[0], 0.25, 1e-12, "gamma");
        using (var c = max.Clamp(0.4, 0.45)) Near(c.Evaluate(xy)[0], 0.45, 1e-12, "clamp");
        using (var t = max.Table(new double[] { 0, 1, 1, 0 })) Near(t.Evaluate(xy)[0], 0.5, 1e-12, "table");
        ThrowsStatus(Status.InvalidArgument, () => max.Table(new double[] { 0, 1 }));
        ThrowsStatus(Status.InvalidArgument, () => DensityMap.Combine(CombineOperation.Max, new DensityMap[0]));
        max.Dispose();
        blend.Dispose();
    }

    static void Materials()
    {
        using (var m = DensityMap.Constant(0.5))
        using (var s = Shape.Rectangle(0, 0, 100, 100))
        using (var two = new Material(m, 1, 30))
        using (var one = new Material(m, 1, 30, 1))
        {
            var expected = 2.0 / 30 + 0.5 * (2 - 2.0 / 30);
            Near(two.LengthDensity(new double[] { 1, 1 })[0], expected, 1e-12, "two strand families");
            Near(one.LengthDensity(new double[] { 1, 1 })[0], expected / 2, 1e-12, "one family");
            Near(two.TotalLength(s, 1), expected * 1e4, 1e-6 * expected * 1e4, "total length");
        }
    }

    static void DensityCallbacks()
    {
        int calls = 0;
        bool fail = false;
        var f = DensityMap.FromFunction((x, y) =>
        {
            Interlocked.Increment(ref calls);
            if (fail && x > 5) throw new InvalidOperationException("boom at x=" + x);
            return x / 100;
        });
        var combined = DensityMap.Combine(CombineOperation.Max, new[] { f, DensityMap.Constant(0.1) });
        var material = new Material(combined, 1, 4);
        f.Dispose();
        GC.Collect();
        GC.WaitForPendingFinalizers();
        Near(combined.Evaluate(new double[] { 50, 0 })[0], 0.5, 1e-12, "ramp through the combined map");
        using (var s = Shape.Rectangle(0, 0, 20, 20))
        {
            Check(material.TotalLength(s, 1) > 0, "evaluated by a grid sum too");
            fail = true;
            Throws<InvalidOperationException>(() => combined.Evaluate(new double[] { 1, 1, 10, 1 }), "boom");
            Throws<InvalidOperationException>(() => material.TotalLength(s, 1), "boom");
            fail = false;
            Near(combined.Evaluate(new double[] { 50, 0 })[0], 0.5, 1e-12, "works again");
        }
        Check(calls > 400, "the function was called: " + calls);
        material.Dispose();
        combined.Dispose();
    }

    /// <summary>Stands for a C stage taking a progress callback: reports 0, 0.5, 1 through the
    /// native function pointer and returns CANCELLED when asked to stop.</summary>
    static int FakeStage(IntPtr progress, IntPtr userData)
    {
        if (progress == IntPtr.Zero) return Constants.DECAYFAB_OK;
        var fn = (decayfab_progress_fn)Marshal.GetDelegateForFunctionPointer(progress, typeof(decayfab_progress_fn));
        foreach (var fraction in new[] { 0.0, 0.5, 1.0 })
            if (fn(userData, fraction) != 0) return Constants.DECAYFAB_ERROR_CANCELLED;
        return Constants.DECAYFAB_OK;
    }

    static void ProgressCallbacks()
    {
        var seen = new List<double>();
        ProgressCallback.Run(null, FakeStage);
        ProgressCallback.Run(fraction => { seen.Add(fraction); return true; }, FakeStage);
        Check(seen.SequenceEqual(new[] { 0.0, 0.5, 1.0 }), "every report seen");
        Throws<DecayfabCancelledException>(() => ProgressCallback.Run(fraction => fraction < 0.5, FakeStage));
        Throws<FormatException>(() => ProgressCallback.Run(fraction => { throw new FormatException("from the callback"); }, FakeStage),
            "from the callback");
    }

    [MethodImpl(MethodImplOptions.NoInlining)]
    static IntPtr Abandoned()
    {
        var s = Shape.Rectangle(0, 0, 1, 1);
        using (var h = s.Handle.Borrow()) return h.Ptr;
    }

    static void Finalizers()
    {
        var raw = Abandoned();
        for (int i = 0; i < 1000; i++) Shape.Circle(0, 0, 1, 16);
        GC.Collect();
        GC.WaitForPendingFinalizers();
        GC.Collect();
        Check(RawArea(raw) == Constants.DECAYFAB_ERROR_INVALID_HANDLE, "the finalizer freed it");
    }

    // -----------------------------------------------------------------------------------------
    // Pipeline

    delegate int Filler<T>(out T value);

    static void SizeIs<T>(Filler<T> fill, Func<T, uint> size) where T : struct
    {
        T value;
        Check(fill(out value) == Constants.DECAYFAB_OK, typeof(T).Name + " default");
        Check(size(value) == (uint)Marshal.SizeOf(typeof(T)), typeof(T).Name + ": struct_size " + size(value) + " == Marshal.SizeOf " + Marshal.SizeOf(typeof(T)));
    }

    static void StructSizes()
    {
        NativeLibraryLoader.Initialize();
        SizeIs<decayfab_align_options>(NativeMethods.decayfab_align_options_default, v => v.struct_size);
        SizeIs<decayfab_dither_options>(NativeMethods.decayfab_dither_options_default, v => v.struct_size);
        SizeIs<decayfab_svg_options>(NativeMethods.decayfab_svg_options_default, v => v.struct_size);
        SizeIs<decayfab_gcode_options>(NativeMethods.decayfab_gcode_options_default, v => v.struct_size);
        SizeIs<decayfab_gradient_options>(NativeMethods.decayfab_gradient_options_default, v => v.struct_size);
        SizeIs<decayfab_cross_field_options>(NativeMethods.decayfab_cross_field_options_default, v => v.struct_size);
        SizeIs<decayfab_dual_options>(NativeMethods.decayfab_dual_options_default, v => v.struct_size);
        SizeIs<decayfab_radial_profile>(NativeMethods.decayfab_radial_profile_default, v => v.struct_size);
        SizeIs<decayfab_gyroid_options>(NativeMethods.decayfab_gyroid_options_default, v => v.struct_size);
        SizeIs<decayfab_image_options>(NativeMethods.decayfab_image_options_default, v => v.struct_size);
        SizeIs<decayfab_pipeline_options>(NativeMethods.decayfab_pipeline_options_default, v => v.struct_size);
        SizeIs<decayfab_quad_options>(NativeMethods.decayfab_quad_options_default, v => v.struct_size);
        SizeIs<decayfab_toolpath_options>(NativeMethods.decayfab_toolpath_options_default, v => v.struct_size);
        SizeIs<decayfab_tour_options>(NativeMethods.decayfab_tour_options_default, v => v.struct_size);
        SizeIs<decayfab_triangulation_options>(NativeMethods.decayfab_triangulation_options_default, v => v.struct_size);
    }

    /// <summary>The function is called on the thread that runs the pipeline (here a thread that is
    /// not the main one), and with the library's threads never entering managed code Mono exits
    /// normally afterwards (scripts/csharp-tests runs every test in its own process with a time
    /// limit).</summary>
    static void PipelineManagedDensity()
    {
        int calls = 0, elsewhere = 0, progressElsewhere = 0;
        uint points = 0;
        Exception error = null;
        var runner = new Thread(() =>
        {
            try
            {
                int me = Thread.CurrentThread.ManagedThreadId;
                using (var map = DensityMap.FromFunction((x, y) =>
                {
                    calls++;
                    if (Thread.CurrentThread.ManagedThreadId != me) elsewhere++;
                    return 0.3 + 0.01 * x;
                }))
                using (var material = new Material(map, 4, 8))
                using (var shape = Shape.Rectangle(0, 0, 30, 30))
                {
                    var o = Pipeline.DefaultOptions();
                    o.layers = 1;
                    using (var result = Pipeline.Run(shape, material, null, o, f =>
                    {
                        if (Thread.CurrentThread.ManagedThreadId != me) progressElsewhere++;
                        return true;
                    }))
                        points = (uint)result.Metrics.points;
                }
            }
            catch (Exception e) { error = e; }
        });
        runner.Start();
        runner.Join();
        if (error != null) throw error;
        Check(points > 10, "pipeline points " + points);
        Check(calls > 100, "the density function was called: " + calls);
        Check(elsewhere == 0, "density calls on another thread: " + elsewhere);
        Check(progressElsewhere == 0, "progress calls on another thread: " + progressElsewhere);
    }

    static void PipelineSample()
    {
        using (var sample = Sample.Point())
        {
            Check(sample.Name == "point", "sample name " + sample.Name);
            Check(Math.Abs(sample.PaperLengthMm - sample.PatternLengthMm - 600) < 1e-9, "paper length = pattern + 600 mm pass");
            var fractions = new List<double>();
            using (var result = sample.Run(progress: f => { fractions.Add(f); return true; }))
            {
                var m = result.Metrics;
                Check(m.struct_size == (uint)Marshal.SizeOf(typeof(decayfab_pipeline_metrics)), "metrics struct_size");
                var err = Math.Abs(m.pattern_length_mm - sample.PatternLengthMm) / sample.PatternLengthMm;
                Check(err < 0.03, "pattern length " + m.pattern_length_mm + " within 3% of " + sample.PatternLengthMm);
                var total = result.ToolpathMetrics.pattern_length_mm / 2 + result.ToolpathMetrics.pass_length_mm / 2;
                Check(m.jumps == 0 && result.TourMetrics.jumps == 0, "0 jumps");
                Check(result.TourMetrics.struct_size == (uint)Marshal.SizeOf(typeof(decayfab_tour_metrics)), "tour metrics struct_size");
                Check(result.ToolpathMetrics.struct_size == (uint)Marshal.SizeOf(typeof(decayfab_toolpath_metrics)), "toolpath metrics struct_size");
                Check(total > 0, "toolpath length");
                var xyz = result.ToolpathPoints();
                Check(xyz.Length == 3 * (int)m.toolpath_points, "toolpath points " + xyz.Length);
                Check(fractions.Count > 0 && fractions[fractions.Count - 1] <= 1.0, "progress reported");
                var path = Path.Combine(Path.GetTempPath(), "decayfab-csharp-" + System.Diagnostics.Process.GetCurrentProcess().Id + ".gcode");
                try
                {
                    result.WriteGcode(path);
                    var text = File.ReadAllText(path);
                    Check(text.Contains("G1 X"), "G-code has moves");
                    Check(text == result.GcodeText(), "G-code file and text agree");
                }
                finally { File.Delete(path); }
                Check(result.ReportJson().Contains("\"pipeline\""), "report JSON");
            }
        }
    }

    /// <summary>RhinoCommon's Point3d layout (three doubles, 24 bytes), without RhinoCommon.</summary>
    [StructLayout(LayoutKind.Sequential)]
    struct Point3d
    {
        public double X, Y, Z;
    }

    static void LoaderEdges()
    {
        var fromMemory = NativeLibraryLoader.Candidates(null, null, "", "/app/");
        Check(fromMemory.Count == 2 * NativeLibraryLoader.LibraryFileNames().Length && fromMemory.All(c => c.Value.StartsWith("application folder")),
            "an assembly loaded from memory (empty Location) searches the application folder only");
        var rid = NativeLibraryLoader.RuntimeIdentifier();
        Check(fromMemory.Any(c => c.Key == Path.Combine("/app/", "runtimes/" + rid + "/native/" + NativeLibraryLoader.LibraryFileNames()[0])),
            "and its NuGet layout runtimes/" + rid + "/native");
        var plugin = NativeLibraryLoader.Candidates(null, null, "/plugins/x/Decayfab.dll", "/app/");
        Check(plugin[0].Key == Path.Combine("/plugins/x", NativeLibraryLoader.LibraryFileNames()[0]) && plugin[0].Value == "assembly folder",
            "the assembly folder first");
        Check(NativeLibraryLoader.LibraryFileNames()[0] == "libdecayfab.so." + NativeMethods.HeaderVersionMajor + "." + NativeMethods.HeaderVersionMinor,
            "the versioned name first");
        Check(NativeMethods.Library == "decayfab-" + NativeMethods.HeaderVersionMajor + "." + NativeMethods.HeaderVersionMinor, "versioned DllImport name");
        Library.Initialize();
        var expected = Environment.GetEnvironmentVariable("DECAYFAB_EXPECT_BINDING");
        Check(NativeLibraryLoader.Binding == (string.IsNullOrEmpty(expected) ? "mono" : expected), "binding " + NativeLibraryLoader.Binding);
        Throws<DecayfabLoadException>(() => Library.Initialize("relative/libdecayfab.so"), "already loaded");
    }

    static void StageChain()
    {
        using (var shape = Shape.FromRings(new double[] { 0, 0, 60, 0, 60, 60, 0, 60 }, new double[] { 25, 25, 25, 35, 35, 35, 35, 25 }))
        using (var rho = DensityMap.Point(30, 30, radiusMm: 30, floor: 0.2))
        using (var material = new Material(rho, 1.5, 4.0))
        using (var field = Field.Constant(10))
        using (var f45 = field.Rotated(45))
        {
            var o = Options.Dither();
            o.seed = 7;
            var fractions = new List<double>();
            using (var points = Stages.Dither(shape, material, o, f => { fractions.Add(f); return true; }))
            using (var again = Stages.Dither(shape, material, o))
            {
                var xy = points.Xy();
                Check(xy.Length == 2 * points.Count && points.Count > 100, "points " + points.Count);
                Check(xy.SequenceEqual(again.Xy()), "same seed, same points");
                Check(shape.Contains(xy).All(b => b), "every point inside the shape");
                Check(points.DitherReport.achieved_count.ToUInt64() == (ulong)points.Count, "dither report");
                Check(fractions.Count > 0, "dither progress");
                var spacing = points.TargetSpacing(new double[] { 30, 20, 2, 2 });
                Check(spacing[0] < spacing[1], "denser near the source");
                var t = Options.Triangulation();
                t.even_boundary = 1;
                using (var triangles = Stages.Triangulate(shape, points, null, t))
                using (var aligned = Stages.Align(triangles, shape, f45))
                using (var quads = Stages.Quadrangulate(aligned, f45))
                using (var graph = Graph.Medial(quads))
                using (var tour = Stages.Tour(graph))
                {
                    Check(triangles.Validate().faces.ToUInt64() == (ulong)triangles.FaceCount && triangles.BoundaryLoopCount == 2, "triangle mesh");
                    Check(triangles.FaceDegreeHistogram()[3] == (ulong)triangles.FaceCount, "all triangles");
                    var tv = triangles.VerticesXy();
                    var sv = triangles.SampleVertices();
                    for (int i = 0; i < sv.Length; i++)
                        if (sv[i] >= 0) Check(tv[2 * sv[i]] == xy[2 * i] && tv[2 * sv[i] + 1] == xy[2 * i + 1], "sample vertex " + i);
                    var ar = aligned.AlignReport;
                    Check(ar.after.mean_deviation_deg < ar.before.mean_deviation_deg, "alignment lowers the deviation");
                    Check(aligned.AlignHistogram(true).Sum(v => (double)v) == aligned.AlignHistogram(false).Sum(v => (double)v), "histograms count the same edges");
                    var histogram = quads.FaceDegreeHistogram();
                    ulong quadCount = histogram.Length > 4 ? histogram[4] : 0;
                    Check(quadCount > 0 && (ulong)quads.QuadRemovedEdges().Length == quadCount, "one removed diagonal per quad");
                    Check(quads.QuadReport.quads.ToUInt64() == quadCount, "quad report");
                    Check((ulong)(quads.FaceCount) + quadCount == (ulong)aligned.FaceCount, "faces merged in pairs");
                    var faces4 = quads.Faces4();
                    var offsets = quads.FaceOffsets();
                    var indices = quads.FaceIndices();
                    for (int f = 0; f < quads.FaceCount; f++)
                        for (int k = 0; k < offsets[f + 1] - offsets[f]; k++) Check(faces4[4 * f + k] == indices[offsets[f] + k], "faces4 = CSR");
                    Check(graph.VertexCount == quads.EdgeCount, "a medial vertex per mesh edge");
                    var dh = graph.DegreeHistogram();
                    for (int d = 1; d < dh.Length; d += 2) Check(dh[d] == 0, "no odd degree");
                    Check(graph.Validate().odd_vertices == 0, "Eulerian");
                    bool[] forward;
                    var steps = tour.Steps(out forward);
                    Check(steps.OrderBy(e => e).SequenceEqual(Enumerable.Range(0, graph.EdgeCount).Select(e => (uint)e)), "every edge once");
                    var gEdges = graph.Edges();
                    var vertices = tour.Vertices();
                    var circuits = tour.CircuitOffsets();
                    Check(circuits.Length - 1 == (int)tour.Metrics.circuits, "circuits");
                    for (int c = 0; c + 1 < circuits.Length; c++)
                        for (uint i = circuits[c]; i < circuits[c + 1]; i++)
                        {
                            uint a = gEdges[2 * steps[i] + (forward[i] ? 0 : 1)], b = gEdges[2 * steps[i] + (forward[i] ? 1 : 0)];
                            Check(vertices[i] == a && (i + 1 < circuits[c + 1] ? vertices[i + 1] : vertices[circuits[c]]) == b, "a connected walk");
                        }
                    var to = Options.Toolpath();
                    to.layers = 3;
                    to.layer_height_mm = 0.8;
                    to.extra_pass = Constants.DECAYFAB_EXTRA_PASS_BOUNDING_BOX;
                    using (var path = Stages.Toolpath(graph, tour, shape, to))
                    {
                        var pts = path.Points();
                        var segments = path.Segments();
                        Check(segments.Sum(sg => sg.Count) == path.PointCount && pts.Length == 3 * path.PointCount, "segments partition the points");
                        Check(segments.Select(sg => sg.Layer).Distinct().Count() == 3, "three layers");
                        Check(segments.Any(sg => sg.Kind == SegmentKind.Pass) && segments.Any(sg => sg.Kind == SegmentKind.Travel), "pass and travel");
                        Check(segments.All(sg => sg.Extrude == (sg.Kind != SegmentKind.Travel)), "travel does not extrude");
                        var offs = path.SegmentOffsets();
                        Check(offs.Length == segments.Length + 1 && offs[offs.Length - 1] == path.PointCount, "segment offsets");
                        var layers = path.Layers();
                        var nozzle = path.BuiltWith.nozzle_height_mm;
                        foreach (var sg in segments.Where(x => x.Kind != SegmentKind.Travel))
                            for (int i = sg.Start; i < sg.Start + sg.Count; i++)
                                Check(Math.Abs(pts[3 * i + 2] - (0.8 * layers[i] + nozzle)) < 1e-9, "z of layer " + layers[i]);
                        Check(path.Metrics.layers == 3 && path.BuiltWith.layers == 3, "metrics and options");
                        Near(Enumerable.Range(0, 3).Sum(l => path.LayerMetrics(l).pattern_length_mm), path.Metrics.pattern_length_mm, 1e-6, "layer lengths");
                        ThrowsStatus(Status.OutOfRange, () => path.LayerMetrics(3));
                        Check(path.CsvText().Split('\n').Count(l => l.Length > 0) == path.PointCount + 1, "CSV rows");
                        Check(path.GcodeText().Contains("G1 X") && path.JsonText(tour).Contains("\"layers\"") && path.SvgText(shape).Contains("<svg"), "exports");
                        var dir = Path.Combine(Path.GetTempPath(), "decayfab-cs-" + System.Diagnostics.Process.GetCurrentProcess().Id);
                        Directory.CreateDirectory(dir);
                        try
                        {
                            quads.WriteObj(Path.Combine(dir, "q.obj"));
                            using (var back = Mesh.ReadObj(Path.Combine(dir, "q.obj")))
                                Check(back.FaceIndices().SequenceEqual(quads.FaceIndices()) && back.VerticesXy().SequenceEqual(quads.VerticesXy()), "OBJ round trip");
                            quads.WriteOff(Path.Combine(dir, "q.off"));
                            using (var back = Mesh.ReadOff(Path.Combine(dir, "q.off"))) Check(back.FaceCount == quads.FaceCount, "OFF round trip");
                            quads.WriteSvg(Path.Combine(dir, "q.svg"), shape);
                            points.WriteSvg(Path.Combine(dir, "p.svg"), shape, 0.3);
                            path.WriteCsv(Path.Combine(dir, "t.csv"));
                            path.WriteJson(Path.Combine(dir, "t.json"), tour);
                            path.WriteSvg(Path.Combine(dir, "t.svg"), shape);
                            path.WriteGcode(Path.Combine(dir, "t.gcode"));
                            Check(File.ReadAllText(Path.Combine(dir, "t.gcode")) == path.GcodeText(), "G-code file = text");
                        }
                        finally { Directory.Delete(dir, true); }
                    }
                }
            }
        }
    }

    static void HostMeshesAndGraphs()
    {
        using (var d = Stages.Delaunay(new double[] { 0, 0, 2, 0, 2, 2, 0, 2, 1, 1 }))
            Check(d.FaceCount == 4 && d.EdgeCount == 8, "Delaunay of a square and its centre");
        var xy = new double[] { 0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 2, 1, 2, 2 };
        using (var a = Mesh.FromFaces(xy, new[] { 0, 4, 8, 11 }, new[] { 0, 1, 4, 3, 1, 2, 5, 4, 4, 5, 6 }))
        using (var b = Mesh.FromFaces4(xy, new[] { 0, 1, 4, 3, 1, 2, 5, 4, 4, 5, 6, 6 }))
        {
            Check(a.FaceIndices().SequenceEqual(b.FaceIndices()), "CSR = faces4");
            Check(a.FaceDegreeHistogram().SequenceEqual(new ulong[] { 0, 0, 0, 1, 2 }), "degree histogram");
            Check(a.Validate().boundary_loops.ToUInt64() == 1, "one boundary loop");
            Check(a.Edges().Length == 2 * a.EdgeCount, "edges");
        }
        ThrowsStatus(Status.InvalidArgument, () => Mesh.FromFaces(new double[] { 0, 0, 1, 0, 0, 1 }, new[] { 0, 3 }, new[] { 0, 2, 1 }), "face");
        var gxy = new double[] { 0, 0, 1, 0, 1, 1, -1, 0, -1, -1 };
        using (var g = Graph.FromEdges(gxy, new uint[] { 0, 1, 1, 2, 2, 0, 0, 3, 3, 4, 4, 0 }))
        using (var t = Stages.Tour(g))
        {
            Check(g.DegreeHistogram().SequenceEqual(new ulong[] { 0, 0, 4, 0, 1 }), "host graph degrees");
            Check(t.Metrics.jumps == 0 && t.Metrics.edges == 6, "one closed walk");
        }
        using (var odd = Graph.FromEdges(new double[] { 0, 0, 1, 0, 0, 1 }, new uint[] { 0, 1, 1, 2 }))
            ThrowsStatus(Status.InvalidArgument, () => Stages.Tour(odd).Dispose(), "odd");
        var grid = new double[18];
        for (int k = 0; k < 9; k++) { grid[2 * k] = k % 3; grid[2 * k + 1] = k / 3; }
        using (var quads = Mesh.FromFaces4(grid, new[] { 0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6, 4, 5, 8, 7 }))
        using (var dual = Graph.Dual(quads))
        {
            Check(dual.VertexCount == 4, "a dual vertex per face");
            Check(dual.Positions()[0] == 0.5 && dual.Positions()[1] == 0.5, "at the face centroid");
        }
    }

    static double Mod90(double angleDeg) { return ((angleDeg % 90) + 90) % 90; }

    static void FieldSources()
    {
        using (var f = Field.Constant(100)) Near(Mod90(f.Evaluate(new double[] { 3, 4 })[0]), 10, 1e-9, "constant");
        using (var f = Field.Polyline(new double[] { 0, 0, 10, 0 })) Near(Mod90(f.Evaluate(new double[] { 5, 3 })[0]), 0, 1e-9, "polyline");
        using (var f = Field.Radial(0, 0))
        {
            Near(Mod90(f.Evaluate(new double[] { 1, 1 })[0]), 45, 1e-9, "radial");
            Check(f.Confidence(new double[] { 0, 0 })[0] == 0, "no direction at the centre");
        }
        using (var f = Field.Tangential(0, 0))
        using (var r = f.Rotated(30))
            Near(((r.Evaluate(new double[] { 3, 1 })[0] - f.Evaluate(new double[] { 3, 1 })[0]) % 90 + 90) % 90, 30, 1e-9, "rotated");
        using (var f = Field.FromSamples(new double[] { 0, 0, 10, 0 }, new double[] { 20, 20 })) Near(Mod90(f.Evaluate(new double[] { 5, 5 })[0]), 20, 1e-6, "samples");
        var stripes = new byte[32 * 32];
        for (int i = 0; i < stripes.Length; i++) stripes[i] = (byte)((i % 32) / 4 % 2 == 1 ? 255 : 0);
        using (var f = Field.FromGrayPixels(stripes, 32, 32, 0, 0, 32, 32, 2.0)) Near(Mod90(f.Evaluate(new double[] { 16, 16 })[0]), 0, 1e-6, "image structure");
        using (var m = DensityMap.Point(0, 0, radiusMm: 50))
        using (var g = Field.Gradient(m))
        using (var i = Field.Isoline(m))
        {
            Near(Mod90(g.Evaluate(new double[] { 10, 10 })[0]), 45, 1e-3, "gradient");
            Near(Mod90(i.Evaluate(new double[] { 10, 10 })[0]), 45, 1e-3, "isoline");
        }
        using (var f = Field.PrincipalStress((double x, double y, out double sxx, out double syy, out double sxy) => { sxx = 1; syy = 0; sxy = 0; }))
            Near(Mod90(f.Evaluate(new double[] { 1, 2 })[0]), 0, 1e-9, "principal stress");
        using (var f = Field.PrincipalStress((double x, double y, out double sxx, out double syy, out double sxy) => { throw new InvalidOperationException("stress model"); }))
            Throws<InvalidOperationException>(() => f.Evaluate(new double[] { 1, 2 }), "stress model");
        using (var shape = Shape.Rectangle(0, 0, 40, 40))
        using (var m = DensityMap.Constant(0.5))
        using (var mat = new Material(m, 2, 4))
        using (var pts = Stages.Dither(shape, mat))
        using (var mesh = Stages.Triangulate(shape, pts))
        using (var t = Field.Tangential(20, 20))
        using (var s = Field.Smoothed(mesh, t))
        {
            var angles = s.VertexAngles();
            Check(angles.Length == mesh.VertexCount && angles.All(a => a > -45 - 1e-9 && a <= 45 + 1e-9), "smoothed angles");
            Check(s.CrossReport.iterations > 0, "solver report");
            Check(s.Singularities() != null, "singularities");
            using (var again = Field.MeshAngles(mesh, angles))
            {
                var v = mesh.VerticesXy();
                var at = again.Evaluate(new[] { v[0], v[1] });
                var off = Mod90(at[0] - angles[0]);
                Near(Math.Min(off, 90 - off), 0, 1e-6, "mesh angles at a vertex");
            }
        }
    }

    static void ZeroCopy()
    {
        using (var sample = Sample.Point())
        using (var result = sample.Run())
        using (var path = result.Toolpath())
        {
            var reference = path.Points();
            int n = reference.Length / 3;
            var asDoubles = new double[3 * n + 6];
            Check(path.CopyPointsTo(asDoubles, 3) == n, "double[] at an offset");
            Check(asDoubles.Skip(3).Take(3 * n).SequenceEqual(reference) && asDoubles[0] == 0 && asDoubles[3 * n + 3] == 0, "exact values, nothing outside");
            var rhino = new Point3d[n];
            Check(result.CopyPointsTo(rhino) == n, "Point3d[]");
            for (int i = 0; i < n; i++)
                Check(rhino[i].X == reference[3 * i] && rhino[i].Y == reference[3 * i + 1] && rhino[i].Z == reference[3 * i + 2], "Point3d " + i);
#if !DECAYFAB_NO_SPAN
            var span = new double[3 * n];
            Check(path.CopyPointsTo(new Span<double>(span)) == n && span.SequenceEqual(reference), "Span<double>");
#endif
            var small = new Point3d[n - 1];
            small[0].X = 7;
            ThrowsStatus(Status.BufferTooSmall, () => path.CopyPointsTo(small));
            Check(small[0].X == 7, "a small buffer is untouched");
            Throws<ArgumentOutOfRangeException>(() => path.CopyPointsTo(asDoubles, asDoubles.Length + 1));
            Throws<ArgumentException>(() => path.CopyPointsTo(new int[10]), "whole doubles");
            using (var quads = result.QuadMesh())
            {
                var v = new Point3d[quads.VertexCount];
                Check(quads.CopyVerticesTo(v) == v.Length, "mesh vertices into Point3d[]");
                var xyz = quads.VerticesXyz();
                Check(v[v.Length - 1].X == xyz[xyz.Length - 3] && v[v.Length - 1].Z == 0, "mesh vertex values");
            }
        }
    }

    static void PipelineStages()
    {
        using (var sample = Sample.Point())
        using (var result = sample.Run())
        using (var points = result.Points())
        using (var tri = result.TriangleMesh())
        using (var aligned = result.AlignedMesh())
        using (var quads = result.QuadMesh())
        using (var graph = result.Graph())
        using (var tour = result.Tour())
        using (var path = result.Toolpath())
        {
            var m = result.Metrics;
            Check((ulong)points.Count == m.points, "points");
            Check((ulong)tri.FaceCount == m.triangles, "triangles");
            Check(aligned.Validate().faces.ToUInt64() == (ulong)aligned.FaceCount, "aligned mesh valid");
            bool[] forward;
            Check((ulong)graph.EdgeCount == m.graph_edges && tour.Steps(out forward).Length == graph.EdgeCount && forward.Length == graph.EdgeCount, "graph and tour");
            Check(path.Points().SequenceEqual(result.ToolpathPoints()), "the toolpath");
            Check(result.Segments().Length == path.Segments().Length, "segments");
            var h = quads.FaceDegreeHistogram();
            Check(h.Length > 4 && h[4] == m.quads, "quads");
        }
    }

    static void PipelineErrors()
    {
        using (var sample = Sample.Point())
        {
            var o = sample.Options;
            o.struct_size = 3;
            ThrowsStatus(Status.InvalidArgument, () => sample.Run(o).Dispose(), "struct_size");
            o = sample.Options;
            o.layer_height_mm = double.NaN;
            var e = Throws<DecayfabException>(() => sample.Run(o).Dispose(), "layer_height_mm");
            Check(e.Status == Status.NonFinite || e.Status == Status.InvalidArgument, "status " + e.Status);
        }
    }

    static void PipelineCancels()
    {
        using (var sample = Sample.Point())
        {
            Throws<DecayfabCancelledException>(() => sample.Run(progress: f => f < 0.05).Dispose());
            Throws<FormatException>(() => sample.Run(progress: f => { throw new FormatException("from the callback"); }).Dispose(), "from the callback");
        }
    }

    static void MetricClosedForms()
    {
        // g = 0.5 + A sin(kx): m = A²k²·Area/2 (central differences attenuate by ~1e-3 at 0.1 mm/px),
        // m̃ = k², and a Gaussian blur of σ multiplies m by e^(−k²σ²) away from the edges.
        const double a = 0.2, period = 10, pitch = 0.1, sigma = 0.8;
        const int w = 600, h = 60;
        double k = 2 * Math.PI / period;
        var values = new double[w * h];
        for (int j = 0; j < h; j++)
            for (int i = 0; i < w; i++) values[j * w + i] = 0.5 + a * Math.Sin(k * (i + 0.5) * pitch);
        using (var image = GreyImage.FromValues(values, w, h, pitch))
        using (var blurred = image.Blur(sigma))
        {
            Check(image.Width == w && image.Height == h, "size");
            var b = image.Bounds;
            Near(b[2], w * pitch, 1e-9, "bounds max x");
            Near(b[3], h * pitch, 1e-9, "bounds max y");
            var m = image.Measure();
            Near(m.m / (a * a * k * k * w * h * pitch * pitch / 2), 1, 5e-3, "m of a sinusoid");
            Near(m.m_tilde / (k * k), 1, 5e-3, "m̃ of a sinusoid");
            var inner = new double[] { 15, 0, 30, 6 };
            Near(blurred.Measure(inner).m / image.Measure(inner).m / Math.Exp(-k * k * sigma * sigma), 1, 2e-3, "blur law");
        }
        using (var rgb = GreyImage.FromPixels(new byte[] { 255, 0, 0, 0, 255, 0, 255, 0, 0, 0, 255, 0 }, 2, 2, 3, 1.0))
        using (var coarse = rgb.Resample(2.0))
        {
            Check(coarse.Width == 1 && coarse.Height == 1, "resampled to one pixel");
            Near(coarse.Measure().mean_grey, (0.2126 + 0.7152) / 2, 1e-4, "Rec. 709 luma, averaged");
        }
        Throws<DecayfabException>(() => GreyImage.FromValues(new double[] { 0.5, double.NaN }, 2, 1, 0.1).Dispose(), "values");
        Throws<ArgumentException>(() => GreyImage.FromPixels(new byte[3], 2, 2, 1, 0.1).Dispose(), "pixels");
    }

    static void DecayAndCalibration()
    {
        double halfLife = 36 * 3600.0;
        var times = new double[] { 0, 20000, 100000, 238680 };
        var values = times.Select(t => 3.0 * Math.Pow(0.5, t / halfLife)).ToArray();
        double[] ratios;
        var fit = Decay.Fit(times, values, out ratios);
        Near(fit.half_life_s / halfLife, 1, 1e-9, "fitted half-life");
        Near(ratios[3], Math.Pow(0.5, 238680 / halfLife), 1e-12, "ratio at T2");
        using (var cal = new Calibration(new double[] { 1.5, 3, 6 }, new double[] { 200000, 120000, 90000 }))
        {
            Near(cal.SpacingAtHalfLife(cal.HalfLifeAtSpacing(2.2)), 2.2, 1e-9, "round trip");
            var r = cal.Ranges;
            Check(r[0] == 90000 && r[1] == 200000 && r[2] == 1.5 && r[3] == 6, "ranges " + string.Join(", ", r));
            var e = Throws<DecayfabException>(() => cal.SpacingAtHalfLife(1e6), "half");
            Check(e.Status == Status.OutOfRange, "out of range status");
            using (var wanted = DensityMap.Constant(1.0))
            using (var material = cal.MaterialFor(wanted, 100000, 180000))
                Near(material.LengthDensity(new double[] { 3, 3 })[0], 2 / cal.SpacingAtHalfLife(180000), 1e-9, "designed L at white");
        }
    }
}
