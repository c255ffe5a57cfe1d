"""Makes the wheel platform-specific: it bundles the C library, which ctypes loads with any
CPython 3, so the tag is py3-none-<platform>. Everything else is in pyproject.toml."""

import glob
import os

from setuptools import Distribution, setup

try:
    from setuptools.command.bdist_wheel import bdist_wheel
except ImportError:  # setuptools < 70.1
    from wheel.bdist_wheel import bdist_wheel

HERE = os.path.dirname(os.path.abspath(__file__))
LIBRARY_PATTERNS = ("libdecayfab.so*", "libdecayfab*.dylib", "decayfab*.dll")


class BinaryDistribution(Distribution):
    """A distribution with a native part: its files go to platlib, at the wheel's root."""

    def has_ext_modules(self):
        return True


class PlatformWheel(bdist_wheel):
    def finalize_options(self):
        bdist_wheel.finalize_options(self)
        self.root_is_pure = False

    def get_tag(self):
        _python, _abi, platform = bdist_wheel.get_tag(self)
        return "py3", "none", platform

    def run(self):
        found = [p for pattern in LIBRARY_PATTERNS for p in glob.glob(os.path.join(HERE, "decayfab", pattern))]
        if len(found) != 1:
            raise SystemExit(
                "decayfab wheel: expected exactly one library in decayfab/ (copy the stripped shared library "
                "there first), found {}".format(found or "none")
            )
        bdist_wheel.run(self)


setup(distclass=BinaryDistribution, cmdclass={"bdist_wheel": PlatformWheel})
