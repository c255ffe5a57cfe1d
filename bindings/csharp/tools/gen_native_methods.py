#!/usr/bin/env python3
"""Generates bindings/csharp/src/NativeMethods.cs from include/decayfab.h: every struct, callback
delegate, constant and function, with blittable P/Invoke signatures only.

    python3 bindings/csharp/tools/gen_native_methods.py           rewrite NativeMethods.cs
    python3 bindings/csharp/tools/gen_native_methods.py --check   exit 1 if it is out of date

Caller-buffer functions (a `capacity` parameter) get a second overload taking each output
buffer as IntPtr, for pinned memory of any element type. The DllImport name is
"decayfab-<major>.<minor>", the versioned name of the release's DLL.

Parameter rules: handles IntPtr (out IntPtr for `struct x **`, IntPtr[] for arrays of handles);
`const T *` arrays T[]; `T *` outputs `out T` when named out_*, the function has no
by-value `count` and its doc comment does not call the output a fixed array like `double[4]`
(else `[Out] T[]`); other `T *` buffers `[Out] T[]`; `const char *` byte[]
(NUL-terminated UTF-8), `char *` `[Out] byte[]`; `const T **` out IntPtr; structs `ref S`
(`out S` for the *_default fillers); callbacks IntPtr (Marshal.GetFunctionPointerForDelegate).
scripts/csharp-tests checks that the committed file is what this script makes.
"""

import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools"))
from header_model import HeaderModel  # noqa: E402  (bindings/tools, shared by both generators)

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(os.path.dirname(HERE)))
HEADER = os.path.join(REPO, "include", "decayfab.h")
OUT = os.path.join(os.path.dirname(HERE), "src", "NativeMethods.cs")

SCALARS = {
    "double": "double", "float": "float", "int32_t": "int", "uint32_t": "uint", "uint64_t": "ulong",
    "size_t": "UIntPtr", "uint8_t": "byte", "uint16_t": "ushort",
}
KEYWORDS = {"params", "object", "base", "checked", "fixed", "string", "operator", "in", "out", "ref", "lock", "event", "internal", "default"}

# Hand-kept extra overloads (same entry point, other blittable element type).
EXTRA = """
        /// <summary>The 16-bit form of decayfab_map_new_gray_pixels (bits = 16).</summary>
        [DllImport(Library, CallingConvention = Cdecl, ExactSpelling = true, EntryPoint = "decayfab_map_new_gray_pixels")]
        public static extern int decayfab_map_new_gray_pixels16(ushort[] pixels, uint width, uint height, uint bits, double min_x,
            double min_y, double width_mm, double height_mm, ref decayfab_image_options options, out IntPtr out_map);
"""


def split_type(c_type):
    words = c_type.replace("*", " * ").split()
    stars = words.count("*")
    base = [w for w in words if w not in ("const", "struct", "*")]
    assert len(base) == 1, c_type
    return words, stars, base[0], words[0] == "const"


