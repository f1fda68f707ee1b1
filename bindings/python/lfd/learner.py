"""lfd.Learner: a training algorithm and its state."""

import ctypes
import os

from . import _native as N
from ._handle import Handle, new_handle
from ._progress import ProgressAdapter
from .config import _ConfigArg
from .env import check_with_callbacks
from .info import TrainReport, _from_struct
from .policy import Policy


def learners():
    """Names of the algorithms this library registers, e.g. ["bc"]."""
    return N.list_strings(N.lib.lfd_learner_algorithm_at)


class Learner(Handle):
    """Learner(algorithm="bc", config=None). config may be a Config, dict or
    "k=v;k2=v2" string; keys are in docs/learners/<algorithm>.md."""

    _destroy_name = "lfd_learner_destroy"
    _kind = "learner"

    def __init__(self, algorithm="bc", config=None, _ptr=None):
        if _ptr is None:
            _ptr = new_handle()
            with _ConfigArg(config) as cfg:
                N.check(N.lib.lfd_learner_create(N.encode(algorithm, "algorithm"), cfg,
                                                 ctypes.byref(_ptr)))
        super().__init__(_ptr)
        self.algorithm = algorithm
        self._env = None  # the library does not own it: keep it alive here

    @classmethod
    def load_checkpoint(cls, path):
        """Recreates a learner from an .lfdc checkpoint (set_env again)."""
        ptr = new_handle()
        N.check(N.lib.lfd_learner_load_checkpoint(N.encode(os.fspath(path), "path"),
                                                  ctypes.byref(ptr)))
        return cls(algorithm=None, _ptr=ptr)

    def add_demonstrations(self, dataset):
        """Copies the complete episodes of a Dataset into the learner."""
        N.check(N.lib.lfd_learner_add_demonstrations(self._h, dataset._h))

    def set_env(self, env):
        """The env an online learner trains in (offline: kept for evaluation)."""
        N.check(N.lib.lfd_learner_set_env(self._h, env._h))
        self._env = env

    def train(self, budget=0, progress=None):
        """Trains for `budget` more units (0 = the configured default).
        progress(p: lfd.Progress) is called about every 100 ms; returning a
        true value cancels (LFDError LFD_E_CANCELLED). An exception raised
        by progress cancels training and propagates."""
        adapter = ProgressAdapter(progress)
        status = N.lib.lfd_learner_train(self._h, budget, adapter.c_fn, None)
        adapter.reraise()
        check_with_callbacks(status, self._env)

    def iterate(self):
        """Runs one iteration and returns its TrainReport."""
        out = N.TrainReportStruct()
        status = N.lib.lfd_learner_iterate(self._h, ctypes.byref(out))
        check_with_callbacks(status, self._env)
        return _from_struct(TrainReport, out)

    def export_policy(self):
        """A self-contained Policy from the current (best) networks."""
        ptr = new_handle()
        N.check(N.lib.lfd_learner_export_policy(self._h, ctypes.byref(ptr)))
        return Policy(ptr)

    def save_checkpoint(self, path):
        """Writes the full learner state to an .lfdc file atomically."""
        N.check(N.lib.lfd_learner_save_checkpoint(self._h, N.encode(os.fspath(path), "path")))

    def close(self):
        super().close()
        self._env = None
