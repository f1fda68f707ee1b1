"""Adapts a Python progress callback to lfd_progress_fn."""

from . import _native as N
from .info import Progress


class ProgressAdapter:
    """Holds the ctypes callback for the duration of one call. The Python
    callback gets a Progress and returns a true value to cancel (the call
    then fails with LFD_E_CANCELLED); if it raises, the call is cancelled
    and the exception is re-raised by reraise()."""

    def __init__(self, fn):
        self.fn = fn
        self.error = None
        self.c_fn = N.PROGRESS_FN(self._call) if fn is not None else N.PROGRESS_FN()

    def _call(self, p, user):
        try:
            q = p.contents
            phase = q.phase.decode() if q.phase else ""
            return 1 if self.fn(Progress(q.done, q.total, q.elapsed_seconds, q.loss, q.value,
                                         phase)) else 0
        except BaseException as e:  # never let an exception cross the C frame
            self.error = e
            return 1

    def reraise(self):
        if self.error is not None:
            error, self.error = self.error, None
            raise error
