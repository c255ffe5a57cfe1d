// Finds the decayfab library and makes every DllImport of NativeMethods resolve to its full
// path, without taking anything over that belongs to the host or another plugin:
//   .NET Core 3+ / .NET 5+ (Rhino 8): NativeLibrary.Load(full path), and a handler on the
//       ResolvingUnmanagedDll event of the load context that loaded this assembly, answering
//       only for this assembly and NativeMethods.Library. It never calls SetDllImportResolver
//       (an assembly has one resolver, and it belongs to whoever compiled the assembly: a host
//       that registered its own keeps it, and its resolver is asked first).
//   Mono (Rhino 7 on Mac): dlopen(full path), then a dllmap of NativeMethods.Library to it.
//   .NET Framework (Rhino 7 on Windows): LoadLibraryW(full path), so that the DllImport finds the
//       module already loaded under its name, decayfab-X.Y.dll.
// The runtime is detected when the code runs (reflection for the .NET Core API), so one build
// (netstandard2.0 or net48) serves every host. Then two checks: the DllImport binding reaches
// the very file that was loaded (a pointer into its image compared with one read through the
// load handle), and decayfab_version() against the header version of NativeMethods.
//
// Search order: the path given to Initialize(path); $DECAYFAB_LIBRARY; the folder of this
// assembly (a Rhino plugin ships the library beside its .rhp/.gha; skipped for an assembly
// loaded from memory, whose Location is empty); the application's base folder.
//
// Mono resolves a P/Invoke when it JIT-compiles the method that calls it, and remembers a
// failure: the managed API (Shape, DensityMap, ...) loads the library in a method that makes no
// native call itself. Code calling NativeMethods directly must do the same: call
// Library.Initialize() (or create any decayfab object) before a method that calls NativeMethods
// is first run.
using System;
using System.Collections.Generic;
using System.IO;
using System.Reflection;
using System.Runtime.InteropServices;
using System.Text;
using Decayfab.Interop;

namespace Decayfab
{
    /// <summary>The library could not be found, opened, or is of another version.</summary>
    public sealed class DecayfabLoadException : Exception
    {
        public DecayfabLoadException(string message) : base(message) { }
        public DecayfabLoadException(string message, Exception inner) : base(message, inner) { }
    }

    /// <summary>Loads the native library once per process (thread-safe).</summary>
    public static class NativeLibraryLoader
    {
        public const string EnvironmentVariable = "DECAYFAB_LIBRARY";

        static readonly object Gate = new object();
        static string loadedPath;

        /// <summary>The full path of the loaded library (null before loading).</summary>
        public static string LoadedPath { get { lock (Gate) return loadedPath; } }

        /// <summary>How the library was bound: "netcore", "mono" or "windows" (null before loading).</summary>
        public static string Binding { get; private set; }

        /// <summary>The file names of the library on this platform, preferred first: the versioned
        /// release name, then (not on Windows, where the DllImport needs the versioned name) the
        /// name cargo builds.</summary>
        public static string[] LibraryFileNames()
        {
            string mm = NativeMethods.HeaderVersionMajor + "." + NativeMethods.HeaderVersionMinor;
            if (IsWindows) return new[] { NativeMethods.Library + ".dll" };
            if (IsMac) return new[] { "libdecayfab." + mm + ".dylib", "libdecayfab.dylib" };
            return new[] { "libdecayfab.so." + mm, "libdecayfab.so" };
        }

        /// <summary>The NuGet runtime identifier of this process (win-x64, osx-arm64, linux-x64...),
        /// or null for an architecture no package is built for.</summary>
        public static string RuntimeIdentifier()
        {
            string arch;
            switch (RuntimeInformation.ProcessArchitecture)
            {
                case Architecture.X64: arch = "x64"; break;
                case Architecture.Arm64: arch = "arm64"; break;
                default: return null;
            }
            return (IsWindows ? "win-" : IsMac ? "osx-" : "linux-") + arch;
        }

