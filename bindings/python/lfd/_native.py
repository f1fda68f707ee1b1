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

# The header version this binding was written against.
BINDING_VERSION_MAJOR = 1
BINDING_VERSION_MINOR = 2
BINDING_VERSION_NUMBER = BINDING_VERSION_MAJOR * 1000000 + BINDING_VERSION_MINOR * 1000

OK = 0
E_INVALID_ARGUMENT = 1
E_INVALID_HANDLE = 2
E_DIMENSION = 3
E_NUMERIC = 4
E_FORMAT = 5
E_IO = 6
E_CALLBACK = 7
E_BUSY = 8
E_CANCELLED = 9
E_UNSUPPORTED = 10
E_OUT_OF_MEMORY = 11
E_STATE = 12
E_CONFIG = 13
E_NOT_FOUND = 14
E_INTERNAL = 15

SPACE_BOX = 0
SPACE_DISCRETE = 1

END_TERMINATED = 0x1
END_TRUNCATED = 0x2
END_SUCCESS = 0x4
END_SIM_FAILURE = 0x8

ACT_MEAN = 0
ACT_ARGMAX = 1
ACT_PROCEDURE = 2

LOG_ERROR = 0
LOG_WARNING = 1
LOG_INFO = 2
LOG_DEBUG = 3

NAME_MAX = 128

c_float_p = ctypes.POINTER(ctypes.c_float)
c_double_p = ctypes.POINTER(ctypes.c_double)
c_uint32_p = ctypes.POINTER(ctypes.c_uint32)
c_size_t_p = ctypes.POINTER(ctypes.c_size_t)
c_handle = ctypes.c_void_p
c_handle_p = ctypes.POINTER(ctypes.c_void_p)
u32 = ctypes.c_uint32
i32 = ctypes.c_int32
u64 = ctypes.c_uint64


