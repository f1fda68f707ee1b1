"""The ctypes types of the C ABI (include/lfd/lfd.h): scalars, handles, the
structs (their layouts are checked against the header by tests/python/
test_layout.py) and the callback types. The call prototypes that use them are
generated into _api_generated.py."""

import ctypes

from ._constants import NAME_MAX

c_float_p = ctypes.POINTER(ctypes.c_float)
c_double_p = ctypes.POINTER(ctypes.c_double)
c_uint32_p = ctypes.POINTER(ctypes.c_uint32)
c_uint8_p = ctypes.POINTER(ctypes.c_uint8)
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
CLONE_FN = ctypes.CFUNCTYPE(i32, ctypes.c_void_p, ctypes.POINTER(ctypes.c_void_p))
RENDER_FN = ctypes.CFUNCTYPE(i32, ctypes.c_char_p, u32, u32, c_uint8_p, ctypes.c_void_p)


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
                ("expert_act", EXPERT_FN),
                # lfd 1.2.x (experimental)
                ("clone", CLONE_FN),
                # with lfd_env_render (experimental)
                ("render", RENDER_FN)]


class ProgressStruct(ctypes.Structure):
    _fields_ = [("struct_size", u32), ("reserved", u32), ("done", u64), ("total", u64),
                ("elapsed_seconds", ctypes.c_double), ("loss", ctypes.c_double),
                ("value", ctypes.c_double), ("phase", ctypes.c_char_p),
                # lfd 1.2: read only when struct_size covers them
                ("stage", ctypes.c_char_p), ("loss_name", ctypes.c_char_p),
                ("value_name", ctypes.c_char_p)]


PROGRESS_FN = ctypes.CFUNCTYPE(i32, ctypes.POINTER(ProgressStruct), ctypes.c_void_p)
LOG_FN = ctypes.CFUNCTYPE(None, i32, ctypes.c_char_p, ctypes.c_void_p)


class RecordOptionsStruct(_Sized):
    _fields_ = [("struct_size", u32), ("episodes", u32), ("seed", u64),
                ("quality_level", i32), ("only_successful", u32), ("noise", ctypes.c_float),
                ("max_attempts", u32), ("random_prob", ctypes.c_float), ("max_steps", u64)]


class BoostOptionsStruct(_Sized):
    _fields_ = [("struct_size", u32), ("by", u32), ("scope", u32), ("episodes", u32),
                ("seed", u64), ("cell", ctypes.c_double)]


class BoostResultStruct(_Sized):
    _fields_ = [("struct_size", u32), ("reserved", u32), ("candidates", u64),
                ("replaced", u64), ("added", u64), ("rejected", u64)]


class ImportOptionsStruct(_Sized):
    _fields_ = [("struct_size", u32), ("format", u32), ("levels_from_mask", ctypes.c_char_p),
                ("obs_keys", ctypes.c_char_p), ("level", ctypes.c_int32), ("reserved", u32)]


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


class EvalOptionsStruct(_Sized):
    _fields_ = [("struct_size", u32), ("episodes", u32), ("seed", u64),
                ("progress", PROGRESS_FN), ("user", ctypes.c_void_p)]


_S = i32  # lfd_status
_cp = ctypes.c_char_p
_vp = ctypes.c_void_p
_sz = ctypes.c_size_t


__all__ = [n for n in list(globals()) if not n.startswith("__") and n not in ("ctypes", "NAME_MAX")]
