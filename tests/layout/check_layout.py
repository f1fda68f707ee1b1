#!/usr/bin/env python3
"""The layout rules of docs/ARCHITECTURE.md ("Layout rules"), checked on the tree.

  1. Unique file basenames across the code (sdk, adapters, interop, bindings, samples, bench,
     tests).
  2. Include layering: a folder of sdk/ includes only itself and the folders below it;
     the CLI, samples, adapters and interop only the public headers (and their own
     folder; adapters also adapters/common); the FlatBuffers headers only sdk/data.
  3. One namespace rule for shipped code (sdk/, adapters/, interop/).
  4. Include guards named after the path (LFD_<PATH>_H_).

Usage: check_layout.py [ROOT]     exit status 1 and one line per violation on failure
       check_layout.py --self-test  each rule fires on a small tree built to break it
"""
import os
import re
import sys

ROOT = os.path.abspath(next((a for a in sys.argv[1:] if not a.startswith("--")),
                            os.path.join(os.path.dirname(__file__), "..", "..")))
CODE_DIRS = ["sdk", "adapters", "interop", "mpi", "bindings", "samples", "bench", "tests", "include"]
SOURCE_EXT = (".cc", ".h", ".c", ".py", ".inc")
# Frozen copies of released public headers (tests/abi/v1_0/include: the 1.0
# lfd.h, byte for byte), which the ABI tests compile old hosts against.
FROZEN = ("tests/abi/v1_0/",)

# Each sdk/ folder and the folders it may include (itself included). The
# arrows of docs/ARCHITECTURE.md: capi -> learners -> rl, eval -> policy, env
# -> data -> nn -> core.
BELOW = {
    "core": {"core"},
    "nn": {"nn", "core"},
    "data": {"data", "nn", "core"},
    "env": {"env", "core"},
    "policy": {"policy", "data", "nn", "core"},
    "rl": {"rl", "policy", "env", "data", "nn", "core"},
    "eval": {"eval", "policy", "env", "data", "nn", "core"},
    "learners": {"learners", "rl", "eval", "policy", "env", "data", "nn", "core"},
    "capi": {"capi", "learners", "rl", "eval", "policy", "env", "data", "nn", "core"},
}
# Folders that are hosts of the public C API: public headers and their own folder only.
HOSTS = ["sdk/cli", "samples", "bindings"]

# Namespaces shipped code may open (besides anonymous ones): the core
# vocabulary in lfd, the toolkits and boundaries in lfd::<folder>, adapter
# libraries in lfd_<name>, and below any of them only `internal` (details
# without a promise) and `testing` (hooks for tests).
TOP_NAMESPACE = {
    "sdk/core": "lfd", "sdk/data": "lfd", "sdk/env": "lfd", "sdk/eval": "lfd",
    "sdk/policy": "lfd", "sdk/learners": "lfd", "sdk/nn": "lfd::nn", "sdk/rl": "lfd::rl",
    "sdk/capi": "lfd::capi", "sdk/cli": "lfd::cli", "adapters/common": "lfd_adapter",
    "adapters/mujoco": "lfd_mujoco", "adapters/bullet": "lfd_bullet", "interop": "lfd_interop",
    "mpi": "lfd_mpi",
}
NESTED_OK = {"internal", "testing"}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
NAMESPACE = re.compile(r"^\s*namespace\s+([A-Za-z_][\w:]*)\s*\{", re.M)
GUARD = re.compile(r"#ifndef (\w+)\n#define \1")


def files():
    for d in CODE_DIRS:
        for base, dirs, names in os.walk(os.path.join(ROOT, d)):
            dirs[:] = [x for x in dirs if x not in ("__pycache__",) and not x.startswith(".")]
            for n in names:
                rel = os.path.relpath(os.path.join(base, n), ROOT)
                if n.endswith(SOURCE_EXT) and not rel.startswith(FROZEN):
                    yield rel


def area_of(rel):
    """The sdk/ folder whose rules a file follows: its own, or for a unit test
    (tests/unit/<area>/) the area it tests."""
    parts = rel.split("/")
    if parts[0] == "sdk" and len(parts) > 2:
        return parts[1]
    if parts[:2] == ["tests", "unit"] and len(parts) > 3:
        return parts[2]
    return None


def folder_of(rel):
    for prefix in sorted(TOP_NAMESPACE, key=len, reverse=True):
        if rel.startswith(prefix + "/"):
            return prefix
    return None


