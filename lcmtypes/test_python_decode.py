#!/usr/bin/env python3
"""Decode a log of wham samples with the `lcm` Python package.

usage: test_python_decode.py TEST_MESSAGES_BINARY PYTHON_TYPES_DIR LOG_PATH LCM_SOURCE_DIR

Runs `TEST_MESSAGES_BINARY --write-samples LOG_PATH` (one typical sample of
every wham type, written by the C encoder), reads the log with lcm.EventLog,
decodes every event with the types lcm-gen wrote for Python and checks each
field against the fill rule of tests/test_messages.c, implemented here again
from the types' own field lists, read here from the .lcm files themselves. Exit 0 when all match, 1 when one does not,
77 (a skip for ctest) when the `lcm` package is not installed.
"""
import glob
import os
import re
import subprocess
import sys

try:
    import lcm
except ImportError:
    print("test_python_decode: the lcm Python package is not installed (pip install lcm); skipped")
    sys.exit(77)

# array length of the typical sample, by the name of its count field
TYPICAL_COUNT = {"num_contacts": 3, "num_subgoals": 3, "path_length": 4, "num_samples": 5}


PRIMITIVE = {"int8_t", "int16_t", "int32_t", "int64_t", "double", "float", "boolean", "string", "byte"}


def read_fields(src_dir):
    """Field lists of every struct in the .lcm files: name -> [(field, type, dims)]."""
    fields = {}
    for path in sorted(glob.glob(os.path.join(src_dir, "*.lcm"))):
        text = re.sub(r"//[^\n]*|/\*.*?\*/", "", open(path).read(), flags=re.S)
        for m in re.finditer(r"struct\s+(\w+)\s*\{(.*?)\}", text, flags=re.S):
            body = []
            for decl in m.group(2).split(";"):
                decl = decl.strip()
                if not decl or decl.startswith("const"):
                    continue
                d = re.match(r"([\w.]+)\s+(\w+)\s*((?:\[\s*\w+\s*\])*)$", decl)
                if not d:
                    raise SystemExit("test_python_decode: cannot read '%s' in %s" % (decl, path))
                typ = d.group(1)
                if typ not in PRIMITIVE and "." not in typ:
                    typ = "wham." + typ
                dims = [int(x) if x.isdigit() else x for x in re.findall(r"\[\s*(\w+)\s*\]", d.group(3))]
                body.append((d.group(2), typ, dims or None))
            fields[m.group(1)] = body
    return fields


FIELDS = {}


class Checker:
    def __init__(self):
        self.c = 1
        self.errors = []

    def scalar(self, where, typename, value):
        c = self.c
        self.c += 1
        expect = {
            "int8_t": c % 100,
            "int16_t": c % 30000,
            "int32_t": c,
            "int64_t": c * 4294967311,
            "double": c + 0.25,
            "boolean": bool(c % 2),
            "string": "s%d" % c,
        }[typename]
        if value != expect or type(value) is not type(expect):
            self.errors.append("%s: %r, expected %r" % (where, value, expect))

    def struct(self, where, obj):
        layout = FIELDS[type(obj).__name__]
        if [f[0] for f in layout] != list(obj.__slots__):
            self.errors.append("%s: Python fields %s differ from the .lcm file" % (where, obj.__slots__))
            return
        counts = {d[0] for _, _, d in layout if d and isinstance(d[0], str)}
        for name, typename, dims in layout:
            value = getattr(obj, name)
            here = "%s.%s" % (where, name)
            if name in counts:
                self.c += 1
                if value != TYPICAL_COUNT[name]:
                    self.errors.append("%s: count %r, expected %r" % (here, value, TYPICAL_COUNT[name]))
                continue
            items = [value] if dims is None else list(value)
            if dims is not None:
                n = dims[0] if isinstance(dims[0], int) else getattr(obj, dims[0])
                if len(items) != n:
                    self.errors.append("%s: %d elements, expected %d" % (here, len(items), n))
            for i, item in enumerate(items):
                at = here if dims is None else "%s[%d]" % (here, i)
                if typename.startswith("wham."):
                    self.struct(at, item)
                else:
                    self.scalar(at, typename, item)


def main():
    if len(sys.argv) != 5:
        print(__doc__)
        return 2
    binary, types_dir, log_path, src_dir = sys.argv[1:]
    FIELDS.update(read_fields(src_dir))
    subprocess.run([binary, "--write-samples", log_path], check=True)
    sys.path.insert(0, types_dir)
    import wham

    seen = []
    errors = []
    for event in lcm.EventLog(log_path, "r"):
        name = event.channel[len("SAMPLE_"):]
        cls = getattr(wham, name)
        msg = cls.decode(event.data)  # raises on a wrong fingerprint
        if msg.encode() != event.data:
            errors.append("%s: Python re-encodes to other bytes" % name)
        chk = Checker()
        chk.struct(name, msg)
        errors += chk.errors
        seen.append(name)
    expected = ["config_t", "contact_t", "subgoal_t", "plan_t", "trajectory_t",
                "command_t", "state_t", "status_t", "scene_t"]
    if seen != expected:
        errors.append("log holds %s, expected %s" % (seen, expected))
    for e in errors:
        print("test_python_decode:", e)
    print("test_python_decode: %d types decoded, %d mismatches" % (len(seen), len(errors)))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
