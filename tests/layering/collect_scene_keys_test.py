#!/usr/bin/python3
"""cmake/collect_scene_keys.py, the build step that gathers the keys each style declares beside its
code (common/scene_keys.hpp) into the schema: it must take every block whole, parentheses inside
strings and raw strings included, and nothing from comments; and a block that does not close must
fail the build naming its file."""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
COLLECT = os.path.join(HERE, "..", "..", "cmake", "collect_scene_keys.py")

STYLE = r'''// COFLUX_SCENE_KEYS(Key("in.a_comment", Kind::Double, "not a key"))
/* COFLUX_SCENE_KEYS(Key("in.a_block_comment", Kind::Double, "not a key")) */
#include "common/scene_keys.hpp"
const char* text = "COFLUX_SCENE_KEYS(not a block)";
COFLUX_SCENE_KEYS(
    Key("made.up", Kind::String, "a (parenthesised) \"quoted\" text").or_default(R"("x(y")"),
    Key("made.other", Kind::Double, "second").gt(0))
MY_COFLUX_SCENE_KEYS(Key("not.ours", Kind::Double, "another macro"))
'''


def collect(sources, out):
    return subprocess.run([sys.executable, COLLECT, os.path.dirname(out), out] + sources,
                          capture_output=True, text=True)


class Collect(unittest.TestCase):
    def test_every_block_whole_and_nothing_from_comments_or_strings(self):
        with tempfile.TemporaryDirectory() as d:
            src, plain, out = (os.path.join(d, n) for n in ("style.cpp", "plain.cpp", "k.inc"))
            with open(src, "w") as f:
                f.write(STYLE)
            with open(plain, "w") as f:
                f.write("int x = 0;\n")
            r = collect([src, plain], out)
            self.assertEqual(r.returncode, 0, r.stderr)
            text = open(out).read()
            self.assertIn('Key("made.up", Kind::String, "a (parenthesised) \\"quoted\\" text")'
                          '.or_default(R"("x(y")"),', text)
            self.assertIn('Key("made.other", Kind::Double, "second").gt(0),', text)
            self.assertIn("// style.cpp", text)
            for absent in ("in.a_comment", "in.a_block_comment", "not a block", "not.ours",
                           "plain.cpp"):
                self.assertNotIn(absent, text)

    def test_a_block_that_does_not_close_fails_naming_its_file(self):
        with tempfile.TemporaryDirectory() as d:
            src, out = os.path.join(d, "broken.cpp"), os.path.join(d, "k.inc")
            with open(src, "w") as f:
                f.write('COFLUX_SCENE_KEYS(Key("a.b", Kind::Double, "x")\n')
            r = collect([src], out)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("broken.cpp", r.stderr)


if __name__ == "__main__":
    unittest.main()
