"""The library search order, its error message, and the version rule."""

import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from decayfab import _loader, _native

PYTHON_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


REAL_LIBRARY = os.environ.get("DECAYFAB_LIBRARY") or _native.library_path
SO = "libdecayfab.so.{}.{}".format(*_native.HEADER_VERSION[:2])


def run_python(code, cwd, env):
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


def clean_environment(**extra):
    env = {k: v for k, v in os.environ.items() if k not in ("DECAYFAB_LIBRARY", "LD_LIBRARY_PATH", "DYLD_LIBRARY_PATH", "PYTHONPATH")}
    env.update(extra)
    return env


class Candidates(unittest.TestCase):
    def test_bundled_first_then_the_environment_variable_which_ends_the_search(self):
        found = _loader.candidates(environ={"DECAYFAB_LIBRARY": "/opt/x/libdecayfab.so"}, package_dir="/p/decayfab", platform="linux")
        self.assertEqual(
            found,
            [("/p/decayfab/" + SO, "bundled"), ("/p/decayfab/libdecayfab.so", "bundled"), ("/opt/x/libdecayfab.so", "$DECAYFAB_LIBRARY")],
        )

    def test_without_the_variable_bundled_then_the_system_search_by_versioned_name(self):
        found = _loader.candidates(environ={}, package_dir="/p/decayfab", platform="linux")
        self.assertEqual(
            found,
            [("/p/decayfab/" + SO, "bundled"), ("/p/decayfab/libdecayfab.so", "bundled"), (SO, "system search"), ("libdecayfab.so", "system search")],
        )

    def test_macos_searches_absolute_folders_with_full_paths(self):
        env = {"DYLD_LIBRARY_PATH": "relative/lib::/opt/lib"}
        found = [p for p, why in _loader.candidates(environ=env, package_dir="/p/decayfab", platform="darwin") if why == "system search"]
        dylib = "libdecayfab.{}.{}.dylib".format(*_native.HEADER_VERSION[:2])
        self.assertEqual(found[:2], ["/opt/lib/" + dylib, "/opt/lib/libdecayfab.dylib"])
        self.assertIn("/usr/local/lib/" + dylib, found)
        self.assertTrue(all(os.path.isabs(p) for p in found), found)

    def test_platform_file_names(self):
        self.assertEqual(_loader.library_file_names("win32", (0, 1)), ["decayfab-0.1.dll", "decayfab.dll"])
        self.assertEqual(_loader.library_file_names("darwin", (0, 1)), ["libdecayfab.0.1.dylib", "libdecayfab.dylib"])
        self.assertEqual(_loader.library_file_names("linux", (0, 1)), ["libdecayfab.so.0.1", "libdecayfab.so"])

    def test_nothing_relative_to_the_working_directory_or_a_source_tree(self):
        env = {"DYLD_LIBRARY_PATH": ".:lib", "DYLD_FALLBACK_LIBRARY_PATH": "x", "LD_LIBRARY_PATH": "."}
        for platform in ("linux", "darwin", "win32"):
            for path, why in _loader.candidates(environ=env, package_dir="/p/bindings/python/decayfab", platform=platform):
                with self.subTest(platform=platform, path=path):
                    # A path is absolute; a bare file name goes to the system loader's search.
                    self.assertTrue(os.path.isabs(path) or os.path.basename(path) == path, path)
                    self.assertNotIn("target", path)


class FindLibrary(unittest.TestCase):
    def opener(self, path):
        self.opened.append(path)
        return "library at " + path

    def setUp(self):
        self.opened = []

    def test_the_bundled_library_wins_over_the_variable(self):
        with tempfile.TemporaryDirectory() as d:
            package, other = os.path.join(d, "decayfab"), os.path.join(d, "other.so")
            os.makedirs(package)
            for p in (os.path.join(package, SO), other):
                open(p, "w").close()
            found, library = _loader.find_library({"DECAYFAB_LIBRARY": other}, package, "linux", self.opener)
            self.assertEqual(found, os.path.join(package, SO))
            self.assertEqual(self.opened, [found])
            os.remove(os.path.join(package, SO))
            found, library = _loader.find_library({"DECAYFAB_LIBRARY": other}, package, "linux", self.opener)
            self.assertEqual(found, other)

    def test_a_relative_variable_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(_loader.DecayfabLoadError) as e:
                _loader.find_library({"DECAYFAB_LIBRARY": "libdecayfab.so"}, d, "linux", self.opener)
            self.assertIn("must be an absolute path", str(e.exception))
            self.assertIn("'libdecayfab.so'", str(e.exception))
            self.assertEqual(self.opened, [])

    def test_a_missing_explicit_file_is_an_error_not_a_reason_to_search_on(self):
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(_loader.DecayfabLoadError) as e:
                _loader.find_library({"DECAYFAB_LIBRARY": "/nonexistent/libdecayfab.so"}, d, "linux", self.opener)
            self.assertIn("does not exist: /nonexistent/libdecayfab.so", str(e.exception))
            self.assertIn(os.path.join(d, SO), str(e.exception))
            self.assertEqual(self.opened, [])

    def test_not_found_lists_every_place_tried(self):
        with tempfile.TemporaryDirectory() as d:
            package = os.path.join(d, "decayfab")

            def refuse(path):
                raise _loader.DecayfabLoadError("no") from OSError(path + ": cannot open shared object file")

            with self.assertRaises(_loader.DecayfabLoadError) as e:
                _loader.find_library({}, package, "linux", refuse)
            message = str(e.exception)
            for path, _why in _loader.candidates(environ={}, package_dir=package, platform="linux"):
                self.assertIn(path, message)
            self.assertIn("cannot open shared object file", message)
            self.assertIn("DECAYFAB_LIBRARY", message)
            self.assertIsInstance(e.exception, ImportError)

    def test_a_file_that_is_no_library_is_reported_with_its_path(self):
        with tempfile.NamedTemporaryFile(suffix=".so") as f:
            f.write(b"not an ELF file")
            f.flush()
            with self.assertRaises(_loader.DecayfabLoadError) as e:
                _loader.open_library(f.name)
            self.assertIn(f.name, str(e.exception))


