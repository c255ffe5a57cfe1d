"""The package, its tests and examples parse as Python 3.9 (Rhino 8's CPython), whichever
Python runs the tests."""

import ast
import os
import unittest

PYTHON_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Syntax(unittest.TestCase):
    def test_python_3_9_grammar(self):
        files = []
        for folder in ("decayfab", "tests", "examples", "rhino", "tools"):
            for root, _dirs, names in os.walk(os.path.join(PYTHON_DIR, folder)):
                files += [os.path.join(root, n) for n in names if n.endswith(".py")]
        files.append(os.path.join(PYTHON_DIR, "setup.py"))
        self.assertGreater(len(files), 5)
        for path in files:
            with open(path, encoding="utf-8") as f:
                source = f.read()
            with self.subTest(path=os.path.relpath(path, PYTHON_DIR)):
                ast.parse(source, filename=path, feature_version=(3, 9))


if __name__ == "__main__":
    unittest.main()
