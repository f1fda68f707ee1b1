#!/usr/bin/env python3
"""The dynamic symbol table of liblfd.so is exactly the C ABI.

Checks, against a built library:
  1. its SONAME is liblfd.so.<LFD_VERSION_MAJOR of lfd.h>;
  2. the exported (defined, dynamic) symbols equal tests/abi/liblfd.symbols: no export
     missing from the manifest, no manifest symbol missing from the library, nothing that
     is not lfd_* (a std:: template instance, a FlatBuffers or Eigen symbol leaking out),
     and every export carries a version node of the linker script (LFD_*);
  3. the exports equal the functions lfd.h declares with LFD_API (a host that links
     normally needs each of them; the library must not export anything undeclared);
  4. no undefined dynamic symbol lets the library end the process or write to the
     host's stdout/stderr (exit, abort, __assert_fail, printf, puts, stdout, std::cerr...).

Usage: check_exports.py --lib LIB --manifest FILE --header lfd.h [--objects DIR]
                        [--build-type CMAKE_BUILD_TYPE] [--runtime]
  --runtime: LIB is liblfd_runtime.so: its SONAME is liblfd_runtime.so.<major>, it
             exports exactly the manifest (the header's runtime calls), each declared in
             lfd.h, and has no function table (checks 3 and 3b become "a subset of lfd.h").
  --objects: a build directory searched, when a forbidden symbol is found, for the object
             files that reference it (to tell where it comes from).
  --build-type Debug: a Debug build (no NDEBUG): assert()'s __assert_fail, which
             Eigen's eigen_assert brings in there, is reported but not a failure. Release
             builds, the ones that ship, are held to the full rule.
"""
import argparse
import os
import re
import subprocess
import sys

# Undefined symbols that would let library code end the host process or print to its
# terminal. Writers to files (fwrite, write) are fine; writers to stdout/stderr are not.
FORBIDDEN_UNDEFINED = {
    "exit": "ends the host process",
    "_exit": "ends the host process",
    "_Exit": "ends the host process",
    "quick_exit": "ends the host process",
    "abort": "ends the host process",
    "__assert_fail": "assert(): aborts the host process",
    "__assert_perror_fail": "assert_perror(): aborts the host process",
    "__assert": "assert(): aborts the host process",
    "printf": "writes to stdout",
    "vprintf": "writes to stdout",
    "__printf_chk": "writes to stdout",
    "__vprintf_chk": "writes to stdout",
    "puts": "writes to stdout",
    "putchar": "writes to stdout",
    "putchar_unlocked": "writes to stdout",
    "perror": "writes to stderr",
    "psignal": "writes to stderr",
    "psiginfo": "writes to stderr",
    "warn": "writes to stderr",
    "warnx": "writes to stderr",
    "err": "writes to stderr and exits",
    "errx": "writes to stderr and exits",
    "error": "writes to stderr (and may exit)",
    "error_at_line": "writes to stderr (and may exit)",
    "stdout": "the C stdout stream",
    "stderr": "the C stderr stream",
    "_ZSt4cout": "std::cout",
    "_ZSt4cerr": "std::cerr",
    "_ZSt4clog": "std::clog",
    "_ZSt5wcout": "std::wcout",
    "_ZSt5wcerr": "std::wcerr",
    "_ZSt5wclog": "std::wclog",
}


def run(cmd):
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if proc.returncode != 0:
        sys.exit("check_exports: '%s' failed (%d): %s" % (" ".join(cmd), proc.returncode,
                                                         proc.stderr.strip()))
    return proc.stdout


def dynamic_symbols(lib, which):
    """[(name, version or None, type letter)] from nm -D --<which>-only."""
    out = run(["nm", "-D", "--%s-only" % which, lib])
    syms = []
    for line in out.splitlines():
        parts = line.split()
        if not parts:
            continue
        if which == "defined":
            if len(parts) < 3:
                continue
            kind, name = parts[1], parts[2]
        else:
            kind, name = parts[-2], parts[-1]
        version = None
        m = re.match(r"^([^@]+)@@?(.+)$", name)
        if m:
            name, version = m.group(1), m.group(2)
        syms.append((name, version, kind))
    return syms