class Gen(HeaderModel):
    def __init__(self, text):
        HeaderModel.__init__(self, text)

    def field_type(self, c_type):
        _w, stars, base, _c = split_type(c_type)
        if stars:
            return "IntPtr"
        if base in self.struct_names:
            return base
        return SCALARS[base]

    def simple(self, c_type):
        """Return and callback parameter types (no arrays)."""
        _w, stars, base, _c = split_type(c_type)
        if stars:
            return "IntPtr"
        if base == "void":
            return "void"
        if base.endswith("_fn"):
            return "IntPtr"
        return SCALARS[base]

    def param(self, function, c_type, name, has_count, fixed_array):
        words, stars, base, const = split_type(c_type)
        if stars == 0:
            return ("IntPtr" if base.endswith("_fn") else SCALARS[base]) + " " + name
        if base in self.opaque:
            if stars == 1:
                return "IntPtr " + name
            return ("IntPtr[] " if const else "out IntPtr ") + name
        if base == "void":
            return ("byte[] " if const and name == "pixels" else "IntPtr ") + name
        if stars == 2:
            return "out IntPtr " + name
        if base == "char":
            return ("byte[] " if const else "[Out] byte[] ") + name
        if base in self.struct_names:
            if const:
                return "ref {} {}".format(base, name)
            return ("out " if function.endswith("_default") else "ref ") + base + " " + name
        t = SCALARS[base]
        if const:
            return t + "[] " + name
        if name.startswith("out_") and not has_count and base not in fixed_array:
            return "out {} {}".format(t, name)
        return "[Out] {}[] {}".format(t, name)

    def functions(self):
        body = self.text.split('extern "C" {', 1)[1]
        out = []
        for m in re.finditer(r"([A-Za-z_][\w \*]*?)\s*\b(decayfab_\w+)\(([^)]*)\);", body, flags=re.S):
            ret, name, params = m.groups()
            # A doc comment saying "as `double[4]`" marks the double outputs fixed arrays.
            fixed_array = {t for t in re.findall(r"`(\w+)\[\d+\]`", "\n".join(self.docs.get(name, []))) if t in SCALARS}
            params = " ".join(params.split())
            ps = []
            if params and params != "void":
                for p in params.split(","):
                    m = re.fullmatch(r"(.*?)(\w+)", p.strip())
                    ps.append((" ".join(m.group(1).split()), m.group(2)))
            has_count = any(t == "size_t" and n == "count" for t, n in ps)
            args = [self.param(name, t, ("@" + n if n in KEYWORDS else n), has_count, fixed_array) for t, n in ps]
            out.append((self.simple(" ".join(ret.split())), name, args))
        return out

    def constants(self):
        out = []
        for name, value in re.findall(r"^#define\s+(DECAYFAB_\w+)\s+(.+?)\s*$", self.text, flags=re.M):
            value = value.strip()
            if name.startswith("DECAYFAB_VERSION_") and name != "DECAYFAB_VERSION_STRING":
                continue
            if value == "(size_t)INT32_MAX":
                out.append("        public const long {} = int.MaxValue;".format(name))
            elif re.fullmatch(r"-?\d+", value):
                t = "int" if value.startswith("-") or name == "DECAYFAB_OK" else "uint"
                out.append("        public const {} {} = {};".format(t, name, value))
            elif re.fullmatch(r'"[^"]*"', value):
                out.append("        public const string {} = {};".format(name, value))
        return out

    def version(self):
        d = dict(re.findall(r"^#define\s+(DECAYFAB_VERSION_(?:MAJOR|MINOR|PATCH))\s+(\d+)", self.text, flags=re.M))
        return d["DECAYFAB_VERSION_MAJOR"], d["DECAYFAB_VERSION_MINOR"], d["DECAYFAB_VERSION_PATCH"]

    def render(self):
        o = [
            "// The raw C API of decayfab (include/decayfab.h) for P/Invoke.",
            "//",
            "// GENERATED by bindings/csharp/tools/gen_native_methods.py from the header: do not edit",
            "// (scripts/csharp-tests fails when this file is out of date).",
            "//",
            "// Blittable signatures only: int/uint/ulong/double, UIntPtr for size_t, IntPtr for handles and",
            "// pointers, arrays of blittable element types (pinned, not copied), out/ref of blittable",
            "// structs. No bool, no string marshalling: paths are NUL-terminated UTF-8 byte arrays",
            "// (Utf8.Encode), returned strings are IntPtr (Utf8.Decode). Callbacks are IntPtr from",
            "// Marshal.GetFunctionPointerForDelegate, their delegates kept alive by the caller.",
            "//",
            "// The library is resolved by NativeLibraryLoader before the first call (NativeLibrary resolver",
            "// on .NET 5+, full-path preload on .NET Framework and Mono).",
            "using System;",
            "using System.Runtime.InteropServices;",
            "",
            "namespace Decayfab.Interop",
            "{",
        ]
        for name, fields in self.structs:
            o += ["    /// <summary>{}.</summary>".format(name), "    [StructLayout(LayoutKind.Sequential)]",
                  "    public struct " + name, "    {"]
            o += ["        public {} {};".format(self.field_type(t), f) for t, f in fields]
            o += ["    }", ""]
        for ret, name, params in self.callbacks:
            args = []
            for p in params.split(","):
                m = re.fullmatch(r"(.*?)(\w+)", p.strip())
                args.append("{} {}".format(self.simple(m.group(1)), m.group(2)))
            o += ["    /// <summary>{}.</summary>".format(name), "    [UnmanagedFunctionPointer(CallingConvention.Cdecl)]",
                  "    public delegate {} {}({});".format(self.simple(ret), name, ", ".join(args)), ""]
        o += ["    /// <summary>The DECAYFAB_* constants of the header.</summary>", "    public static class Constants", "    {"]
        o += self.constants()
        o += ["    }", "", "    /// <summary>Every function of include/decayfab.h, in header order.</summary>",
              "    public static class NativeMethods", "    {",
              "        /// <summary>The name every DllImport uses, versioned like the library's file name",
              "        /// (decayfab-X.Y.dll on Windows) so that plugins bound to two ABI versions in one host never",
              "        /// resolve each other's; the loader maps it to the library's full path.</summary>",
              '        public const string Library = "decayfab-{}.{}";'.format(*self.version()[:2]), "",
              "        /// <summary>The header version these declarations were written for (checked at load).</summary>",
              "        public const int HeaderVersionMajor = {}, HeaderVersionMinor = {}, HeaderVersionPatch = {};".format(*self.version()),
              "", "        const CallingConvention Cdecl = CallingConvention.Cdecl;"]
        for ret, name, args in self.functions():
            o += ["", "        [DllImport(Library, CallingConvention = Cdecl, ExactSpelling = true)]",
                  "        public static extern {} {}({});".format(ret, name, ", ".join(args))]
            # Caller-buffer functions also take the buffer as a raw pointer: pinned memory of any
            # layout (a RhinoCommon Point3d[], a Span<double>) is filled without a second copy.
            if any(a.endswith(" capacity") for a in args) and any(a.startswith("[Out] ") and not a.startswith("[Out] byte[]") for a in args):
                raw = [("IntPtr " + a.split()[-1]) if a.startswith("[Out] ") else a for a in args]
                o += ["", "        /// <summary>{} into caller memory (pinned, or native).</summary>".format(name),
                      "        [DllImport(Library, CallingConvention = Cdecl, ExactSpelling = true)]",
                      "        public static extern {} {}({});".format(ret, name, ", ".join(raw))]
        o.append(EXTRA.rstrip("\n"))
        o += ["    }", "}", ""]
        return "\n".join(o)


def main(argv):
    with open(HEADER, encoding="utf-8") as f:
        text = Gen(f.read()).render()
    try:
        with open(OUT, encoding="utf-8") as f:
            current = f.read()
    except FileNotFoundError:
        current = None
    if current == text:
        return 0
    if "--check" in argv:
        print("bindings/csharp/src/NativeMethods.cs is out of date: run bindings/csharp/tools/gen_native_methods.py", file=sys.stderr)
        return 1
    with open(OUT, "w", encoding="utf-8") as f:
        f.write(text)
    print("wrote bindings/csharp/src/NativeMethods.cs")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
