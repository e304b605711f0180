#!/usr/bin/env python3
"""Every relative link and image of README.md, CHANGELOG.md and docs/*.md resolves to a file of the
repository (anchors are not checked). Usage: check_links.py [REPO_ROOT]; exit 1 listing the broken ones."""
import glob
import os
import re
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")


def broken(root):
    out = []
    files = [os.path.join(root, "README.md"), os.path.join(root, "CHANGELOG.md")] + sorted(glob.glob(os.path.join(root, "docs", "*.md")))
    for md in files:
        if not os.path.exists(md):
            continue
        text = open(md, encoding="utf-8").read()
        text = re.sub(r"```.*?```", "", text, flags=re.S)  # links inside code blocks are examples
        for target in LINK.findall(text):
            if re.match(r"^[a-z]+://", target) or target.startswith("#") or target.startswith("mailto:"):
                continue
            path = target.split("#", 1)[0]
            full = os.path.normpath(os.path.join(os.path.dirname(md), path))
            if not os.path.exists(full):
                out.append(f"{os.path.relpath(md, root)}: ({target}) does not resolve")
    return out


if __name__ == "__main__":
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    b = broken(root)
    print("\n".join(b) if b else "every link resolves")
    sys.exit(1 if b else 0)
