#!/usr/bin/env python3
"""abidiff between the committed ABI baseline (tests/abi/liblfd.abi) and a fresh liblfd.so.

abidiff's exit status is a bit set: 1 = tool error, 2 = usage error, 4 = the ABI changed,
8 = an incompatible change (abidiff sets this one only for removed or re-versioned symbols).
Hence the verdict:
  - fail on bits 1, 2 or 8;
  - fail when a function or variable was removed, or when an existing function changed in
    a way abidiff does not filter as harmless (a public struct grew, shrank, or moved a
    member: bit 4 only, but it breaks hosts compiled against the old layout);
  - pass, with the report printed, when the change is additions only (new functions).
A deliberate change is recorded with scripts/update_abi_manifest.sh.

A changed function passes when every change abidiff reports inside it is a
struct growing by members appended at its end (the version-checked structs of
lfd.h: lfd_api's new slots, options structs read up to their struct_size):
"type size changed from A to B" with only "data member insertion(s)" at
offsets >= A. Any deletion, retyped member or moved offset fails.

Functions under the symbol version LFD_EXPERIMENTAL (lfd.h's experimental
section) are suppressed: they may change or go away in any minor version.

Usage: check_abidiff.py --baseline liblfd.abi [--baseline older.abi ...] --lib liblfd.so
       [--abidiff PATH]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile


def only_appended_members(report):
    """True when every struct change in an abidiff report is members appended at the end."""
    grew = False
    old_size = None
    for line in report.splitlines():
        t = line.strip()
        m = re.match(r"type size changed from (\d+) to (\d+) \(in bits\)", t)
        if m:
            old_size = int(m.group(1))
            grew = True
            continue
        if re.match(r"\d+ data member (insertions?|changes?)( \(\d+ filtered\))?:", t) or \
                t.startswith("in ") or \
                t.startswith("[C]") or t.startswith("return type changed") or \
                t.startswith("underlying type") or t.startswith("parameter ") or \
                t.startswith("type of ") or t.startswith("type size hasn't changed") or \
                "has some indirect sub-type changes" in t or t.endswith("changed:") or \
                t.startswith("Functions changes summary") or \
                t.startswith("Variables changes summary") or t == "" or \
                t.startswith("$ ") or t.startswith("abidiff exit status") or \
                t.startswith("1 function with some indirect") or \
                re.match(r"\d+ functions? with some indirect", t) or \
                t.startswith("Function symbols changes summary") or \
                t.startswith("Variable symbols changes summary") or \
                re.match(r"\d+ Added functions?:", t) or re.match(r"\[A\]", t):
            continue
        m = re.match(r"'.*', at offset (\d+) \(in bits\)", t)
        if m and old_size is not None:
            if int(m.group(1)) < old_size:
                return False  # inserted inside the old layout
            continue
        if m:
            return False
        return False  # anything else: deletion, retype, moved offset...
    return grew


def check_one(args, baseline):
    # No --headers-dir2: the baseline is written without source locations (so that it does
    # not churn with every comment in lfd.h), and abidiff would then treat its types as
    # private and filter their changes out. Exported functions only take public types.
    # The calls of lfd.h's experimental section (symbol version LFD_EXPERIMENTAL) are not
    # frozen: abidiff leaves their removal or change out of its verdict.
    with tempfile.NamedTemporaryFile("w", suffix=".abignore", delete=False) as sup:
        sup.write("[suppress_function]\n  symbol_version = LFD_EXPERIMENTAL\n")
    cmd = [args.abidiff, "--no-show-locs", "--fail-no-debug-info", "--exported-interfaces-only",
           "--suppressions", sup.name, baseline, args.lib]
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    finally:
        os.unlink(sup.name)
    rc = proc.returncode
    out = proc.stdout
    print("$ " + " ".join(cmd))
    print(out.rstrip() or "(no output)")
    print("abidiff exit status %d: %s" % (rc, ", ".join(
        name for bit, name in ((1, "error"), (2, "usage error"), (4, "ABI change"),
                               (8, "incompatible change")) if rc & bit) or "no change"))

    failures = []
    if rc & 1:
        failures.append("abidiff failed (does the library carry DWARF? the lfd target is "
                        "built with -g for this test)")
    if rc & 2:
        failures.append("abidiff usage error")
    if rc & 8:
        failures.append("abidiff reports an incompatible change")
    fn = re.search(r"Functions changes summary: (\d+) Removed(?: \(\d+ filtered out\))?, "
                   r"(\d+) Changed(?: \(\d+ filtered out\))?, (\d+) Added", out)
    var = re.search(r"Variables changes summary: (\d+) Removed(?: \(\d+ filtered out\))?, "
                    r"(\d+) Changed(?: \(\d+ filtered out\))?, (\d+) Added", out)
    if rc & 4 and not fn:
        failures.append("cannot read abidiff's summary")
    if fn:
        removed, changed, added = (int(x) for x in fn.groups())
        if removed:
            failures.append("%d function(s) removed" % removed)
        if changed and not only_appended_members(out):
            failures.append("%d existing function(s) changed (their types' layout differs "
                            "from the baseline beyond members appended to versioned structs)"
                            % changed)
        elif changed:
            print("note: %d function(s) reach structs that grew by appended members only "
                  "(versioned by struct_size): compatible" % changed)
        if added and not failures:
            print("note: %d function(s) added: a compatible addition. Record it with "
                  "scripts/update_abi_manifest.sh." % added)
    if var:
        removed, changed, added = (int(x) for x in var.groups())
        if removed or changed:
            failures.append("%d variable(s) removed, %d changed" % (removed, changed))
        if added:
            failures.append("%d variable(s) added: the ABI exports functions only" % added)

    if failures:
        for f in failures:
            print("FAIL: " + f)
        print("FAIL: incompatible with %s. If the change is deliberate (a new major version, "
              "or appended table slots/struct members), run scripts/update_abi_manifest.sh "
              "and commit tests/abi/." % baseline)
        return 1
    print("OK: no incompatible change against %s" % baseline)
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", required=True, action="append")
    ap.add_argument("--lib", required=True)
    ap.add_argument("--abidiff", default="abidiff")
    args = ap.parse_args()
    rc = 0
    for b in args.baseline:
        rc |= check_one(args, b)
    return rc


if __name__ == "__main__":
    sys.exit(main())
