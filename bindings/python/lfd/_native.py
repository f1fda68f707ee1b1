"""Loading liblfd and describing its C ABI to ctypes.

Everything here mirrors include/lfd/lfd.h; nothing else in the package
touches ctypes prototypes. The library is found, in order, at:

1. the path in the LFD_LIBRARY environment variable;
2. next to the package (liblfd.so.1 or liblfd.so inside or beside lfd/);
3. the newest build tree of a source checkout (<root>/build/*/lib/);
4. the system loader ("liblfd.so.1").
"""

import ctypes
import glob
import os

from ._errors import LFDError

from ._constants import *  # noqa: F401,F403  (generated from lfd.h)
from ._ctypes_types import *  # noqa: F401,F403
from ._prototypes import PROTOTYPES  # generated from lfd.h

# The header version this binding was written against (lfd.h's, generated).
BINDING_VERSION_MAJOR = VERSION_MAJOR
BINDING_VERSION_MINOR = VERSION_MINOR
BINDING_VERSION_NUMBER = BINDING_VERSION_MAJOR * 1000000 + BINDING_VERSION_MINOR * 1000


def _candidates():
    env_path = os.environ.get("LFD_LIBRARY")
    if env_path:
        yield env_path
        return
    here = os.path.dirname(os.path.abspath(__file__))
    for directory in (here, os.path.dirname(here)):
        for name in ("liblfd.so.1", "liblfd.so"):
            path = os.path.join(directory, name)
            if os.path.exists(path):
                yield path
    # A source checkout: bindings/python/lfd -> the root holds build/<dir>/lib.
    root = os.path.dirname(os.path.dirname(os.path.dirname(here)))
    built = glob.glob(os.path.join(root, "build", "*", "lib", "liblfd.so.1"))
    built.sort(key=os.path.getmtime, reverse=True)
    yield from built
    yield "liblfd.so.1"


class _Library:
    """liblfd with prototypes applied on first use of each function, so that
    a library missing a call fails only when that call is made."""

    def __init__(self, cdll, path):
        self._cdll = cdll
        self.path = path

    def __getattr__(self, name):
        if name not in PROTOTYPES:
            raise AttributeError(name)
        try:
            fn = getattr(self._cdll, name)
        except AttributeError:
            raise LFDError(E_UNSUPPORTED, "LFD_E_UNSUPPORTED",
                           "%s does not export %s (library too old?)" % (self.path, name))
        fn.restype, fn.argtypes = PROTOTYPES[name]
        setattr(self, name, fn)
        return fn


def _load():
    errors = []
    for path in _candidates():
        try:
            cdll = ctypes.CDLL(path)
        except OSError as e:
            errors.append("%s: %s" % (path, e))
            continue
        lib = _Library(cdll, path)
        version = lib.lfd_version()
        if version // 1000000 != BINDING_VERSION_MAJOR or version < BINDING_VERSION_NUMBER:
            raise ImportError(
                "lfd: %s is version %d.%d.%d; this binding needs %d.x (at least %d.%d.0)" %
                (path, version // 1000000, version // 1000 % 1000, version % 1000,
                 BINDING_VERSION_MAJOR, BINDING_VERSION_MAJOR, BINDING_VERSION_MINOR))
        return lib
    raise ImportError("lfd: cannot load liblfd (set LFD_LIBRARY to its path): " +
                      "; ".join(errors))


lib = _load()


def status_name(status):
    """Stable upper-case name of a status code ("LFD_E_FORMAT")."""
    return lib.lfd_status_name(status).decode()


def last_error():
    return lib.lfd_last_error().decode("utf-8", "replace")


def check(status):
    """Raises LFDError for a non-zero status, with the thread's last error."""
    if status != OK:
        raise LFDError(status, status_name(status), last_error())


def fail(status, message):
    """Raises an LFDError found by the binding itself (before calling lfd)."""
    raise LFDError(status, status_name(status), message)


def encode(text, what):
    if isinstance(text, bytes):
        return text
    if not isinstance(text, str):
        fail(E_INVALID_ARGUMENT, "%s must be a str, got %s" % (what, type(text).__name__))
    return text.encode("utf-8")


def get_string(getter, *args, absent_ok=False):
    """A string through a getter with lfd 1.2's buffer protocol,
    getter(*args, buf, capacity, length_out): asks for the length first, then
    reads. With absent_ok, None when the getter answers LFD_E_NOT_FOUND (a key
    not set)."""
    size = ctypes.c_size_t(0)
    for _ in range(3):
        status = getter(*args, None, 0, ctypes.byref(size))
        if status == E_NOT_FOUND and absent_ok:
            return None
        check(status)
        capacity = size.value + 1
        buf = ctypes.create_string_buffer(capacity)
        status = getter(*args, buf, capacity, ctypes.byref(size))
        if status == OK:
            return buf.raw[:size.value].decode("utf-8", "replace")
        if status != E_BUFFER_TOO_SMALL:  # the value grew in between: ask again
            check(status)
    fail(E_INTERNAL, "a value kept changing size while being read")


def get_bytes(getter, *args):
    """Bytes through a getter with lfd 1.2's buffer protocol (no NUL)."""
    size = ctypes.c_size_t(0)
    check(getter(*args, None, 0, ctypes.byref(size)))
    buf = ctypes.create_string_buffer(max(size.value, 1))
    check(getter(*args, buf, size.value, ctypes.byref(size)))
    return buf.raw[:size.value]


def list_items(read):
    """Every item of a list in lfd 1.2's list protocol: read(index) returns
    (status, item); the list ends at LFD_LIST_END."""
    items = []
    while True:
        status, item = read(len(items))
        if status == LIST_END:
            return items
        check(status)
        items.append(item)


def list_strings(getter, *args):
    """Every string of a getter(*args, index, buf, capacity, length_out) in
    lfd 1.2's list protocol (keys, env specs, algorithm names)."""
    def read(index):
        size = ctypes.c_size_t(0)
        status = getter(*args, index, None, 0, ctypes.byref(size))
        if status != OK:
            return status, None
        return OK, get_string(lambda *a: getter(*args, index, *a))
    return list_items(read)


def list_fields(getter, handle):
    """Named observation fields through lfd_env_field_at /
    lfd_dataset_field_at, as (name, offset, size) tuples."""
    def read(index):
        length, offset, size = ctypes.c_size_t(), ctypes.c_uint32(), ctypes.c_uint32()
        status = getter(handle, index, None, 0, ctypes.byref(length), ctypes.byref(offset),
                        ctypes.byref(size))
        if status != OK:
            return status, None
        name = ctypes.create_string_buffer(length.value + 1)
        check(getter(handle, index, name, length.value + 1, None, None, None))
        return OK, (name.value.decode(), offset.value, size.value)
    return list_items(read)


def list_structs(getter, handle, struct_type):
    """Every output struct of a getter(handle, index, out) in lfd 1.2's list
    protocol (quality levels, episodes)."""
    def read(index):
        out = struct_type()
        return getter(handle, index, ctypes.byref(out)), out
    return list_items(read)
