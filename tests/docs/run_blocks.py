#!/usr/bin/env python3
"""Runs every command block of README.md and docs/*.md marked `<!-- runnable -->` (the line before
the block): ```sh/``` blocks with bash -e, ```python blocks with the package's Python, each in a
fresh folder where build/ and cases/ point to the repository's. Fails on the first block that
exits non-zero. Usage: run_blocks.py REPO_ROOT BUILD_DIR PYTHON"""
import glob
import os
import re
import subprocess
import sys
import tempfile

BLOCK = re.compile(r"<!-- runnable -->\s*\n```(\w*)\n(.*?)```", re.S)


def main():
    root, build, python = (os.path.abspath(a) for a in sys.argv[1:4])
    files = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    ran = 0
    for md in files:
        for lang, code in BLOCK.findall(open(md, encoding="utf-8").read()):
            with tempfile.TemporaryDirectory(prefix="wflab_blocks_") as d:
                os.symlink(build, os.path.join(d, "build"))
                os.symlink(os.path.join(root, "cases"), os.path.join(d, "cases"))
                env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"), MPLBACKEND="Agg")
                cmd = [python, "-c", code] if lang == "python" else ["bash", "-e", "-c", code]
                p = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True, timeout=600)
                ran += 1
                if p.returncode != 0:
                    print(f"{os.path.relpath(md, root)}: a runnable block failed (exit {p.returncode}):\n{code}\n{p.stdout}\n{p.stderr}")
                    return 1
    print(f"{ran} runnable blocks ran")
    return 0 if ran else 1


if __name__ == "__main__":
    sys.exit(main())
