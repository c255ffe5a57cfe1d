#!/usr/bin/env python3
"""Checks bindings/csharp/src/Decayfab.csproj and assembles the NuGet package it describes,
for machines without the .NET SDK (scripts/csharp-tests; a release uses ``dotnet pack``).

    python3 bindings/csharp/tools/pack.py check
        the csproj's version is the header's; it targets netstandard2.0 and net48, allows unsafe
        code, references System.Memory and packs the native libraries as runtimes/<rid>/native
    python3 bindings/csharp/tools/pack.py pack OUT.nupkg TFM=DLL... NATIVE_DIR
        writes the package: lib/<tfm>/Decayfab.dll for each TFM=DLL given (every target framework
        of the csproj must be given), runtimes/<rid>/native/<file> for each NATIVE_DIR/<rid>/<file>,
        build/net48/Decayfab.targets, and the .nuspec with the csproj's metadata

Standard library only.
"""

import os
import re
import sys
import xml.etree.ElementTree as ET
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
CSHARP = os.path.dirname(HERE)
REPO = os.path.dirname(os.path.dirname(CSHARP))
CSPROJ = os.path.join(CSHARP, "src", "Decayfab.csproj")
TARGETS = os.path.join(CSHARP, "build", "Decayfab.targets")
HEADER = os.path.join(REPO, "include", "decayfab.h")
RIDS = {"win-x64", "win-arm64", "osx-x64", "osx-arm64", "linux-x64", "linux-arm64"}


def project():
    root = ET.parse(CSPROJ).getroot()
    props = {}
    for group in root.findall("PropertyGroup"):
        for p in group:
            props[p.tag] = (p.text or "").strip()
    packages = {r.get("Include"): r.get("Version") for r in root.iter("PackageReference")}
    packed = [(n.get("Include"), n.get("PackagePath")) for n in root.iter("None") if n.get("Pack") == "true"]
    return root, props, packages, packed


def header_version():
    with open(HEADER, encoding="utf-8") as f:
        text = f.read()
    parts = [re.search(r"#define DECAYFAB_VERSION_{} (\d+)".format(k), text).group(1) for k in ("MAJOR", "MINOR", "PATCH")]
    return ".".join(parts)


def check():
    root, props, packages, packed = project()
    problems = []
    if root.get("Sdk") != "Microsoft.NET.Sdk":
        problems.append("not an SDK-style project (Sdk=\"Microsoft.NET.Sdk\")")
    frameworks = props.get("TargetFrameworks", "").split(";")
    if sorted(frameworks) != ["net48", "netstandard2.0"]:
        problems.append("TargetFrameworks is {!r}, expected netstandard2.0;net48".format(props.get("TargetFrameworks")))
    if props.get("Version") != header_version():
        problems.append("Version {} differs from the header's {}".format(props.get("Version"), header_version()))
    if props.get("AllowUnsafeBlocks") != "true":
        problems.append("AllowUnsafeBlocks must be true (CopyPointsTo(Span<double>))")
    if "System.Memory" not in packages:
        problems.append("no PackageReference to System.Memory (Span<double> on netstandard2.0 and net48)")
    if not any(path and path.startswith("runtimes/") and path.rstrip("/").endswith("native") for _i, path in packed):
        problems.append("the native libraries are not packed as runtimes/<rid>/native")
    if not any(path == "build/net48/Decayfab.targets" for _i, path in packed):
        problems.append("build/net48/Decayfab.targets is not packed")
    if problems:
        print("Decayfab.csproj: " + "; ".join(problems), file=sys.stderr)
        return 1
    print("ok: Decayfab.csproj targets {}, version {} (the header's)".format(", ".join(frameworks), props["Version"]))
    return 0


def nuspec(props, packages, frameworks):
    groups = "".join(
        '      <group targetFramework="{}">\n{}      </group>\n'.format(
            {"netstandard2.0": ".NETStandard2.0", "net48": ".NETFramework4.8"}[tfm],
            "".join('        <dependency id="{}" version="{}" exclude="Build,Analyzers" />\n'.format(k, v) for k, v in sorted(packages.items())),
        )
        for tfm in frameworks
    )
    return """<?xml version="1.0" encoding="utf-8"?>
<package xmlns="http://schemas.microsoft.com/packaging/2013/05/nuspec.xsd">
  <metadata>
    <id>{id}</id>
    <version>{version}</version>
    <authors>{authors}</authors>
    <license type="expression">{license}</license>
    <description>{description}</description>
    <tags>{tags}</tags>
    <dependencies>
{groups}    </dependencies>
  </metadata>
</package>
""".format(
        id=props["PackageId"], version=props["Version"], authors=props.get("Authors", ""), license=props["PackageLicenseExpression"],
        description=props.get("Description", ""), tags=props.get("PackageTags", "").replace(";", " "), groups=groups,
    )


def pack(out, assemblies, native_dir):
    _root, props, packages, _packed = project()
    frameworks = props["TargetFrameworks"].split(";")
    given = dict(a.split("=", 1) for a in assemblies)
    if sorted(given) != sorted(frameworks):
        print("pack: give one assembly for each target framework {} (got {})".format(frameworks, sorted(given)), file=sys.stderr)
        return 2
    natives = []
    for rid in sorted(os.listdir(native_dir)):
        if rid not in RIDS:
            print("pack: {} is not a runtime identifier ({})".format(rid, ", ".join(sorted(RIDS))), file=sys.stderr)
            return 2
        for name in sorted(os.listdir(os.path.join(native_dir, rid))):
            natives.append(("runtimes/{}/native/{}".format(rid, name), os.path.join(native_dir, rid, name)))
    if not natives:
        print("pack: no native library under " + native_dir, file=sys.stderr)
        return 2
    package_id = props["PackageId"]
    content_types = (
        '<?xml version="1.0" encoding="utf-8"?>\n<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
        '<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml" />'
        '<Default Extension="nuspec" ContentType="application/octet" /><Default Extension="dll" ContentType="application/octet" />'
        '<Default Extension="targets" ContentType="application/octet" /><Default Extension="so" ContentType="application/octet" />'
        '<Default Extension="dylib" ContentType="application/octet" /><Default Extension="1" ContentType="application/octet" />'
        "</Types>"
    )
    rels = (
        '<?xml version="1.0" encoding="utf-8"?>\n<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">'
        '<Relationship Type="http://schemas.microsoft.com/packaging/2010/07/manifest" Target="/{}.nuspec" Id="R0" /></Relationships>'.format(package_id)
    )
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("[Content_Types].xml", content_types)
        z.writestr("_rels/.rels", rels)
        z.writestr(package_id + ".nuspec", nuspec(props, packages, frameworks))
        for tfm in frameworks:
            z.write(given[tfm], "lib/{}/Decayfab.dll".format(tfm))
        for arcname, path in natives:
            z.write(path, arcname)
        z.write(TARGETS, "build/net48/Decayfab.targets")
    print("wrote {} ({} frameworks, {} native files)".format(out, len(frameworks), len(natives)))
    return 0


def main(argv):
    if argv == ["check"]:
        return check()
    if len(argv) >= 4 and argv[0] == "pack":
        return pack(argv[1], argv[2:-1], argv[-1])
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