        static bool IsWindows
        {
            get { return Environment.OSVersion.Platform == PlatformID.Win32NT; }
        }

        static bool IsMac
        {
            get
            {
                if (Environment.OSVersion.Platform == PlatformID.MacOSX) return true;
                // Mono and .NET Core report Unix on macOS.
                return Environment.OSVersion.Platform == PlatformID.Unix && Directory.Exists("/System/Library/Frameworks");
            }
        }

        static bool IsMono
        {
            get { return Type.GetType("Mono.Runtime") != null; }
        }

        /// <summary>The places tried, in order, with the rule that named each.</summary>
        public static List<KeyValuePair<string, string>> Candidates(string explicitPath)
        {
            return Candidates(explicitPath, Environment.GetEnvironmentVariable(EnvironmentVariable),
                typeof(NativeLibraryLoader).Assembly.Location, AppDomain.CurrentDomain.BaseDirectory);
        }

        /// <summary>The places tried for the given explicit path, environment value, assembly
        /// location (empty for an assembly loaded from memory) and application folder.</summary>
        public static List<KeyValuePair<string, string>> Candidates(string explicitPath, string fromEnvironment, string assemblyLocation,
            string baseDirectory)
        {
            var found = new List<KeyValuePair<string, string>>();
            if (!string.IsNullOrEmpty(explicitPath))
            {
                found.Add(new KeyValuePair<string, string>(explicitPath, "Initialize(path)"));
                return found;
            }
            if (!string.IsNullOrEmpty(fromEnvironment))
            {
                found.Add(new KeyValuePair<string, string>(fromEnvironment, "$" + EnvironmentVariable));
                return found;
            }
            var folders = new List<KeyValuePair<string, string>>();
            if (!string.IsNullOrEmpty(assemblyLocation))
                folders.Add(new KeyValuePair<string, string>(Path.GetDirectoryName(assemblyLocation), "assembly folder"));
            if (!string.IsNullOrEmpty(baseDirectory))
                folders.Add(new KeyValuePair<string, string>(baseDirectory, "application folder"));
            var rid = RuntimeIdentifier();
            foreach (var folder in folders)
            {
                foreach (var name in LibraryFileNames())
                    found.Add(new KeyValuePair<string, string>(Path.Combine(folder.Key, name), folder.Value));
                // The NuGet layout, as a .NET build output keeps it.
                if (rid != null)
                    foreach (var name in LibraryFileNames())
                        found.Add(new KeyValuePair<string, string>(Path.Combine(Path.Combine(Path.Combine(Path.Combine(folder.Key, "runtimes"), rid), "native"), name),
                            folder.Value + ", runtimes/" + rid + "/native"));
            }
            return found;
        }

        /// <summary>Loads the library (once; later calls return the loaded path). Pass the full
        /// path to choose the file; null searches (see the class comment).</summary>
        public static string Initialize(string path = null)
        {
            lock (Gate)
            {
                if (loadedPath != null)
                {
                    if (path != null && Path.GetFullPath(path) != loadedPath)
                        throw new DecayfabLoadException("decayfab: already loaded from " + loadedPath + ", cannot switch to " + path);
                    return loadedPath;
                }
                if (path != null && !Path.IsPathRooted(path))
                    throw new DecayfabLoadException("decayfab: Initialize(path) needs an absolute path, got \"" + path +
                        "\" (a relative path would depend on the working directory)");
                var tried = Candidates(path);
                string chosen = null;
                foreach (var c in tried)
                {
                    if (Path.IsPathRooted(c.Key) && File.Exists(c.Key)) { chosen = Path.GetFullPath(c.Key); break; }
                }
                if (chosen == null)
                {
                    var sb = new StringBuilder("decayfab: library not found; tried:");
                    foreach (var c in tried)
                    {
                        sb.Append("\n  - ").Append(c.Key).Append(" (").Append(c.Value);
                        if (!Path.IsPathRooted(c.Key)) sb.Append(", not an absolute path");
                        sb.Append(")");
                    }
                    sb.Append("\n(set ").Append(EnvironmentVariable).Append(" to the library's full path, or call NativeLibraryLoader.Initialize(path))");
                    throw new DecayfabLoadException(sb.ToString());
                }
                IntPtr handle = Preload(chosen);
                CheckBinding(chosen, handle);
                CheckVersion(chosen);
                loadedPath = chosen;
                return chosen;
            }
        }

