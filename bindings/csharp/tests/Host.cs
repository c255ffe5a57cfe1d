// A host program loading Decayfab.dll the way Rhino and Grasshopper load plugins, run by
// scripts/csharp-tests:
//
//   Host.exe memory DECAYFAB_DLL      the assembly loaded from its bytes (empty Location): the
//                                     library must be found in the application folder
//   Host.exe search DLL WANTED        the assembly loaded from its file: the library must be found
//                                     at WANTED (the NuGet layout: runtimes/<rid>/native/ beside it)
//   Host.exe resolver-first DLL LIB   (.NET Core) the host registers its own DllImportResolver on
//                                     the assembly first: decayfab must keep it, be asked after it,
//                                     and still work
//   Host.exe resolver-after DLL LIB   (.NET Core) the host registers its resolver after decayfab
//                                     has loaded: allowed, since decayfab registered none
//
// Prints one line per check and exits 1 on a failure. Reflection only: the host does not
// reference Decayfab.dll, as a CAD application does not reference its plugins.
using System;
using System.IO;
using System.Reflection;
using System.Runtime.InteropServices;

static class Host
{
    static int failures;
    static int hostResolverCalls;

    static void Check(bool ok, string what)
    {
        Console.WriteLine((ok ? "ok   " : "FAIL ") + what);
        if (!ok) failures++;
    }

    static object Call(Assembly a, string type, string method, params object[] args)
    {
        var t = a.GetType(type, true);
        foreach (var m in t.GetMethods(BindingFlags.Public | BindingFlags.Static))
            if (m.Name == method && m.GetParameters().Length == args.Length)
            {
                try { return m.Invoke(null, args); }
                catch (TargetInvocationException e) { throw e.InnerException; }
            }
        throw new MissingMethodException(type, method);
    }

    static double RectangleArea(Assembly a)
    {
        var shape = Call(a, "Decayfab.Shape", "Rectangle", 0.0, 0.0, 10.0, 20.0);
        try { return (double)shape.GetType().GetProperty("Area").GetValue(shape, null); }
        finally { ((IDisposable)shape).Dispose(); }
    }

    // The host's own resolver: counts what it is asked and leaves every name to the runtime.
    static IntPtr HostResolver(string name, Assembly assembly, DllImportSearchPath? searchPath)
    {
        hostResolverCalls++;
        return IntPtr.Zero;
    }

    static void SetResolver(Assembly a)
    {
        var nativeLibrary = typeof(object).Assembly.GetType("System.Runtime.InteropServices.NativeLibrary", true);
        var set = nativeLibrary.GetMethod("SetDllImportResolver");
        var resolverType = set.GetParameters()[1].ParameterType;
        var resolver = Delegate.CreateDelegate(resolverType, typeof(Host).GetMethod("HostResolver", BindingFlags.NonPublic | BindingFlags.Static));
        try { set.Invoke(null, new object[] { a, resolver }); }
        catch (TargetInvocationException e) { throw e.InnerException; }
    }

    static int Main(string[] args)
    {
        try
        {
            if (args.Length == 2 && args[0] == "memory")
            {
                var a = Assembly.Load(File.ReadAllBytes(args[1]));
                Check(string.IsNullOrEmpty(a.Location), "the assembly has no Location (loaded from memory)");
                var path = (string)Call(a, "Decayfab.Library", "Initialize", new object[] { null });
                Check(Path.GetDirectoryName(path) == Path.GetFullPath(AppDomain.CurrentDomain.BaseDirectory).TrimEnd('/'), "found in the application folder: " + path);
                Check(RectangleArea(a) == 200, "a call works");
            }
            else if (args.Length == 3 && args[0] == "search")
            {
                var a = Assembly.LoadFrom(args[1]);
                var path = (string)Call(a, "Decayfab.Library", "Initialize", new object[] { null });
                Check(path == Path.GetFullPath(args[2]), "found " + path);
                Check(RectangleArea(a) == 200, "a call works");
            }
            else if (args.Length == 3 && args[0] == "resolver-first")
            {
                var a = Assembly.LoadFrom(args[1]);
                SetResolver(a);
                var path = (string)Call(a, "Decayfab.Library", "Initialize", args[2]);
                Check(path == Path.GetFullPath(args[2]), "loaded " + path + " with the host's resolver in place");
                Check(RectangleArea(a) == 200, "a call works");
                Check(hostResolverCalls > 0, "the host's resolver was asked first (" + hostResolverCalls + " times)");
            }
            else if (args.Length == 3 && args[0] == "resolver-after")
            {
                var a = Assembly.LoadFrom(args[1]);
                Call(a, "Decayfab.Library", "Initialize", args[2]);
                Check(RectangleArea(a) == 200, "a call works");
                SetResolver(a); // throws InvalidOperationException if decayfab had registered one
                Check(true, "the host could register its resolver after decayfab loaded");
                Check(RectangleArea(a) == 200, "calls still work");
            }
            else
            {
                Console.Error.WriteLine("usage: Host.exe memory DLL | search DLL WANTED | resolver-first DLL LIB | resolver-after DLL LIB");
                return 2;
            }
        }
        catch (Exception e)
        {
            Check(false, e.GetType().Name + ": " + e.Message);
        }
        return failures == 0 ? 0 : 1;
    }
}