@unittest.skipUnless(sys.platform.startswith("linux"), "planting and the system search are checked on Linux")
class ImportAsAUserWould(unittest.TestCase):
    """``import decayfab`` in fresh interpreters, from a copy of the package."""

    def setUp(self):
        self.dir = tempfile.TemporaryDirectory()
        self.root = self.dir.name
        self.site = os.path.join(self.root, "site")
        shutil.copytree(os.path.join(PYTHON_DIR, "decayfab"), os.path.join(self.site, "decayfab"), ignore=shutil.ignore_patterns("*.so*", "__pycache__"))
        self.scripts = os.path.join(self.root, "scripts")
        # A scripts folder holding planted files with every name the loader knows, and a
        # source-tree layout: none of them may be opened (they are not libraries at all).
        for rel in [SO, "libdecayfab.so", "decayfab.dll", os.path.join("target", "debug", "libdecayfab.so"), os.path.join("target", "release", SO)]:
            os.makedirs(os.path.dirname(os.path.join(self.scripts, rel)), exist_ok=True)
            with open(os.path.join(self.scripts, rel), "wb") as f:
                f.write(b"planted, not a library")

    def tearDown(self):
        self.dir.cleanup()

    def test_planted_files_in_the_working_directory_are_never_opened(self):
        r = run_python("import decayfab", self.scripts, clean_environment(PYTHONPATH=self.site))
        self.assertNotEqual(r.returncode, 0, r.stdout)
        self.assertIn("library not found", r.stderr)
        self.assertNotIn("planted", r.stderr)
        self.assertNotIn("invalid ELF", r.stderr)
        self.assertNotIn(self.scripts, r.stderr)

    def test_the_system_search_finds_the_versioned_name_on_ld_library_path(self):
        lib_dir = os.path.join(self.root, "prefix", "lib")
        os.makedirs(lib_dir)
        os.symlink(os.path.realpath(REAL_LIBRARY), os.path.join(lib_dir, SO))
        code = "import decayfab; print(decayfab.library_path); print(decayfab.version_string())"
        r = run_python(code, self.scripts, clean_environment(PYTHONPATH=self.site, LD_LIBRARY_PATH=lib_dir))
        self.assertEqual(r.returncode, 0, r.stderr)
        path, version = r.stdout.split()
        self.assertEqual(path, os.path.realpath(REAL_LIBRARY))
        self.assertEqual(version, "{}.{}.{}".format(*_native.HEADER_VERSION))

    def test_a_bundled_library_is_used_before_the_variable(self):
        bundled = os.path.join(self.site, "decayfab", SO)
        shutil.copyfile(REAL_LIBRARY, bundled)
        code = "import decayfab; print(decayfab.library_path)"
        r = run_python(code, self.scripts, clean_environment(PYTHONPATH=self.site, DECAYFAB_LIBRARY="/nonexistent/libdecayfab.so"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout.strip(), bundled)

    def test_import_fails_clearly_for_a_missing_explicit_library(self):
        r = run_python("import decayfab", self.scripts, clean_environment(PYTHONPATH=self.site, DECAYFAB_LIBRARY="/nonexistent/libdecayfab.so"))
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("DecayfabLoadError", r.stderr)
        self.assertIn("does not exist: /nonexistent/libdecayfab.so", r.stderr)


class Version(unittest.TestCase):
    def test_loaded_library_matches_the_header(self):
        self.assertTrue(_native.compatible(_native.library_version))
        self.assertEqual(_native.version_tuple(_native.lib.decayfab_version()), _native.library_version)

    def test_rule(self):
        self.assertTrue(_native.compatible((0, 1, 7), (0, 1, 0)))
        self.assertFalse(_native.compatible((0, 2, 0), (0, 1, 0)))  # a minor breaks the ABI before 1.0
        self.assertFalse(_native.compatible((1, 1, 0), (0, 1, 0)))
        self.assertTrue(_native.compatible((1, 3, 0), (1, 2, 0)))
        self.assertFalse(_native.compatible((1, 1, 0), (1, 2, 0)))
        self.assertFalse(_native.compatible((2, 0, 0), (1, 2, 0)))



class FakeLibrary:
    """Stands for a CDLL reporting ``version``; it has no other function."""

    def __init__(self, version):
        def decayfab_version():
            return (version[0] << 16) | (version[1] << 8) | version[2]

        self.decayfab_version = decayfab_version


class VersionCheckAtLoad(unittest.TestCase):
    def test_another_minor_version_is_refused_naming_both(self):
        with self.assertRaises(_loader.DecayfabLoadError) as e:
            _native._declare(FakeLibrary((0, 2, 0)), "/x/libdecayfab.so")
        self.assertIn("/x/libdecayfab.so is version 0.2.0", str(e.exception))
        self.assertIn("0.1.x", str(e.exception))

    def test_a_missing_function_is_named(self):
        with self.assertRaises(_loader.DecayfabLoadError) as e:
            _native._declare(FakeLibrary(_native.HEADER_VERSION), "/x/libdecayfab.so")
        self.assertIn("lacks decayfab_version_string", str(e.exception))


if __name__ == "__main__":
    unittest.main()
