"""Shared set-up of the Python tests: finds the package and the binaries.

Environment (set by tests/python/CMakeLists.txt under ctest):
  LFD_LIBRARY  path of liblfd.so.1 (else the binding's own search)
  LFD_CLI      path of the lfd executable (else the newest build/*/bin/lfd)
"""

import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "bindings", "python"))

import lfd  # noqa: E402

def _find_cli():
    if os.environ.get("LFD_CLI"):
        return os.environ["LFD_CLI"]
    import glob
    built = glob.glob(os.path.join(REPO, "build", "*", "bin", "lfd"))
    built.sort(key=os.path.getmtime, reverse=True)
    return built[0] if built else None


CLI = _find_cli()
