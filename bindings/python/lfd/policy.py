"""lfd.Policy: a trained, self-contained policy."""

import ctypes
import os

from . import _native as N
from ._arrays import FloatIn, FloatOut, rows_of
from ._handle import Handle, new_handle
from .info import PolicyInfo, _from_struct


class Policy(Handle):
    """Load with Policy.load(path) or Policy.load_memory(bytes), or get one
    from Learner.export_policy(). act() is deterministic."""

    _destroy_name = "lfd_policy_destroy"
    _kind = "policy"

    def __init__(self, _ptr):
        super().__init__(_ptr)
        info = self.info()
        self.obs_dim = info.obs_dim
        self.act_dim = info.act_dim
        self.discrete = info.action_kind == N.SPACE_DISCRETE
        self.n_actions = info.n_actions
        self.algorithm = info.algorithm

    @classmethod
    def load(cls, path):
        """Loads and verifies an .lfdp file (LFD_E_FORMAT if corrupt)."""
        ptr = new_handle()
        N.check(N.lib.lfd_policy_load(N.encode(os.fspath(path), "path"), ctypes.byref(ptr)))
        return cls(ptr)

    @classmethod
    def load_memory(cls, data):
        data = bytes(data)
        ptr = new_handle()
        N.check(N.lib.lfd_policy_load_memory(data, len(data), ctypes.byref(ptr)))
        return cls(ptr)

    def save(self, path):
        """Writes the policy to an .lfdp file atomically."""
        N.check(N.lib.lfd_policy_save(self._h, N.encode(os.fspath(path), "path")))

    def save_memory(self):
        """The whole .lfdp image as bytes."""
        return N.get_bytes(N.lib.lfd_policy_serialize, self._h)

    def export_onnx(self, path):
        """Writes the policy as an ONNX model to `path` (atomically, like
        save); docs/onnx.md. The model has one input "obs" [N, obs_dim] and
        one output "action" [N, act_dim], both float32, and computes what
        act_batch returns: the observation normalizer, the network, a
        Gaussian head's mean, the tanh squash or the clip to the action
        bounds, and a discrete policy's argmax (as a float) are inside the
        graph. Opset 13 (IR version 7), operators OpenCV's DNN module reads.
        Raises LFDError with LFD_E_UNSUPPORTED for a policy that acts by a
        procedure (VINS's shooting), LFD_E_INVALID_ARGUMENT for an empty
        path, LFD_E_IO when the file cannot be written (it is then left as
        it was). Experimental (lfd.h's
        lfd_policy_export_onnx)."""
        N.check(N.lib.lfd_policy_export_onnx(self._h, N.encode(os.fspath(path), "path")))

    def export_onnx_bytes(self):
        """The ONNX model of export_onnx as bytes (nothing is written)."""
        return N.get_bytes(N.lib.lfd_policy_export_onnx_memory, self._h)

    def act(self, obs):
        """The action for one observation (act_dim values; for a discrete
        policy one value holding the index)."""
        o = FloatIn(obs, self.obs_dim, "obs")
        a = FloatOut(self.act_dim)
        N.check(N.lib.lfd_policy_act(self._h, o.ptr, a.ptr))
        return a.value()

    def act_batch(self, obs):
        """Actions for n observations given as (n, obs_dim) (or flat);
        returns n rows of act_dim values."""
        n = rows_of(obs, self.obs_dim, "obs")
        o = FloatIn(obs, n * self.obs_dim, "obs")
        a = FloatOut(n * self.act_dim)
        N.check(N.lib.lfd_policy_act_batch(self._h, n, o.ptr, a.ptr))
        return a.value((n, self.act_dim))

    def info(self):
        out = N.PolicyInfoStruct()
        N.check(N.lib.lfd_policy_info(self._h, ctypes.byref(out)))
        return _from_struct(PolicyInfo, out)

    def get_metadata(self, key, default=None):
        """A metadata value ("config", "dataset_digest", "sdk_version", ...)."""
        value = N.get_string(N.lib.lfd_policy_metadata, self._h, N.encode(key, "key"), absent_ok=True)
        return default if value is None else value

    def metadata(self):
        """Every metadata key/value of the snapshot, as a dict."""
        return {k: self.get_metadata(k) for k in N.list_strings(N.lib.lfd_policy_metadata_key_at, self._h)}

    def __repr__(self):
        if self.closed:
            return "<lfd.Policy closed>"
        return "<lfd.Policy %s obs %d act %d>" % (self.algorithm, self.obs_dim, self.act_dim)
