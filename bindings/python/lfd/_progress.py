"""Adapts a Python progress callback to lfd_progress_fn."""

from . import _native as N
from .info import Progress


class ProgressAdapter:
    """Holds the ctypes callback for the duration of one call. The Python
    callback gets a Progress and returns a true value to cancel (the call
    then fails with LFD_E_CANCELLED), or lfd.PROGRESS_PAUSE to stop training
    at its next resume point (the same error; a checkpoint saved then resumes
    bit for bit); if it raises, the call is cancelled
    and the exception is re-raised by reraise()."""

    def __init__(self, fn):
        self.fn = fn
        self.error = None
        self.c_fn = N.PROGRESS_FN(self._call) if fn is not None else N.PROGRESS_FN()

    def _call(self, p, user):
        try:
            q = p.contents
            text = lambda b: b.decode() if b else ""  # noqa: E731
            named = q.struct_size >= N.ProgressStruct.value_name.offset + 8
            answer = self.fn(Progress(q.done, q.total, q.elapsed_seconds, q.loss, q.value,
                                      text(q.phase), text(q.stage) if named else "",
                                      text(q.loss_name) if named else "",
                                      text(q.value_name) if named else ""))
            # lfd.PROGRESS_PAUSE asks training to stop at its next resume point.
            if type(answer) is int and answer == N.PROGRESS_PAUSE:
                return answer
            return 1 if answer else 0
        except BaseException as e:  # never let an exception cross the C frame
            self.error = e
            return 1

    def reraise(self):
        if self.error is not None:
            error, self.error = self.error, None
            raise error