def check_includes(rel, text, errors):
    area = area_of(rel)
    here = os.path.dirname(rel)
    for inc in INCLUDE.findall(text):
        top = inc.split("/")[0]
        if inc.startswith("lfd/"):
            continue  # the public headers: anyone
        if rel.startswith("tests/") and inc.startswith("unit/"):
            continue  # shared test helpers
        if inc.startswith("schemas/") and area != "data":
            errors.append("%s: includes %s; the FlatBuffers headers are sdk/data's alone"
                          % (rel, inc))
            continue
        if area in BELOW:
            if "/" not in inc:
                continue  # a header of its own folder
            if top in BELOW and top not in BELOW[area]:
                errors.append("%s: sdk/%s includes %s, which is above it (sdk/%s may include: %s)"
                              % (rel, area, inc, area, ", ".join(sorted(BELOW[area]))))
            elif top not in BELOW and top not in ("schemas",):
                errors.append("%s: includes %s, which is no sdk folder" % (rel, inc))
            continue
        if any(rel.startswith(h + "/") for h in HOSTS) or rel.startswith(("adapters/", "interop/", "mpi/")):
            if "/" in inc or not (os.path.exists(os.path.join(ROOT, here, inc)) or
                                  (rel.startswith("adapters/") and os.path.exists(
                                      os.path.join(ROOT, "adapters/common", inc)))):
                errors.append("%s: a host of the C API includes %s (only lfd/*.h and its own "
                              "folder's headers)" % (rel, inc))


def check_namespaces(rel, text, errors):
    folder = folder_of(rel)
    if folder is None:
        return
    top = TOP_NAMESPACE[folder]
    for name in NAMESPACE.findall(text):
        if name.isupper():
            continue  # a macro naming a per-variant namespace (nn's kernels)
        ok = (name == top or name in NESTED_OK or
              (name.startswith(top + "::") and name[len(top) + 2:] in NESTED_OK) or
              (top.startswith("lfd::") and name == "lfd"))
        if not ok:
            errors.append("%s: opens namespace '%s'; code in %s/ lives in '%s' (nested: %s)"
                          % (rel, name, folder, top, ", ".join(sorted(NESTED_OK))))


def check_guard(rel, text, errors):
    if not rel.endswith(".h") or rel.startswith("include/"):
        return
    want = "LFD_" + re.sub(r"[/.]", "_", rel).upper() + "_"
    m = GUARD.search(text)
    if not m:
        errors.append("%s: no include guard (expected %s)" % (rel, want))
    elif m.group(1) != want:
        errors.append("%s: include guard %s, expected %s" % (rel, m.group(1), want))


def self_test():
    """The rules fire on a small tree with one violation of each."""
    import tempfile
    global ROOT
    bad = {
        "sdk/core/a.cc": '#include "learners/learner.h"\nnamespace lfd {\n}\n',
        "sdk/env/b.h": "#ifndef WRONG_H_\n#define WRONG_H_\nnamespace lfd {\n}\n#endif\n",
        "sdk/rl/c.cc": "namespace lfd::rl {\nnamespace helpers {\n}\n}\n",
        "sdk/cli/d.cc": '#include "core/config.h"\n',
        "adapters/mujoco/e.cc": '#include "data/dataset.h"\n',
        "sdk/policy/f.cc": '#include "schemas/policy_generated.h"\n',
        "sdk/nn/dup.cc": "", "sdk/data/dup.cc": "",
    }
    expected = ["which is above it", "include guard WRONG_H_", "opens namespace 'helpers'",
                "a host of the C API includes core/config.h",
                "a host of the C API includes data/dataset.h", "sdk/data's alone",
                "basename dup.cc"]
    with tempfile.TemporaryDirectory() as d:
        for rel, text in bad.items():
            os.makedirs(os.path.dirname(os.path.join(d, rel)), exist_ok=True)
            with open(os.path.join(d, rel), "w") as f:
                f.write(text)
        ROOT = d
        errors = collect()
    missing = [e for e in expected if not any(e in x for x in errors)]
    for m in missing:
        print("self-test: no violation reported for: " + m)
    print("check_layout --self-test: %d rules fired, %d missing" % (len(expected) - len(missing),
                                                                   len(missing)))
    return 1 if missing else 0


def collect():
    errors = []
    seen = {}
    all_files = sorted(files())
    for rel in all_files:
        seen.setdefault(os.path.basename(rel), []).append(rel)
    for name, where in sorted(seen.items()):
        if len(where) > 1 and name not in ("__init__.py",):
            errors.append("basename %s is used %d times: %s" % (name, len(where), ", ".join(where)))
    for rel in all_files:
        if rel.endswith(".py"):
            continue
        with open(os.path.join(ROOT, rel), encoding="utf-8", errors="replace") as f:
            text = f.read()
        check_includes(rel, text, errors)
        check_namespaces(rel, text, errors)
        check_guard(rel, text, errors)
    return errors


def main():
    if "--self-test" in sys.argv:
        return self_test()
    errors = collect()
    for e in errors:
        print(e)
    print("check_layout: %d problems" % len(errors))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
