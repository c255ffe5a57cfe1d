#!/usr/bin/env python3
"""Writes the module-definition (.def) file of decayfab's Windows DLL from include/decayfab.h:
``LIBRARY <dll name>`` and every function of the header under EXPORTS. Windows releases ship
the DLL as decayfab-X.Y.dll (cargo names it decayfab.dll), so the import library that C and C++
programs link must be made from this file (``lib.exe /def:decayfab-X.Y.def`` or MinGW's
``dlltool -d``), so that programs ask for decayfab-X.Y.dll (docs/release.md).

    python3 packaging/gen_def.py include/decayfab.h decayfab-0.1.dll > decayfab-0.1.def

Standard library only; scripts/packaging-tests checks the list against the symbols the Linux
library exports.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bindings", "tools"))
from header_model import function_names  # noqa: E402


def definition(header_text, dll_name):
    if not dll_name.lower().endswith(".dll") or os.path.basename(dll_name) != dll_name:
        raise SystemExit("gen_def: expected a DLL file name like decayfab-0.1.dll, got {!r}".format(dll_name))
    names = function_names(header_text)
    if not names:
        raise SystemExit("gen_def: no function declarations found in the header")
    return "LIBRARY {}\nEXPORTS\n{}\n".format(dll_name[: -len(".dll")], "\n".join("    " + n for n in names))


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    with open(argv[0], encoding="utf-8") as f:
        sys.stdout.write(definition(f.read(), argv[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