        static IntPtr Preload(string fullPath)
        {
            if (NetCore.Available)
            {
                IntPtr h = NetCore.Load(fullPath);
                NetCore.Answer(typeof(NativeMethods).Assembly, NativeMethods.Library, h);
                Binding = "netcore";
                return h;
            }
            if (IsWindows)
            {
                if (!string.Equals(Path.GetFileName(fullPath), NativeMethods.Library + ".dll", StringComparison.OrdinalIgnoreCase))
                    throw new DecayfabLoadException("decayfab: on .NET Framework the library's file must be named " + NativeMethods.Library +
                        ".dll (the name the DllImport asks Windows for), got " + fullPath);
                IntPtr h = Win32.LoadLibraryW(Utf16z(fullPath));
                if (h == IntPtr.Zero)
                    throw new DecayfabLoadException("decayfab: cannot load " + fullPath + " (Win32 error " + Marshal.GetLastWin32Error() + ")");
                Binding = "windows";
                return h;
            }
            IntPtr handle = Posix.Open(fullPath);
            if (IsMono)
            {
                try
                {
                    MonoRuntime.mono_dllmap_insert(IntPtr.Zero, Utf8.Encode(NativeMethods.Library), null, Utf8.Encode(fullPath), null);
                }
                catch (Exception e)
                {
                    if (!(e is EntryPointNotFoundException || e is DllNotFoundException)) throw;
                    // An embedded Mono without its symbols in the global scope: Mono's own
                    // probing (the assembly's folder) remains; the binding check below tells.
                }
            }
            Binding = "mono";
            return handle;
        }

        [UnmanagedFunctionPointer(CallingConvention.Cdecl)]
        delegate IntPtr VersionStringFn();

        // Not inlined into Initialize: Mono resolves the P/Invokes of a method when it compiles it,
        // so this must be compiled after Preload has run.
        [System.Runtime.CompilerServices.MethodImpl(System.Runtime.CompilerServices.MethodImplOptions.NoInlining)]
        static void CheckBinding(string fullPath, IntPtr handle)
        {
            IntPtr viaImport;
            try
            {
                viaImport = NativeMethods.decayfab_version_string();
            }
            catch (Exception e)
            {
                if (!(e is DllNotFoundException || e is EntryPointNotFoundException || e is BadImageFormatException)) throw;
                throw new DecayfabLoadException("decayfab: " + fullPath + " was loaded but calls do not reach it: " + e.Message, e);
            }
            IntPtr export = NetCore.Available ? NetCore.Export(handle, "decayfab_version_string")
                : IsWindows ? Win32.GetProcAddress(handle, Encoding.ASCII.GetBytes("decayfab_version_string\0")) : Posix.Symbol(handle, "decayfab_version_string");
            if (export == IntPtr.Zero)
                throw new DecayfabLoadException("decayfab: " + fullPath + " does not export decayfab_version_string");
            var direct = (VersionStringFn)Marshal.GetDelegateForFunctionPointer(export, typeof(VersionStringFn));
            if (direct() != viaImport)
                throw new DecayfabLoadException("decayfab: calls to \"" + NativeMethods.Library + "\" reach another copy of the library than " + fullPath +
                    " (the host or another plugin resolved the name first); load this one with Initialize(path) before anything else, or ship the same file");
        }

