# SPDX-License-Identifier: GPL-3.0-or-later
"""tests/docs/check-references on small trees: a sound one passes, each kind of broken
reference is reported with its file and line."""
import os
import subprocess
import sys
import tempfile
import unittest

CHECKER = os.path.join(os.path.dirname(os.path.abspath(__file__)), "check-references")
# Spelt in pieces so that this file, itself checked, cites nothing that is missing.
DESIGN_SECTION = "DES" + "IGN §5"
TEAM = "tea" + "m/"
SHARED = "../" + "shared"
MACHINE = "/wo" + "rk/"
JET_NOTE = TEAM + "JET_FIELD_" + "FORMAT.md"
DOCS = "do" + "cs/"
NOTE = "no" + "tes/liggghts-multisphere.md"
EXTRA = DOCS + "extra.md"
SOUND_TREE = {
    "docs/protocol.md": "# The protocol\n\n## Frame files\n\nSee [the library](exchange.md) and\n"
                        "[its waits](exchange.md#waiting-for-files), ![a figure](figures/a.png).\n"
                        "```\n[not a link](nowhere.md)\n```\n"
                        "Written as `[text](path)` in code, and [a site](https://example.org/x.md).\n",
    "docs/exchange.md": "# Library\n\n## Waiting for files\n\nFormats: [here](protocol.md#frame-files).\n",
    "docs/figures/a.png": "not really a picture\n",
    "liggghts-plugin/doc/fix_sorter_camera.md": "Frames: [protocol](../../docs/protocol.md).\n",
    "liggghts-plugin/src/fix.h": "// Doc: doc/fix_sorter_camera.md; formats: docs/protocol.md.\n",
}


def write_tree(root, files):
    for name, text in files.items():
        path = os.path.join(root, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as stream:
            stream.write(text)


def check(files):
    with tempfile.TemporaryDirectory() as root:
        write_tree(root, files)
        run = subprocess.run([sys.executable, CHECKER, "--root", root], capture_output=True, text=True)
    return run.returncode, run.stdout


class CheckReferences(unittest.TestCase):
    def test_a_sound_tree_passes(self):
        status, output = check(SOUND_TREE)
        self.assertEqual(status, 0, output)

    def assert_reported(self, extra, expected):
        status, output = check(dict(SOUND_TREE, **extra))
        self.assertEqual(status, 1, output)
        self.assertIn(expected, output)

    def test_a_citation_of_the_design_document_fails(self):
        self.assert_reported({"tracker/a.cpp": "// x\n// the lock rule (%s)\n" % DESIGN_SECTION},
                             "tracker/a.cpp:2: 'DES" + "IGN' cites the design document")

    def test_paths_outside_the_repository_fail(self):
        self.assert_reported({"tools/a.py": "# format of %s\n" % JET_NOTE}, "tools/a.py:1: 'JET_FIELD_" + "FORMAT'")
        self.assert_reported({"tools/b.py": "# see %s\n" % JET_NOTE}, "tools/b.py:1: '%s' points outside" % TEAM)
        self.assert_reported({"tools/c.py": "# %s/x.md\n" % SHARED}, "tools/c.py:1: '%s' points outside" % SHARED)
        self.assert_reported({"tools/d.py": "# %s\n" % NOTE}, "tools/d.py:1: mentions %s, which does not exist" % NOTE)
        self.assert_reported({DOCS + "runs.md": "    scripts/run-study base --results %sruns/x\n" % MACHINE},
                             DOCS + "runs.md:1: '%s' points at a folder of the development machine" % MACHINE)

    def test_a_broken_markdown_link_fails(self):
        self.assert_reported({EXTRA: "Intro.\n[gone](missing.md)\n"},
                             EXTRA + ":2: link missing.md: " + DOCS + "missing.md does not exist")
        self.assert_reported({EXTRA: "![figure](figures/b.png)\n"}, DOCS + "figures/b.png does not exist")
        self.assert_reported({EXTRA: "[out](../../elsewhere.md)\n"}, "leaves the repository")

    def test_an_anchor_that_names_no_heading_fails(self):
        self.assert_reported({EXTRA: "[x](protocol.md#nozzle-files)\n"},
                             EXTRA + ":1: link protocol.md#nozzle-files: docs/protocol.md has no heading")

    def test_a_mentioned_docs_page_must_exist(self):
        self.assert_reported({"scripts/run": "#!/bin/sh\n# see %sgeometry.md\n" % DOCS},
                             "scripts/run:2: mentions %sgeometry.md, which does not exist" % DOCS)
        self.assert_reported({"liggghts-plugin/src/b.h": "// Doc: doc/" + "fix_sorter_none.md\n"},
                             "mentions doc/" + "fix_sorter_none.md, which does not exist")


if __name__ == "__main__":
    unittest.main()