def experimental_functions(header):
    """The calls of the header's experimental section (exported under LFD_EXPERIMENTAL,
    without a table slot)."""
    text = open(header, encoding="utf-8").read()
    m = re.search(r"#ifdef LFD_EXPERIMENTAL_API(.*?)#endif /\* LFD_EXPERIMENTAL_API \*/", text,
                  flags=re.S)
    if not m:
        return []
    body = re.sub(r"/\*.*?\*/", " ", m.group(1), flags=re.S)
    return sorted(set(re.findall(r"\bLFD_API\b[^;{]*?\b(lfd_\w+)\s*\(", body)))


def header_functions(header):
    text = open(header, encoding="utf-8").read()
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)  # comments may mention calls
    return sorted(set(re.findall(r"\bLFD_API\b[^;{]*?\b(lfd_\w+)\s*\(", text)))


def table_slots(header):
    """Function names the lfd_api slots point at, in order."""
    text = open(header, encoding="utf-8").read()
    m = re.search(r"typedef struct lfd_api \{(.*?)\} lfd_api;", text, flags=re.S)
    if not m:
        sys.exit("check_exports: no lfd_api table in %s" % header)
    body = re.sub(r"/\*.*?\*/", " ", m.group(1), flags=re.S)
    special = {"version": "lfd_version", "abi_version_fn": "lfd_abi_version"}
    return [special.get(n, "lfd_" + n) for n in re.findall(r"\(\*(\w+)\)", body)]


def major_of(header):
    m = re.search(r"#define\s+LFD_VERSION_MAJOR\s+(\d+)", open(header, encoding="utf-8").read())
    if not m:
        sys.exit("check_exports: no LFD_VERSION_MAJOR in %s" % header)
    return int(m.group(1))