        [System.Runtime.CompilerServices.MethodImpl(System.Runtime.CompilerServices.MethodImplOptions.NoInlining)]
        static void CheckVersion(string fullPath)
        {
            uint v = NativeMethods.decayfab_version();
            int major = (int)(v >> 16), minor = (int)((v >> 8) & 0xff), patch = (int)(v & 0xff);
            if (!Compatible(major, minor, NativeMethods.HeaderVersionMajor, NativeMethods.HeaderVersionMinor))
                throw new DecayfabLoadException(string.Format(
                    "decayfab: {0} is version {1}.{2}.{3}, but these bindings were written for {4}.{5}.x (header {4}.{5}.{6}); " +
                    "use the library and the bindings of one release", fullPath, major, minor, patch,
                    NativeMethods.HeaderVersionMajor, NativeMethods.HeaderVersionMinor, NativeMethods.HeaderVersionPatch));
        }

        /// <summary>Before 1.0 the same major and minor (a minor may break the ABI); from 1.0 the
        /// same major and at least the header's minor.</summary>
        public static bool Compatible(int libraryMajor, int libraryMinor, int headerMajor, int headerMinor)
        {
            if (libraryMajor != headerMajor) return false;
            return headerMajor == 0 ? libraryMinor == headerMinor : libraryMinor >= headerMinor;
        }

        static byte[] Utf16z(string s)
        {
            return Encoding.Unicode.GetBytes(s + "\0");
        }

        /// <summary>The .NET Core 3+ API (NativeLibrary, AssemblyLoadContext), reached by reflection
        /// so that netstandard2.0 and net48 builds use it when they run on .NET Core or .NET 5+.</summary>
        static class NetCore
        {
            static readonly Type NativeLibraryType = typeof(object).Assembly.GetType("System.Runtime.InteropServices.NativeLibrary");
            static readonly Type LoadContextType = typeof(object).Assembly.GetType("System.Runtime.Loader.AssemblyLoadContext");

            /// <summary>Running on .NET Core 3+ (not Mono, whose class library may carry the types).</summary>
            public static bool Available
            {
                get { return !IsMono && NativeLibraryType != null && LoadContextType != null; }
            }

            static object Call(Type type, string name, Type[] signature, object target, params object[] arguments)
            {
                var method = type.GetMethod(name, signature);
                if (method == null) throw new DecayfabLoadException("decayfab: this runtime lacks " + type.FullName + "." + name);
                try
                {
                    return method.Invoke(target, arguments);
                }
                catch (TargetInvocationException e)
                {
                    throw new DecayfabLoadException("decayfab: " + type.Name + "." + name + " failed: " + e.InnerException.Message, e.InnerException);
                }
            }

            public static IntPtr Load(string fullPath)
            {
                return (IntPtr)Call(NativeLibraryType, "Load", new[] { typeof(string) }, null, fullPath);
            }

            public static IntPtr Export(IntPtr handle, string name)
            {
                IntPtr address = IntPtr.Zero;
                var method = NativeLibraryType.GetMethod("TryGetExport", new[] { typeof(IntPtr), typeof(string), typeof(IntPtr).MakeByRefType() });
                var arguments = new object[] { handle, name, address };
                if (method != null && (bool)method.Invoke(null, arguments)) return (IntPtr)arguments[2];
                return IntPtr.Zero;
            }

            /// <summary>Answers the ResolvingUnmanagedDll event of <paramref name="assembly"/>'s load
            /// context for <paramref name="name"/> from that assembly only.</summary>
            public static void Answer(Assembly assembly, string name, IntPtr handle)
            {
                var context = Call(LoadContextType, "GetLoadContext", new[] { typeof(Assembly) }, null, assembly);
                var resolving = LoadContextType.GetEvent("ResolvingUnmanagedDll");
                if (context == null || resolving == null)
                    throw new DecayfabLoadException("decayfab: this runtime has no AssemblyLoadContext.ResolvingUnmanagedDll for " + assembly.FullName);
                Func<Assembly, string, IntPtr> answer = (from, requested) => from == assembly && requested == name ? handle : IntPtr.Zero;
                resolving.AddEventHandler(context, answer);
            }
        }

