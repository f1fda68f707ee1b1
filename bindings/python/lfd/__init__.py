"""lfd: learning control policies from imperfect demonstrations.

A pure-ctypes binding of liblfd's C ABI (include/lfd/lfd.h). numpy is
optional: arrays come back as numpy arrays when it is importable, as lists
otherwise. Every failure raises lfd.LFDError(status, status_name, message).
"""

from ._errors import LFDError

LFDError.__module__ = "lfd"
from . import _native
from ._native import (
    ACT_ARGMAX, ACT_MEAN, ACT_PROCEDURE, END_SIM_FAILURE, END_SUCCESS, END_TERMINATED, PROGRESS_PAUSE,
    END_TRUNCATED, LOG_DEBUG, LOG_ERROR, LOG_INFO, LOG_WARNING, E_BUSY, E_CALLBACK, E_CANCELLED, E_CONFIG, E_DIMENSION, E_FORMAT,
    E_INTERNAL, E_INVALID_ARGUMENT, E_INVALID_HANDLE, E_IO, E_NOT_FOUND, E_NUMERIC,
    E_OUT_OF_MEMORY, E_STATE, E_UNSUPPORTED, OK, RENDER_MAX_SIZE, SPACE_BOX, SPACE_DISCRETE,
    status_name)
from ._arrays import HAVE_NUMPY
from .config import Config
from .dataset import Dataset
from .env import Env, VecEnv, describe, envs
from .evaluation import boost, evaluate, record
from .info import (DatasetInfo, EnvInfo, EpisodeInfo, EvalResult, LevelInfo, PolicyInfo,
                   Progress, TrainReport)
from .learner import Learner, learners
from .policy import Policy
from . import gym  # after Env: lfd.gym builds on it (numpy needed only when used)

# The version of lfd.h this binding was generated from; version_string() is
# the loaded library's (equal or newer).
__version__ = "%d.%d.%d" % (_native.VERSION_MAJOR, _native.VERSION_MINOR, _native.VERSION_PATCH)


def version():
    """Version number of the loaded liblfd (M*10^6 + m*10^3 + p)."""
    return _native.lib.lfd_version()


def version_string():
    v = version()
    return "%d.%d.%d" % (v // 1000000, v // 1000 % 1000, v % 1000)


def abi_version():
    return _native.lib.lfd_abi_version()


def library_path():
    """Path of the liblfd the package loaded."""
    return _native.lib.path


__all__ = [
    "LFDError", "Config", "Dataset", "Env", "Learner", "Policy", "boost", "evaluate", "record",
    "learners", "envs", "version", "version_string", "abi_version", "library_path", "status_name",
    "DatasetInfo", "EnvInfo", "EpisodeInfo", "EvalResult", "LevelInfo", "PolicyInfo",
    "Progress", "TrainReport", "HAVE_NUMPY", "set_log_callback", "gym",
]


_log_callback = None  # the installed ctypes callback, kept alive here


def set_log_callback(fn, max_level=_native.LOG_INFO):
    """Routes liblfd's log lines to fn(level, message) (levels LOG_ERROR=0
    .. LOG_DEBUG=3, up to max_level); fn=None removes it. Exceptions raised
    by fn are ignored: logging must not fail a call."""
    global _log_callback
    if fn is None:
        _native.check(_native.lib.lfd_set_log_callback(_native.LOG_FN(), max_level, None))
        _log_callback = None
        return

    def call(level, message, user):
        try:
            fn(level, message.decode("utf-8", "replace") if message else "")
        except Exception:
            pass

    c_fn = _native.LOG_FN(call)
    _native.check(_native.lib.lfd_set_log_callback(c_fn, max_level, None))
    _log_callback = c_fn