def who_references(symbol, objects_dir):
    hits = []
    for dirpath, _, files in os.walk(objects_dir):
        top = os.path.relpath(dirpath, objects_dir).split(os.sep)[0]
        if top == "lfd_cli.dir" or not re.match(r"^lfd(_[a-z]+)?\.dir$", top):
            continue  # only the objects linked into liblfd.so
        for f in files:
            if not f.endswith(".o"):
                continue
            path = os.path.join(dirpath, f)
            raw = subprocess.run(["nm", "--undefined-only", path], stdout=subprocess.PIPE,
                                 stderr=subprocess.DEVNULL, text=True).stdout
            if re.search(r"\sU %s$" % re.escape(symbol), raw, flags=re.M):
                hits.append(os.path.relpath(path, objects_dir))
    return sorted(hits)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--lib", required=True)
    ap.add_argument("--manifest", required=True)
    ap.add_argument("--header", required=True)
    ap.add_argument("--objects", default=None)
    ap.add_argument("--build-type", default="")
    ap.add_argument("--runtime", action="store_true")
    args = ap.parse_args()
    args.debug_build = args.build_type == "Debug"

    problems = []

    # 1. SONAME
    expected_soname = "liblfd%s.so.%d" % ("_runtime" if args.runtime else "",
                                          major_of(args.header))
    dyn = run(["readelf", "-d", args.lib])
    m = re.search(r"\(SONAME\)\s+Library soname: \[([^\]]+)\]", dyn)
    soname = m.group(1) if m else None
    if soname != expected_soname:
        problems.append("SONAME is %s, expected %s (the major version of lfd.h)" %
                        (soname, expected_soname))
    else:
        print("ok: SONAME %s" % soname)

    # 2. exports vs manifest
    manifest_lines = [l.strip() for l in open(args.manifest, encoding="utf-8")
                      if l.strip() and not l.startswith("#")]
    if manifest_lines != sorted(set(manifest_lines)):
        problems.append("%s is not sorted and unique (regenerate it with "
                        "scripts/update_abi_manifest.sh)" % args.manifest)
    manifest = set(manifest_lines)

    defined = dynamic_symbols(args.lib, "defined")
    exports = {}
    for name, version, kind in defined:
        if kind == "A" and (version is None or name == version):
            continue  # a version node of the linker script (e.g. "LFD_1"), not a symbol
        exports[name] = (version, kind)

    leaks = sorted(n for n in exports if not re.match(r"^lfd_[a-z0-9_]+$", n))
    for n in leaks:
        problems.append("exported symbol is not lfd_*: %s (%s); the version script must "
                        "keep it local" % (n, run(["c++filt", n]).strip()))
    unversioned = sorted(n for n, (v, _) in exports.items()
                         if n not in leaks and (v is None or not v.startswith("LFD_")))
    for n in unversioned:
        problems.append("exported symbol %s has no LFD_* version node (version %s)" %
                        (n, exports[n][0]))
    experimental = experimental_functions(args.header)
    for n, (v, _) in sorted(exports.items()):
        if n in leaks or n in unversioned:
            continue
        want = "LFD_EXPERIMENTAL" if n in experimental else "LFD_1"
        if v != want:
            problems.append("exported symbol %s has version node %s; lfd.h %s it, so it "
                            "belongs to %s" % (n, v, "fences" if n in experimental else
                                               "freezes", want))
    not_functions = sorted(n for n, (_, k) in exports.items() if n not in leaks and k not in "TW")
    for n in not_functions:
        problems.append("exported symbol %s is not a function (nm type %s); the ABI exports "
                        "functions only" % (n, exports[n][1]))
    for n in sorted(set(exports) - manifest - set(leaks)):
        problems.append("exported but not in the manifest: %s (if deliberate, run "
                        "scripts/update_abi_manifest.sh and commit tests/abi/)" % n)
    for n in sorted(manifest - set(exports)):
        problems.append("in the manifest but not exported (a removed symbol breaks every "
                        "host linked against it): %s" % n)
    print("ok: %d exported symbols checked against %d in the manifest" %
          (len(exports), len(manifest)) if not problems else
          "checked %d exported symbols against %d in the manifest" % (len(exports), len(manifest)))

    # 3. exports vs header
    declared = set(header_functions(args.header))
    for n in sorted(declared - set(exports)) if not args.runtime else []:
        problems.append("declared LFD_API in lfd.h but not exported: %s" % n)
    for n in sorted(set(exports) - declared - set(leaks)):
        problems.append("exported but not declared in lfd.h: %s" % n)
    print("info: lfd.h declares %d LFD_API functions" % len(declared))

    # 3b. the function table covers every public call (DESIGN: "every public call, in a
    # fixed order"), and each slot names a declared function.
    slots = table_slots(args.header)
    if args.runtime:
        slots = []  # liblfd_runtime has no table; its calls are resolved by name
        declared = set()
    for n in sorted(set(experimental) & set(slots)):
        problems.append("%s is experimental but has a slot in lfd_api" % n)
    for n in sorted(declared - set(slots) - {"lfd_get_api"} - set(experimental)):
        problems.append("%s is declared in lfd.h but has no slot in lfd_api (a dlopen host "
                        "cannot reach it)" % n)
    for n in sorted(set(slots) - declared):
        problems.append("lfd_api slot for %s, which lfd.h does not declare" % n)
    if len(slots) != len(set(slots)):
        problems.append("lfd_api has duplicate slots")
    if not args.runtime:
        print("info: lfd_api has %d slots" % len(slots))

    # 4. forbidden undefined symbols
    undefined = dynamic_symbols(args.lib, "undefined")
    found = sorted({name for name, _, _ in undefined if name in FORBIDDEN_UNDEFINED})
    debug_only = {"__assert_fail", "__assert_perror_fail", "__assert"}
    for n in found:
        where = ""
        if args.objects:
            refs = who_references(n, args.objects)
            if refs:
                where = "; referenced by: " + ", ".join(refs[:12])
                if len(refs) > 12:
                    where += " (+%d more)" % (len(refs) - 12)
        message = "liblfd.so needs '%s' (%s)%s" % (n, FORBIDDEN_UNDEFINED[n], where)
        if args.debug_build and n in debug_only:
            print("note (Debug build, not a failure; release builds must not): " + message)
        else:
            problems.append(message)
    if not [n for n in found if not (args.debug_build and n in debug_only)]:
        print("ok: no undefined exit/abort/assert or stdout/stderr writer among %d undefined "
              "symbols" % len(undefined))

    if problems:
        for p in problems:
            print("FAIL: " + p)
        print("FAIL: %d problem(s) in %s" % (len(problems), args.lib))
        return 1
    print("OK: %s exports exactly the C ABI" % args.lib)
    return 0


if __name__ == "__main__":
    sys.exit(main())
