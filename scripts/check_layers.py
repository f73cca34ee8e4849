#!/usr/bin/env python3
"""Checks the layer order over the #include lines of src/: a file in src/<layer>/ may include
only headers of its own layer and of the layers before it in LAYERS (README, "Architecture").
The build enforces which libraries a layer links (each has its own include root); this check
keeps the order itself, so that no layer starts to lean on one above it.

    scripts/check_layers.py [--root SRC_DIR]

Prints one line per violation (file:line: what) and exits 1 when there is one, else 0.
"""
import argparse
import pathlib
import re
import sys

LAYERS = ["core", "sim", "analysis", "toml", "scene", "io", "text", "render", "plot", "figure",
          "animation", "compare", "golden", "session", "server", "app"]
# Headers generated into the build tree (phasespace_embed); whoever links them may use them.
NEUTRAL = {"embedded"}
INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"/]+)/[^"]*"')


def violations(root: pathlib.Path):
    rank = {name: i for i, name in enumerate(LAYERS)}
    for path in sorted(root.rglob("*")):
        if path.suffix not in (".h", ".cpp") or not path.is_file():
            continue
        layer = path.relative_to(root).parts[0]
        if layer not in rank:
            yield f"{path}:1: folder '{layer}' is not a layer (add it to LAYERS in order)"
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m or m.group(1) in NEUTRAL:
                continue
            target = m.group(1)
            if target not in rank:
                yield f"{path}:{number}: includes '{target}/', which is not a layer"
            elif rank[target] > rank[layer]:
                yield (f"{path}:{number}: {layer} includes {target}/, a layer above it "
                       f"(order: {' < '.join(LAYERS)})")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=str(pathlib.Path(__file__).resolve().parent.parent / "src"))
    args = parser.parse_args()
    found = list(violations(pathlib.Path(args.root)))
    for v in found:
        print(v)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