class _Sized(ctypes.Structure):
    """A struct whose first field is struct_size, preset on construction."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.struct_size = ctypes.sizeof(self)


class DatasetInfoStruct(_Sized):
    _fields_ = [("struct_size", u32), ("obs_dim", u32), ("act_dim", u32),
                ("action_kind", u32), ("n_actions", u32), ("num_levels", u32),
                ("episodes", u64), ("steps", u64), ("num_fields", u32),
                ("open_episode", u32), ("mean_return", ctypes.c_double),
                ("success_rate", ctypes.c_double)]


class LevelInfoStruct(_Sized):
    _fields_ = [("struct_size", u32), ("level", i32), ("episodes", u64), ("steps", u64),
                ("mean_return", ctypes.c_double), ("std_return", ctypes.c_double),
                ("success_rate", ctypes.c_double), ("mean_length", ctypes.c_double)]


class EpisodeInfoStruct(_Sized):
    _fields_ = [("struct_size", u32), ("quality_level", i32), ("steps", u32),
                ("end_flags", u32), ("episode_return", ctypes.c_double)]


class EnvInfoStruct(_Sized):
    _fields_ = [("struct_size", u32), ("obs_dim", u32), ("act_dim", u32),
                ("action_kind", u32), ("n_actions", u32), ("horizon", u32),
                ("has_bounds", u32), ("has_expert", u32), ("state_dim", u32),
                ("num_fields", u32), ("name", ctypes.c_char * NAME_MAX)]


RESET_FN = ctypes.CFUNCTYPE(i32, u64, c_float_p, ctypes.c_void_p)
STEP_FN = ctypes.CFUNCTYPE(i32, c_float_p, c_float_p, c_float_p, c_uint32_p, ctypes.c_void_p)
GET_STATE_FN = ctypes.CFUNCTYPE(i32, c_double_p, ctypes.c_void_p)
SET_STATE_FN = ctypes.CFUNCTYPE(i32, c_double_p, c_float_p, ctypes.c_void_p)
DESTROY_FN = ctypes.CFUNCTYPE(None, ctypes.c_void_p)
EXPERT_FN = ctypes.CFUNCTYPE(i32, c_float_p, c_float_p, ctypes.c_void_p)


class EnvCallbacksStruct(_Sized):
    _fields_ = [("struct_size", u32), ("obs_dim", u32), ("act_dim", u32),
                ("action_kind", u32), ("n_actions", u32), ("horizon", u32),
                ("state_dim", u32), ("action_low", c_float_p), ("action_high", c_float_p),
                ("name", ctypes.c_char_p), ("reset", RESET_FN), ("step", STEP_FN),
                ("get_state", GET_STATE_FN), ("set_state", SET_STATE_FN),
                ("destroy", DESTROY_FN),
                # version 2 (lfd 1.1)
                ("num_fields", u32), ("field_names", ctypes.POINTER(ctypes.c_char_p)),
                ("field_offsets", c_uint32_p), ("field_sizes", c_uint32_p),
                ("expert_act", EXPERT_FN)]


class ProgressStruct(ctypes.Structure):
    _fields_ = [("struct_size", u32), ("reserved", u32), ("done", u64), ("total", u64),
                ("elapsed_seconds", ctypes.c_double), ("loss", ctypes.c_double),
                ("value", ctypes.c_double), ("phase", ctypes.c_char_p)]


PROGRESS_FN = ctypes.CFUNCTYPE(i32, ctypes.POINTER(ProgressStruct), ctypes.c_void_p)
LOG_FN = ctypes.CFUNCTYPE(None, i32, ctypes.c_char_p, ctypes.c_void_p)


class RecordOptionsStruct(_Sized):
    _fields_ = [("struct_size", u32), ("episodes", u32), ("seed", u64),
                ("quality_level", i32), ("only_successful", u32), ("noise", ctypes.c_float),
                ("max_attempts", u32), ("random_prob", ctypes.c_float), ("max_steps", u64)]


class TrainReportStruct(_Sized):
    _fields_ = [("struct_size", u32), ("finished", u32), ("iteration", u64), ("steps", u64),
                ("loss", ctypes.c_double), ("validation_loss", ctypes.c_double),
                ("train_return", ctypes.c_double), ("elapsed_seconds", ctypes.c_double)]


class PolicyInfoStruct(_Sized):
    _fields_ = [("struct_size", u32), ("obs_dim", u32), ("act_dim", u32),
                ("action_kind", u32), ("n_actions", u32), ("act_kind", u32),
                ("num_networks", u32), ("reserved", u32), ("num_parameters", u64),
                ("algorithm", ctypes.c_char * NAME_MAX)]


class EvalResultStruct(_Sized):
    _fields_ = [("struct_size", u32), ("episodes", u32), ("mean_return", ctypes.c_double),
                ("std_return", ctypes.c_double), ("success_rate", ctypes.c_double),
                ("mean_length", ctypes.c_double)]


_S = i32  # lfd_status
_cp = ctypes.c_char_p
_vp = ctypes.c_void_p
_sz = ctypes.c_size_t

# name -> (restype, argtypes), in the order of lfd.h.
PROTOTYPES = {
    "lfd_version": (u32, []),
    "lfd_abi_version": (u32, []),
    "lfd_status_name": (_cp, [i32]),
    "lfd_last_error": (_cp, []),
    "lfd_set_log_callback": (_S, [LOG_FN, i32, _vp]),
    "lfd_config_create": (_S, [c_handle_p]),
    "lfd_config_set": (_S, [c_handle, _cp, _cp]),
    "lfd_config_get": (_S, [c_handle, _cp, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_config_parse": (_S, [c_handle, _cp]),
    "lfd_config_destroy": (_S, [c_handle]),
    "lfd_dataset_create": (_S, [u32, u32, c_handle_p]),
    "lfd_dataset_create_discrete": (_S, [u32, u32, c_handle_p]),
    "lfd_dataset_set_field": (_S, [c_handle, _cp, u32, u32]),
    "lfd_dataset_set_metadata": (_S, [c_handle, _cp, _cp]),
    "lfd_dataset_get_metadata": (_S, [c_handle, _cp, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_dataset_field": (_S, [c_handle, u32, ctypes.c_char_p, c_uint32_p, c_uint32_p]),
    "lfd_dataset_metadata_key": (_S, [c_handle, u32, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_dataset_begin_episode": (_S, [c_handle, i32]),
    "lfd_dataset_add_step": (_S, [c_handle, c_float_p, c_float_p, ctypes.c_float]),
    "lfd_dataset_end_episode": (_S, [c_handle, c_float_p, u32]),
    "lfd_dataset_discard_episode": (_S, [c_handle]),
    "lfd_dataset_append": (_S, [c_handle, c_handle]),
    "lfd_dataset_save": (_S, [c_handle, _cp]),
    "lfd_dataset_load": (_S, [_cp, c_handle_p]),
    "lfd_dataset_load_memory": (_S, [_vp, _sz, c_handle_p]),
    "lfd_dataset_info": (_S, [c_handle, ctypes.POINTER(DatasetInfoStruct)]),
    "lfd_dataset_level_info": (_S, [c_handle, u32, ctypes.POINTER(LevelInfoStruct)]),
    "lfd_dataset_episode_info": (_S, [c_handle, u64, ctypes.POINTER(EpisodeInfoStruct)]),
    "lfd_dataset_episode_data": (_S, [c_handle, u64, c_float_p, c_float_p, c_float_p]),
    "lfd_dataset_destroy": (_S, [c_handle]),
    "lfd_env_create": (_S, [_cp, c_handle, c_handle_p]),
    "lfd_env_create_callbacks": (_S, [ctypes.POINTER(EnvCallbacksStruct), _vp, c_handle_p]),
    "lfd_env_reset": (_S, [c_handle, u64, c_float_p]),
    "lfd_env_step": (_S, [c_handle, c_float_p, c_float_p, c_float_p, c_uint32_p]),
    "lfd_env_info": (_S, [c_handle, ctypes.POINTER(EnvInfoStruct)]),
    "lfd_env_action_bounds": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_env_field": (_S, [c_handle, u32, ctypes.c_char_p, c_uint32_p, c_uint32_p]),
    "lfd_env_expert_act": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_env_get_state": (_S, [c_handle, c_double_p]),
    "lfd_env_set_state": (_S, [c_handle, c_double_p, c_float_p]),
    "lfd_env_list": (_S, [ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_env_destroy": (_S, [c_handle]),
    "lfd_record": (_S, [c_handle, c_handle, ctypes.POINTER(RecordOptionsStruct), c_handle,
                        PROGRESS_FN, _vp]),
    "lfd_learner_create": (_S, [_cp, c_handle, c_handle_p]),
    "lfd_learner_list": (_S, [ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_learner_add_demonstrations": (_S, [c_handle, c_handle]),
    "lfd_learner_set_env": (_S, [c_handle, c_handle]),
    "lfd_learner_train": (_S, [c_handle, u64, PROGRESS_FN, _vp]),
    "lfd_learner_iterate": (_S, [c_handle, ctypes.POINTER(TrainReportStruct)]),
    "lfd_learner_export_policy": (_S, [c_handle, c_handle_p]),
    "lfd_learner_save_checkpoint": (_S, [c_handle, _cp]),
    "lfd_learner_load_checkpoint": (_S, [_cp, c_handle_p]),
    "lfd_learner_destroy": (_S, [c_handle]),
    "lfd_policy_load": (_S, [_cp, c_handle_p]),
    "lfd_policy_load_memory": (_S, [_vp, _sz, c_handle_p]),
    "lfd_policy_save": (_S, [c_handle, _cp]),
    "lfd_policy_save_memory": (_S, [c_handle, _vp, _sz, c_size_t_p]),
    "lfd_policy_act": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_policy_act_batch": (_S, [c_handle, u32, c_float_p, c_float_p]),
    "lfd_policy_info": (_S, [c_handle, ctypes.POINTER(PolicyInfoStruct)]),
    "lfd_policy_get_metadata": (_S, [c_handle, _cp, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_policy_metadata_key": (_S, [c_handle, u32, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_policy_destroy": (_S, [c_handle]),
    "lfd_evaluate": (_S, [c_handle, c_handle, u32, u64, ctypes.POINTER(EvalResultStruct)]),
    "lfd_evaluate_with_progress": (_S, [c_handle, c_handle, u32, u64,
                                        ctypes.POINTER(EvalResultStruct), PROGRESS_FN, _vp]),
    "lfd_config_key": (_S, [c_handle, u32, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_env_describe": (_S, [_cp, ctypes.c_char_p, _sz, c_size_t_p]),
    "lfd_vec_env_create": (_S, [_cp, c_handle, u32, u32, c_handle_p]),
    "lfd_vec_env_reset": (_S, [c_handle, u64, c_float_p]),
    "lfd_vec_env_step": (_S, [c_handle, c_float_p, c_float_p, c_float_p, c_uint32_p,
                              c_float_p]),
    "lfd_vec_env_info": (_S, [c_handle, ctypes.POINTER(EnvInfoStruct), c_uint32_p]),
    "lfd_vec_env_destroy": (_S, [c_handle]),
    "lfd_set_error": (_S, [_S, _cp]),
    "lfd_dataset_create_for_env": (_S, [c_handle, c_handle_p]),
    "lfd_dataset_set_action_bounds": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_dataset_action_bounds": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_dataset_set_observation_bounds": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_dataset_observation_bounds": (_S, [c_handle, c_float_p, c_float_p]),
    "lfd_dataset_set_env_spec": (_S, [c_handle, _cp]),
    "lfd_dataset_env_spec": (_S, [c_handle, ctypes.c_char_p, _sz, c_size_t_p]),
}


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


def read_fields(getter, handle, count):
    """Named observation fields through lfd_env_field / lfd_dataset_field,
    as (name, offset, size) tuples."""
    out = []
    for i in range(count):
        name = ctypes.create_string_buffer(NAME_MAX)
        offset, size = ctypes.c_uint32(), ctypes.c_uint32()
        check(getter(handle, i, name, ctypes.byref(offset), ctypes.byref(size)))
        out.append((name.value.decode(), offset.value, size.value))
    return out


def list_keys(getter, handle):
    """All keys of a getter(handle, index, buf, capacity, length) that
    answers LFD_E_NOT_FOUND past the last one, in the library's order."""
    keys = []
    while True:
        index = len(keys)
        key = get_string(lambda h, buf, cap, size: getter(h, index, buf, cap, size), handle, None)
        if key is None:
            return keys
        keys.append(key)


def get_string(getter, handle, key):
    """Reads a string with a config_get-style getter, growing the buffer
    once if the library reports a longer value. None if the key is unset."""
    size = ctypes.c_size_t(0)
    capacity = 256
    for _ in range(2):
        buf = ctypes.create_string_buffer(capacity)
        args = ([handle] if handle is not None else []) + \
            ([encode(key, "key")] if key is not None else [])
        status = getter(*args, buf, capacity, ctypes.byref(size))
        if status == OK:
            return buf.raw[:size.value].decode("utf-8", "replace")
        if status == E_NOT_FOUND:
            return None
        if status == E_INVALID_ARGUMENT and size.value + 1 > capacity:
            capacity = size.value + 1
            continue
        check(status)
    fail(E_INTERNAL, "value of %r changed size while being read" % key)
