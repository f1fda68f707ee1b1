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

Usage: check_abidiff.py --baseline liblfd.abi --lib liblfd.so [--abidiff PATH]
"""
import argparse
import re
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", required=True)
    ap.add_argument("--lib", required=True)
    ap.add_argument("--abidiff", default="abidiff")
    args = ap.parse_args()

    # No --headers-dir2: the baseline is written without source locations (so that it does
    # not churn with every comment in lfd.h), and abidiff would then treat its types as
    # private and filter their changes out. Exported functions only take public types.
    cmd = [args.abidiff, "--no-show-locs", "--fail-no-debug-info", "--exported-interfaces-only",
           args.baseline, args.lib]
    proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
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
        if changed:
            failures.append("%d existing function(s) changed (their types' layout differs "
                            "from the baseline)" % changed)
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
              "and commit tests/abi/." % args.baseline)
        return 1
    print("OK: no incompatible change against %s" % args.baseline)
    return 0


if __name__ == "__main__":
    sys.exit(main())
