"""Base class owning one lfd handle."""

import ctypes

from . import _native as N


class ClosesOnExit:
    """`with obj:` calls obj.close() at the end of the block."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


class Handle(ClosesOnExit):
    """Owns an lfd handle: close() (or leaving a `with` block, or garbage
    collection) destroys it exactly once; a closed object raises LFDError
    LFD_E_INVALID_HANDLE when used."""

    _destroy_name = None  # "lfd_xxx_destroy"
    _kind = "handle"

    def __init__(self, ptr):
        self._ptr = ptr

    @property
    def _h(self):
        if self._ptr is None:
            N.fail(N.E_INVALID_HANDLE, "this %s is closed" % self._kind)
        return self._ptr

    @property
    def closed(self):
        return self._ptr is None

    def close(self):
        """Destroys the handle now. Calling it again does nothing."""
        ptr, self._ptr = self._ptr, None
        if ptr is not None:
            N.check(getattr(N.lib, self._destroy_name)(ptr))

    def __del__(self):
        # At interpreter shutdown module globals may already be gone.
        try:
            self.close()
        except Exception:
            pass


def new_handle():
    return ctypes.c_void_p()
