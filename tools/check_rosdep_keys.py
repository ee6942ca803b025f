#!/usr/bin/python3
"""Fails when a package.xml names a dependency that is neither a package of this repository nor a
key of tools/rosdep_keys.txt (keys checked against ros/rosdistro's rosdep database and
noetic/distribution.yaml; see the head of that file).

Usage: check_rosdep_keys.py [REPO_ROOT [KEYS_FILE]]   (defaults: the parent of tools/, and
tools/rosdep_keys.txt under it). Exit status 0 when every key is known, 1 otherwise, 2 on a file
that cannot be read or parsed. Standard library only (Debian's /usr/bin/python3).
"""

import os
import re
import sys
import xml.etree.ElementTree as ET

DEPENDENCY_TAGS = (
    "depend",
    "build_depend",
    "build_export_depend",
    "buildtool_depend",
    "buildtool_export_depend",
    "exec_depend",
    "run_depend",
    "test_depend",
    "doc_depend",
)
# Every key of the list says where in ros/rosdistro it was found.
SOURCES = ("rosdep/base.yaml", "rosdep/python.yaml", "noetic/distribution.yaml")
# Output trees at the top of the source space (they may hold installed copies of package.xml).
OUTPUT_PREFIXES = ("build", "devel", "install", "results")


class InputError(Exception):
    pass


def read_keys(path):
    """Returns {key: line number}; raises InputError on a malformed or duplicate line."""
    keys = {}
    errors = []
    try:
        with open(path, encoding="utf-8") as f:
            lines = f.readlines()
    except OSError as e:
        raise InputError("cannot read %s: %s" % (path, e.strerror))
    for number, raw in enumerate(lines, 1):
        text, _, comment = raw.partition("#")
        text = text.strip()
        if not text:
            continue
        where = "%s:%d" % (path, number)
        if len(text.split()) != 1:
            errors.append("%s: one key per line, got '%s'" % (where, text))
            continue
        if not comment.strip().startswith(SOURCES):
            errors.append(
                "%s: key '%s' needs a comment naming where it was found (%s)"
                % (where, text, ", ".join(SOURCES))
            )
        if text in keys:
            errors.append("%s: key '%s' repeats line %d" % (where, text, keys[text]))
        keys.setdefault(text, number)
    if errors:
        raise InputError("\n".join(errors))
    return keys


def find_package_xmls(root):
    found = []
    for directory, subdirs, files in os.walk(root):
        if "CATKIN_IGNORE" in files and directory != root:
            subdirs[:] = []
            continue
        if "package.xml" in files:
            found.append(os.path.join(directory, "package.xml"))
            subdirs[:] = []  # catkin packages do not nest
            continue
        subdirs[:] = sorted(
            d
            for d in subdirs
            if not d.startswith(".")
            and not (directory == root and d.startswith(OUTPUT_PREFIXES))
        )
    return sorted(found)


def line_of(text, tag, key):
    pattern = re.compile(r"<%s\b[^>]*>\s*%s\s*</%s>" % (tag, re.escape(key), tag))
    for number, line in enumerate(text.splitlines(), 1):
        if pattern.search(line):
            return number
    return 0


def read_package(path):
    """Returns (name, [(tag, key, line)])."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
        package = ET.fromstring(text)
    except OSError as e:
        raise InputError("cannot read %s: %s" % (path, e.strerror))
    except ET.ParseError as e:
        raise InputError("%s: not valid XML: %s" % (path, e))
    name = (package.findtext("name") or "").strip()
    if package.tag != "package" or not name:
        raise InputError("%s: no <package> with a <name>" % path)
    dependencies = []
    for element in package:
        if element.tag not in DEPENDENCY_TAGS:
            continue
        key = (element.text or "").strip()
        dependencies.append((element.tag, key, line_of(text, element.tag, key)))
    return name, dependencies


def main(argv):
    tools = os.path.dirname(os.path.abspath(__file__))
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(tools, ".."))
    keys_file = argv[2] if len(argv) > 2 else os.path.join(root, "tools", "rosdep_keys.txt")
    try:
        keys = read_keys(keys_file)
        xmls = find_package_xmls(root)
        if not xmls:
            raise InputError("no package.xml under %s" % root)
        packages = {path: read_package(path) for path in xmls}
    except InputError as e:
        print("rosdep_keys: %s" % e)
        return 2
    own = {name for name, _ in packages.values()}
    entries = 0
    used = set()
    unknown = []
    for path in xmls:
        for tag, key, line in packages[path][1]:
            entries += 1
            used.add(key)
            if key not in own and key not in keys:
                unknown.append((os.path.relpath(path, root), line, tag, key))
    for path, line, tag, key in unknown:
        print(
            "rosdep_keys: %s:%d: <%s>%s</%s> is neither a package of this repository nor a key "
            "of %s (check it in ros/rosdistro rosdep/*.yaml or noetic/distribution.yaml, then "
            "add it there)" % (path, line, tag, key, tag, os.path.relpath(keys_file, root))
        )
    external = sorted(used - own)
    summary = "%d package.xml files, %d dependency entries, %d distinct keys (%d of this " \
        "repository's %d packages, %d external)" % (
            len(xmls), entries, len(used), len(used & own), len(own), len(external))
    if unknown:
        print("rosdep_keys: FAILED: %d unknown key(s); checked %s against %d known keys"
              % (len({k for _, _, _, k in unknown}), summary, len(keys)))
        return 1
    unused = sorted(set(keys) - used)
    if unused:
        print("rosdep_keys: note: listed but used by no package.xml: %s" % ", ".join(unused))
    print("rosdep_keys: ok: checked %s against %d known keys" % (summary, len(keys)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