        static class Win32
        {
            [DllImport("kernel32", SetLastError = true, ExactSpelling = true)]
            public static extern IntPtr LoadLibraryW(byte[] utf16zPath);

            [DllImport("kernel32", SetLastError = true, ExactSpelling = true)]
            public static extern IntPtr GetProcAddress(IntPtr module, byte[] asciizName);
        }

        static class Posix
        {
            const int RTLD_NOW = 2;

            [DllImport("libdl.so.2", EntryPoint = "dlopen", ExactSpelling = true)]
            static extern IntPtr dlopen_linux(byte[] path, int flags);

            [DllImport("libdl.so.2", EntryPoint = "dlerror", ExactSpelling = true)]
            static extern IntPtr dlerror_linux();

            [DllImport("libdl.so.2", EntryPoint = "dlsym", ExactSpelling = true)]
            static extern IntPtr dlsym_linux(IntPtr handle, byte[] name);

            [DllImport("libSystem.dylib", EntryPoint = "dlopen", ExactSpelling = true)]
            static extern IntPtr dlopen_mac(byte[] path, int flags);

            [DllImport("libSystem.dylib", EntryPoint = "dlerror", ExactSpelling = true)]
            static extern IntPtr dlerror_mac();

            [DllImport("libSystem.dylib", EntryPoint = "dlsym", ExactSpelling = true)]
            static extern IntPtr dlsym_mac(IntPtr handle, byte[] name);

            public static IntPtr Open(string fullPath)
            {
                IntPtr handle;
                string error;
                if (IsMac)
                {
                    handle = dlopen_mac(Utf8.Encode(fullPath), RTLD_NOW);
                    error = handle == IntPtr.Zero ? Utf8.Decode(dlerror_mac()) : null;
                }
                else
                {
                    handle = dlopen_linux(Utf8.Encode(fullPath), RTLD_NOW);
                    error = handle == IntPtr.Zero ? Utf8.Decode(dlerror_linux()) : null;
                }
                if (handle == IntPtr.Zero)
                    throw new DecayfabLoadException("decayfab: cannot load " + fullPath + ": " + error);
                return handle;
            }

            public static IntPtr Symbol(IntPtr handle, string name)
            {
                return IsMac ? dlsym_mac(handle, Utf8.Encode(name)) : dlsym_linux(handle, Utf8.Encode(name));
            }
        }

        static class MonoRuntime
        {
            // Mono's embedding API (mono/metadata/mono-config.h): maps a DllImport name to a file
            // for every assembly (assembly = NULL), as a <dllmap> in a .config file would. The
            // name is versioned (NativeMethods.Library), so only bindings of this ABI version
            // share the mapping.
            [DllImport("__Internal", ExactSpelling = true)]
            public static extern void mono_dllmap_insert(IntPtr assembly, byte[] dll, byte[] func, byte[] tdll, byte[] tfunc);
        }
    }

    /// <summary>NUL-terminated UTF-8 for the C API.</summary>
    public static class Utf8
    {
        public static byte[] Encode(string s)
        {
            if (s == null) throw new ArgumentNullException("s");
            var bytes = new byte[Encoding.UTF8.GetByteCount(s) + 1];
            Encoding.UTF8.GetBytes(s, 0, s.Length, bytes, 0);
            return bytes;
        }

        public static string Decode(IntPtr p)
        {
            if (p == IntPtr.Zero) return null;
            int n = 0;
            while (Marshal.ReadByte(p, n) != 0) n++;
            var bytes = new byte[n];
            Marshal.Copy(p, bytes, 0, n);
            return Encoding.UTF8.GetString(bytes);
        }
    }
}
