#!/usr/bin/env python3
"""The README's code blocks that are files: every fenced block right after a line
`<!-- file: PATH -->` must equal PATH in the source tree, byte for byte, so that what a reader
copies is what CI builds (tests/install/install_test.sh builds and runs examples/my_node).
Usage: readme_blocks_test.py SOURCE_DIR"""
import pathlib
import re
import sys

src = pathlib.Path(sys.argv[1])
readme = (src / "README.md").read_text()
blocks = re.findall(r"<!-- file: (\S+) -->\n```[a-z]*\n(.*?)```\n", readme, re.S)
if not blocks:
    sys.exit("README.md: no `<!-- file: PATH -->` block found")
bad = 0
for path, body in blocks:
    text = (src / path).read_text()
    if text != body:
        print(f"README.md: the block of {path} differs from the file")
        bad += 1
    else:
        print(f"README.md block == {path}")
sys.exit(1 if bad else 0)
