"""The README's layout is the code's: every folder it lists includes only headers of its own
layer or of layers listed above it, and every source folder of the tree is in the list.
    python3 tests/unit/layers.py SOURCE_DIR
Prints each include that points down the list (file, line, header) and exits 1 if any."""
import os
import re
import sys

root = sys.argv[1]
readme = open(os.path.join(root, "README.md")).read()
block = readme.split("Layout, each layer using only those above it", 1)[1].split("```")[1]

# "services/process, files        child processes ..." -> services/process, services/files
layers = []
for line in block.splitlines():
    if not line.strip() or line[0] == " ":
        continue
    folders = re.split(r"\s{2,}", line.strip())[0]
    parent, names = "", []
    for raw in (i.strip() for i in folders.split(",")):
        item = raw.rstrip("/")
        if "/" in item:  # services/process
            parent = item.rsplit("/", 1)[0] + "/"
            names.append(item)
        elif raw.endswith("/"):  # orchestrator/: a top folder
            parent = ""
            names.append(item)
        else:  # files, after services/process: services/files
            names.append(parent + item)
    layers.append(names)
if len(layers) < 5:
    sys.exit(f"layers.py: found only {len(layers)} layers in README.md's layout block")


def layer_of(path):
    best, length = None, -1
    for i, names in enumerate(layers):
        for n in names:
            if (path == n or path.startswith(n + "/")) and len(n) > length:
                best, length = i, len(n)
    return best


def resolve(header, source):
    for base in ("services", "", os.path.dirname(source)):
        p = os.path.normpath(os.path.join(base, header))
        if os.path.isfile(os.path.join(root, p)):
            return p
    return None


os.chdir(root)
problems = []
unlisted = set()
for top in ("services", "adapters", "orchestrator"):
    for d, _, files in os.walk(top):
        for f in files:
            if not f.endswith((".h", ".cc", ".cu", ".cuh")):
                continue
            source = os.path.join(d, f)
            mine = layer_of(source)
            if mine is None:
                unlisted.add(d)
                continue
            for n, line in enumerate(open(source, errors="replace"), 1):
                m = re.match(r'\s*#include "([^"]+)"', line)
                header = m and resolve(m.group(1), source)
                theirs = header and layer_of(header)
                if theirs is not None and theirs > mine:
                    problems.append(f"{source}:{n}: includes {header} (layer {theirs + 1}: "
                                    f"{', '.join(layers[theirs])}) from layer {mine + 1} ({', '.join(layers[mine])})")
for p in problems:
    print(p)
for d in sorted(unlisted):
    print(f"{d}: holds sources but is not in README.md's layout")
print(f"{len(layers)} layers, {len(problems)} include(s) against the order, {len(unlisted)} folder(s) unlisted")
sys.exit(1 if problems or unlisted else 0)
