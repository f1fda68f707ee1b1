"""lfd.Dataset: demonstrations, recorded episode by episode or loaded."""

import ctypes
import os

from . import _native as N
from ._arrays import FloatIn, FloatOut, np
from ._handle import Handle, new_handle
from .info import DatasetInfo, EpisodeInfo, LevelInfo, _from_struct


class Dataset(Handle):
    """Dataset(obs_dim, act_dim) makes an empty box-action dataset; use
    Dataset.create_discrete, Dataset.load or Dataset.load_memory for the
    others. len(ds) is the number of complete episodes."""

    _destroy_name = "lfd_dataset_destroy"
    _kind = "dataset"

    def __init__(self, obs_dim=None, act_dim=None, _ptr=None):
        if _ptr is None:
            if obs_dim is None or act_dim is None:
                N.fail(N.E_INVALID_ARGUMENT, "Dataset(obs_dim, act_dim) needs both sizes")
            _ptr = new_handle()
            N.check(N.lib.lfd_dataset_create(obs_dim, act_dim, ctypes.byref(_ptr)))
        super().__init__(_ptr)
        info = self.info()
        self.obs_dim = info.obs_dim
        self.act_dim = info.act_dim
        self.discrete = info.action_kind == N.SPACE_DISCRETE
        self.n_actions = info.n_actions

    @classmethod
    def create(cls, obs_dim, act_dim):
        """An empty dataset for box actions of act_dim values."""
        return cls(obs_dim, act_dim)

    @classmethod
    def create_discrete(cls, obs_dim, n_actions):
        """An empty dataset for discrete actions (one float holding 0..n-1)."""
        ptr = new_handle()
        N.check(N.lib.lfd_dataset_create_discrete(obs_dim, n_actions, ctypes.byref(ptr)))
        return cls(_ptr=ptr)

    @classmethod
    def for_env(cls, env):
        """An empty dataset with env's spaces: observation size, action space
        with its bounds, named fields and spec."""
        ptr = new_handle()
        N.check(N.lib.lfd_dataset_create_for_env(env._h, ctypes.byref(ptr)))
        return cls(_ptr=ptr)

    @classmethod
    def load(cls, path):
        """Loads and fully verifies an .lfdd file (LFD_E_FORMAT if corrupt)."""
        ptr = new_handle()
        N.check(N.lib.lfd_dataset_load(N.encode(os.fspath(path), "path"), ctypes.byref(ptr)))
        return cls(_ptr=ptr)

    @classmethod
    def load_memory(cls, data):
        """Loads a whole .lfdd image from bytes (copied)."""
        data = bytes(data)
        ptr = new_handle()
        N.check(N.lib.lfd_dataset_load_memory(data, len(data), ctypes.byref(ptr)))
        return cls(_ptr=ptr)

    FORMATS = {"auto": N.FORMAT_AUTO, "minari": N.FORMAT_MINARI, "d4rl": N.FORMAT_D4RL,
               "robomimic": N.FORMAT_ROBOMIMIC, "npz": N.FORMAT_NPZ, "csv": N.FORMAT_CSV}

    @classmethod
    def _format(cls, name):
        if name not in cls.FORMATS:
            N.fail(N.E_INVALID_ARGUMENT, "format is %r; expected one of %s" %
                   (name, ", ".join(sorted(cls.FORMATS))))
        return cls.FORMATS[name]

    @classmethod
    def from_file(cls, path, format="auto", levels_from_mask=None, obs_keys=None, level=0):
        """Reads demonstrations in another ecosystem's format (docs/interop.md):
        a Minari dataset directory, D4RL-style or robomimic HDF5, .npz or .csv.

        path: one path, or a list of paths forming one ranked dataset (the
        episodes of the i-th file get quality level i). levels_from_mask:
        robomimic mask names (list or "a,b,c") whose demos get levels 0, 1, ...;
        obs_keys: observation keys to join, in order (default every key,
        sorted); level: the level of a single file's episodes when the file
        does not rank them. Needs liblfd_interop.so beside liblfd."""
        paths = [path] if isinstance(path, (str, bytes, os.PathLike)) else list(path)
        encoded = [N.encode(os.fspath(p), "path") for p in paths]
        array = (ctypes.c_char_p * max(1, len(encoded)))(*encoded)
        opts = N.ImportOptionsStruct()
        opts.struct_size = ctypes.sizeof(opts)
        opts.format = cls._format(format)
        join = lambda v: ",".join(v) if isinstance(v, (list, tuple)) else v  # noqa: E731
        opts.levels_from_mask = N.encode(join(levels_from_mask), "levels_from_mask") \
            if levels_from_mask else None
        opts.obs_keys = N.encode(join(obs_keys), "obs_keys") if obs_keys else None
        opts.level = int(level)
        ptr = new_handle()
        N.check(N.lib.lfd_dataset_import(array, len(encoded), ctypes.byref(opts),
                                         ctypes.byref(ptr)))
        return cls(_ptr=ptr)

    def to_file(self, path, format):
        """Writes the complete episodes as "minari" (a new directory), "d4rl"
        (HDF5), "npz" or "csv"; from_file gives back the same dataset bit for
        bit (docs/interop.md)."""
        N.check(N.lib.lfd_dataset_export(self._h, self._format(format),
                                         N.encode(os.fspath(path), "path")))

    def set_action_bounds(self, low, high):
        """Box action bounds (act_dim values each; +-inf for none), or
        (None, None) for unbounded."""
        self._set_bounds(N.lib.lfd_dataset_set_action_bounds, low, high, self.act_dim)

    def action_bounds(self):
        """(low, high) of the box actions, +-inf where unbounded."""
        low, high = FloatOut(self.act_dim), FloatOut(self.act_dim)
        N.check(N.lib.lfd_dataset_action_bounds(self._h, low.ptr, high.ptr))
        return low.value(), high.value()

    def set_observation_bounds(self, low, high):
        """Observation bounds (obs_dim values each), or (None, None)."""
        self._set_bounds(N.lib.lfd_dataset_set_observation_bounds, low, high, self.obs_dim)

    def observation_bounds(self):
        """(low, high) of the observations, +-inf where none are known."""
        low, high = FloatOut(self.obs_dim), FloatOut(self.obs_dim)
        N.check(N.lib.lfd_dataset_observation_bounds(self._h, low.ptr, high.ptr))
        return low.value(), high.value()

    def _set_bounds(self, fn, low, high, n):
        if low is None and high is None:
            N.check(fn(self._h, None, None))
            return
        lo, hi = FloatIn(low, n, "low"), FloatIn(high, n, "high")
        N.check(fn(self._h, lo.ptr, hi.ptr))

    @property
    def env_spec(self):
        """The env spec the episodes were recorded on ("" = unknown)."""
        return N.get_string(N.lib.lfd_dataset_env_spec, self._h)

    @env_spec.setter
    def env_spec(self, spec):
        N.check(N.lib.lfd_dataset_set_env_spec(self._h, N.encode(spec, "spec")))

    def set_field(self, name, offset, size):
        """Names observation values [offset, offset+size)."""
        N.check(N.lib.lfd_dataset_set_field(self._h, N.encode(name, "name"), offset, size))

    def set_metadata(self, key, value):
        N.check(N.lib.lfd_dataset_set_metadata(self._h, N.encode(key, "key"),
                                               N.encode(str(value), "value")))

    def get_metadata(self, key, default=None):
        value = N.get_string(N.lib.lfd_dataset_metadata, self._h, N.encode(key, "key"), absent_ok=True)
        return default if value is None else value

    def metadata(self):
        """Every metadata key/value, as a dict."""
        return {k: self.get_metadata(k) for k in N.list_strings(N.lib.lfd_dataset_metadata_key_at, self._h)}

    def fields(self):
        """Named observation fields as (name, offset, size) tuples."""
        return N.list_fields(N.lib.lfd_dataset_field_at, self._h)

    def begin_episode(self, quality_level=0):
        """Opens an episode (quality 0 = best, larger = worse, -1 unknown)."""
        N.check(N.lib.lfd_dataset_begin_episode(self._h, quality_level))

    def _act(self, act):
        if self.discrete and isinstance(act, int):
            act = [float(act)]
        return FloatIn(act, self.act_dim, "act")

    def add_step(self, obs, act, reward):
        """Appends (obs seen, act taken, reward received) to the open episode."""
        o = FloatIn(obs, self.obs_dim, "obs")
        a = self._act(act)
        N.check(N.lib.lfd_dataset_add_step(self._h, o.ptr, a.ptr, float(reward)))

    def end_episode(self, final_obs, end_flags=0):
        """Closes the open episode with its last observation and LFD_END_* flags."""
        o = FloatIn(final_obs, self.obs_dim, "final_obs")
        N.check(N.lib.lfd_dataset_end_episode(self._h, o.ptr, end_flags))

    def add_episode(self, obs, act, rewards=None, final_obs=None, end_flags=0, quality_level=0):
        """Appends one whole episode in one call (lfd_dataset_add_episode).

        obs: steps+1 rows of obs_dim (the last row is the final observation),
        or steps rows with `final_obs` given; act: steps rows of act_dim (a
        discrete dataset takes one integer index per step); rewards: steps
        values or None for zeros. With numpy the arrays pass without a copy
        per step. The dataset is unchanged unless every value is accepted."""
        if act is None:
            N.fail(N.E_INVALID_ARGUMENT, "act is None, expected the episode's actions")
        if np is not None:
            act = np.asarray(act, dtype=np.float32)  # converted once; FloatIn keeps it
            steps = act.shape[0] if act.ndim > 0 else 1
        else:
            steps = len(act)
        rows = steps if final_obs is not None else steps + 1
        o = FloatIn(obs, rows * self.obs_dim, "obs")
        a = FloatIn(act, steps * self.act_dim, "act")
        r = FloatIn(rewards, steps, "rewards") if rewards is not None else None
        f = FloatIn(final_obs, self.obs_dim, "final_obs") if final_obs is not None else None
        N.check(N.lib.lfd_dataset_add_episode(
            self._h, int(quality_level), steps, o.ptr, a.ptr, r.ptr if r else None,
            f.ptr if f else None, int(end_flags)))

    def discard_episode(self):
        N.check(N.lib.lfd_dataset_discard_episode(self._h))

    def append(self, other):
        """Appends every complete episode of another dataset (same spaces)."""
        N.check(N.lib.lfd_dataset_append(self._h, other._h))

    def save(self, path):
        """Writes the complete episodes to an .lfdd file atomically."""
        N.check(N.lib.lfd_dataset_save(self._h, N.encode(os.fspath(path), "path")))

    def info(self):
        out = N.DatasetInfoStruct()
        N.check(N.lib.lfd_dataset_info(self._h, ctypes.byref(out)))
        return _from_struct(DatasetInfo, out)

    def levels(self):
        """LevelInfo of each quality level present, ascending (-1 first)."""
        return [_from_struct(LevelInfo, s) for s in
                N.list_structs(N.lib.lfd_dataset_level_at, self._h, N.LevelInfoStruct)]

    def episode_info(self, index):
        out = N.EpisodeInfoStruct()
        status = N.lib.lfd_dataset_episode_at(self._h, index, ctypes.byref(out))
        if status == N.LIST_END:
            N.fail(N.E_INVALID_ARGUMENT, "episode index %d is past the last of %d episodes" %
                   (index, self.info().episodes))
        N.check(status)
        return _from_struct(EpisodeInfo, out)

    def episode(self, index):
        """(obs, act, reward) of an episode: obs has steps+1 rows of obs_dim,
        act steps rows of act_dim, reward steps values."""
        steps = self.episode_info(index).steps
        obs = FloatOut((steps + 1) * self.obs_dim)
        act = FloatOut(steps * self.act_dim)
        rew = FloatOut(steps)
        N.check(N.lib.lfd_dataset_episode_data(self._h, index, obs.ptr, act.ptr, rew.ptr))
        return (obs.value((steps + 1, self.obs_dim)), act.value((steps, self.act_dim)),
                rew.value())

    def __len__(self):
        return self.info().episodes

    def __repr__(self):
        if self.closed:
            return "<lfd.Dataset closed>"
        i = self.info()
        return "<lfd.Dataset obs %d act %d, %d episodes, %d steps>" % (
            i.obs_dim, i.act_dim, i.episodes, i.steps)
