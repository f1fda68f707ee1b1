"""lfd.Env: a built-in task from a spec, or a Python simulator by callbacks."""

import ctypes
import traceback

from . import _native as N
from ._arrays import FloatIn, FloatOut, copy_to_pointer, np
from ._handle import Handle, new_handle
from .config import _ConfigArg
from .info import EnvInfo, _from_struct


def check_with_callbacks(status, *envs):
    """check() for calls that may run Python env callbacks: a Python
    exception raised in one becomes the __cause__ of the LFDError."""
    error = None
    for env in envs:
        if env is not None and getattr(env, "_callback_error", None) is not None:
            error = error or env._callback_error
            env._callback_error = None
    if status == N.OK:
        return
    try:
        N.check(status)
    except N.LFDError as e:
        if error is None:
            raise
        e.message += " (Python callback raised %s: %s)" % (type(error).__name__, error)
        e.args = ("%s: %s" % (e.status_name, e.message),)
        raise e from error


def envs():
    """Specs of every task lfd can create: the built-in ones, then those of
    each adapter library found, e.g. ["builtin:point_reach", ...,
    "mujoco:hopper", ...]."""
    return N.list_strings(N.lib.lfd_env_spec_at)


def describe(spec):
    """The options of a task as one line: "key=default (a|b): meaning; ..."."""
    return N.get_string(N.lib.lfd_env_description, N.encode(spec, "spec"))


class Env(Handle):
    """Env(spec, config=None): e.g. Env("builtin:point_reach") or
    Env("builtin:mountain_car?actions=continuous"). config may be a Config,
    a dict or a "k=v;k2=v2" string. Env.from_callbacks wraps Python code."""

    _destroy_name = "lfd_env_destroy"
    _kind = "env"

    def __init__(self, spec=None, config=None, _ptr=None):
        if _ptr is None:
            if spec is None:
                N.fail(N.E_INVALID_ARGUMENT, "Env(spec) needs a spec such as builtin:point_reach")
            _ptr = new_handle()
            with _ConfigArg(config) as cfg:
                N.check(N.lib.lfd_env_create(N.encode(spec, "spec"), cfg, ctypes.byref(_ptr)))
        self._callbacks = None  # keeps a callback env's ctypes objects alive
        self._callback_error = None
        super().__init__(_ptr)
        self._cache_info()

    def _cache_info(self):
        info = self.info()
        self.obs_dim = info.obs_dim
        self.act_dim = info.act_dim
        self.discrete = info.action_kind == N.SPACE_DISCRETE
        self.n_actions = info.n_actions
        self.horizon = info.horizon
        self.state_dim = info.state_dim
        self.name = info.name

    @classmethod
    def from_callbacks(cls, obs_dim, act_dim, reset, step, *, n_actions=0, horizon=0,
                       action_low=None, action_high=None, name=None, get_state=None,
                       set_state=None, state_dim=0, clone=None):
        """An env whose dynamics are Python functions:

        reset(seed) -> obs (obs_dim values)
        step(act) -> (obs, reward, end_flags); act is a list/array of act_dim
            floats (for discrete: one float holding the index), end_flags a
            combination of lfd.END_* (0 while the episode goes on)
        get_state() -> state_dim values; set_state(state) -> obs (optional)

        n_actions > 0 makes the action space discrete (act_dim must be 1).
        clone() -> a new, independent instance of the same task, as a dict
            with "reset" and "step" (and optionally "get_state", "set_state",
            "close") of the signatures above (optional): online learners
            asked for num_envs > 1 make their copies of the env with it.
        A callback that raises makes the lfd call fail: the binding raises
        LFDError LFD_E_CALLBACK with the Python exception as __cause__.
        """
        self = cls.__new__(cls)
        self._ptr = None
        self._callback_error = None
        c_reset, c_step, c_get, c_set, c_destroy, c_clone = self._make_callbacks(
            obs_dim, act_dim, state_dim, reset, step, get_state, set_state, clone)
        table = N.EnvCallbacksStruct()
        table.obs_dim = obs_dim
        table.act_dim = act_dim
        table.action_kind = N.SPACE_DISCRETE if n_actions else N.SPACE_BOX
        table.n_actions = n_actions
        table.horizon = horizon
        table.state_dim = state_dim if (get_state and set_state) else 0
        low = FloatIn(action_low, act_dim, "action_low") if action_low is not None else None
        high = FloatIn(action_high, act_dim, "action_high") if action_high is not None else None
        table.action_low = low.ptr if low else None
        table.action_high = high.ptr if high else None
        name_bytes = N.encode(name, "name") if name is not None else None
        table.name = name_bytes
        table.reset = c_reset
        table.step = c_step
        table.get_state = c_get
        table.set_state = c_set
        table.destroy = c_destroy
        table.clone = c_clone
        # The library copies the table, but the functions must outlive the env
        # (and its copies, which a learner holding this object may still drive).
        self._callbacks = (table, c_reset, c_step, c_get, c_set, c_destroy, c_clone, low, high,
                           name_bytes)
        ptr = new_handle()
        N.check(N.lib.lfd_env_create_callbacks(ctypes.byref(table), None, ctypes.byref(ptr)))
        self._ptr = ptr
        self._cache_info()
        return self

    @classmethod
    def from_gym(cls, env_or_factory, num_envs=None, *, horizon=None, name=None):
        """A Python env with the Gymnasium API (reset(seed=...) -> (obs, info),
        step(a) -> (obs, reward, terminated, truncated, info), Box or
        Discrete spaces) as an lfd.Env, built on from_callbacks; with
        num_envs=N and a factory (a callable returning a new env), an
        lfd.gym.PyVecEnv of N independent lfd.Envs. See lfd.gym.from_gym and
        docs/python_gym.md."""
        from .gym import from_gym
        return from_gym(env_or_factory, num_envs, horizon=horizon, name=name)

    def _make_callbacks(self, obs_dim, act_dim, state_dim, reset, step, get_state, set_state,
                        clone=None):
        from ._arrays import copy_from_pointer

        # Instance 0 is this env; the copies made through clone are 1, 2, ...
        # and the C side passes each one's number back as `user`.
        instances = {0: {"reset": reset, "step": step, "get_state": get_state,
                         "set_state": set_state}}
        self._instances = instances
        next_id = [1]

        def of(user):
            return instances[user or 0]

        def guard(fn):
            def wrapped(*args):
                try:
                    fn(*args)
                    return 0
                except BaseException as e:  # a C frame must never see a Python exception
                    self._callback_error = e
                    self._callback_trace = traceback.format_exc()
                    return 1
            return wrapped

        def c_reset(seed, obs_out, user):
            copy_to_pointer(of(user)["reset"](seed), obs_out, obs_dim, "reset() result")

        def c_step(act, obs_out, reward_out, flags_out, user):
            result = of(user)["step"](copy_from_pointer(act, act_dim))
            if not isinstance(result, (tuple, list)) or len(result) != 3:
                raise TypeError("step() must return (obs, reward, end_flags)")
            obs, reward, flags = result
            copy_to_pointer(obs, obs_out, obs_dim, "step() observation")
            reward_out[0] = float(reward)
            flags_out[0] = int(flags)

        def c_get_state(state_out, user):
            copy_to_pointer(of(user)["get_state"](), state_out, state_dim, "get_state() result")

        def c_set_state(state, obs_out, user):
            obs = of(user)["set_state"](copy_from_pointer(state, state_dim))
            copy_to_pointer(obs, obs_out, obs_dim, "set_state() observation")

        def c_clone(user, user_out):
            inst = clone()
            if not isinstance(inst, dict) or not callable(inst.get("reset")) or \
                    not callable(inst.get("step")):
                raise TypeError("clone() must return a dict with callables 'reset' and 'step', "
                                "not %r" % (inst,))
            if with_state and not (callable(inst.get("get_state")) and
                                   callable(inst.get("set_state"))):
                raise TypeError("clone() of an env with get_state/set_state must return them too")
            k = next_id[0]
            next_id[0] += 1
            instances[k] = inst
            user_out[0] = k

        def c_destroy(user):
            inst = instances.pop(user, None) if user else None
            close = inst.get("close") if inst else None
            if close is not None:
                try:
                    close()
                except BaseException:  # destroy cannot fail; nothing may reach the C frame
                    pass

        with_state = get_state is not None and set_state is not None
        return (N.RESET_FN(guard(c_reset)), N.STEP_FN(guard(c_step)),
                N.GET_STATE_FN(guard(c_get_state)) if with_state else N.GET_STATE_FN(),
                N.SET_STATE_FN(guard(c_set_state)) if with_state else N.SET_STATE_FN(),
                N.DESTROY_FN(c_destroy),
                N.CLONE_FN(guard(c_clone)) if clone is not None else N.CLONE_FN())

    def _call(self, status):
        check_with_callbacks(status, self)

    def reset(self, seed=0):
        """Starts an episode; returns the first observation."""
        obs = FloatOut(self.obs_dim)
        self._call(N.lib.lfd_env_reset(self._h, seed, obs.ptr))
        return obs.value()

    def step(self, act):
        """Takes an action; returns (obs, reward, end_flags)."""
        if self.discrete and isinstance(act, int):
            act = [float(act)]
        a = FloatIn(act, self.act_dim, "act")
        obs = FloatOut(self.obs_dim)
        reward = ctypes.c_float()
        flags = ctypes.c_uint32()
        self._call(N.lib.lfd_env_step(self._h, a.ptr, obs.ptr, ctypes.byref(reward),
                                      ctypes.byref(flags)))
        return obs.value(), reward.value, flags.value

    def info(self):
        out = N.EnvInfoStruct()
        N.check(N.lib.lfd_env_info(self._h, ctypes.byref(out)))
        return _from_struct(EnvInfo, out)

    def action_bounds(self):
        """(low, high) of a box action space; LFD_E_UNSUPPORTED if discrete."""
        low, high = FloatOut(self.act_dim), FloatOut(self.act_dim)
        N.check(N.lib.lfd_env_action_bounds(self._h, low.ptr, high.ptr))
        return low.value(), high.value()

    def fields(self):
        """Named observation fields as (name, offset, size) tuples."""
        return N.list_fields(N.lib.lfd_env_field_at, self._h)

    def expert_act(self, obs):
        """The scripted expert's noise-free action for obs."""
        o = FloatIn(obs, self.obs_dim, "obs")
        act = FloatOut(self.act_dim)
        N.check(N.lib.lfd_env_expert_act(self._h, o.ptr, act.ptr))
        return act.value()

    def render(self, width=480, height=480, camera=None):
        """The current state drawn as an RGB image (lfd_env_render): a numpy
        uint8 array of shape (height, width, 3), rows from the top (without
        numpy: the same bytes as a bytes object). camera: None for the env's
        default view, or a camera of the env ("free" is MuJoCo's whole-model
        view). MuJoCo envs render (offscreen OpenGL, made on the first call;
        docs/envs/mujoco.md); others raise LFDError LFD_E_UNSUPPORTED, as
        does a machine where no OpenGL context can be made. width and height:
        1..RENDER_MAX_SIZE."""
        for value, what in ((width, "width"), (height, "height")):
            if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < 2**32:
                N.fail(N.E_INVALID_ARGUMENT, "%s must be an int in 1..%d, got %r" %
                       (what, N.RENDER_MAX_SIZE, value))
        cam = None if camera is None else N.encode(camera, "camera")
        if np is not None:
            out = np.empty((max(height, 1), max(width, 1), 3), dtype=np.uint8)
            ptr = out.ctypes.data_as(ctypes.POINTER(ctypes.c_uint8))
        else:
            out = (ctypes.c_uint8 * max(width * height * 3, 1))()
            ptr = ctypes.cast(out, ctypes.POINTER(ctypes.c_uint8))
        self._call(N.lib.lfd_env_render(self._h, width, height, cam, ptr))
        return out if np is not None else bytes(out)

    def get_state(self):
        state = FloatOut(self.state_dim, ctypes.c_double)
        self._call(N.lib.lfd_env_get_state(self._h, state.ptr))
        return state.value()

    def set_state(self, state):
        """Restores a state from get_state(); returns its observation."""
        s = FloatIn(state, self.state_dim, "state", ctype=ctypes.c_double)
        obs = FloatOut(self.obs_dim)
        self._call(N.lib.lfd_env_set_state(self._h, s.ptr, obs.ptr))
        return obs.value()

    def __repr__(self):
        if self.closed:
            return "<lfd.Env closed>"
        return "<lfd.Env %s obs %d act %d>" % (self.name, self.obs_dim, self.act_dim)


class VecEnv(Handle):
    """VecEnv(spec, num_envs, num_threads=0, config=None): num_envs copies of
    a task stepped together by a pool of threads (0 = one per core), with
    auto-reset. Results do not depend on num_threads."""

    _destroy_name = "lfd_vec_env_destroy"
    _kind = "vector env"

    def __init__(self, spec, num_envs, num_threads=0, config=None):
        ptr = new_handle()
        with _ConfigArg(config) as cfg:
            N.check(N.lib.lfd_vec_env_create(N.encode(spec, "spec"), cfg, num_envs, num_threads,
                                             ctypes.byref(ptr)))
        super().__init__(ptr)
        out = N.EnvInfoStruct()
        n = ctypes.c_uint32()
        N.check(N.lib.lfd_vec_env_info(self._h, ctypes.byref(out), ctypes.byref(n)))
        info = _from_struct(EnvInfo, out)
        self.num_envs = n.value
        self.obs_dim = info.obs_dim
        self.act_dim = info.act_dim
        self.name = info.name

    def reset(self, seed=0):
        """Starts every env; returns num_envs observations (rows)."""
        obs = FloatOut(self.num_envs * self.obs_dim)
        N.check(N.lib.lfd_vec_env_reset(self._h, seed, obs.ptr))
        return obs.value((self.num_envs, self.obs_dim))

    def step(self, actions):
        """actions: num_envs rows of act_dim. Returns (obs, rewards,
        end_flags, final_obs); rows of envs that ended hold the new episode's
        first observation in obs and the ended episode's last in final_obs."""
        n = self.num_envs
        a = FloatIn(actions, n * self.act_dim, "actions")
        obs, fin = FloatOut(n * self.obs_dim), FloatOut(n * self.obs_dim)
        rew = FloatOut(n)
        flags = (ctypes.c_uint32 * n)()
        N.check(N.lib.lfd_vec_env_step(self._h, a.ptr, obs.ptr, rew.ptr, flags, fin.ptr))
        shape = (n, self.obs_dim)
        return obs.value(shape), rew.value(), list(flags), fin.value(shape)

    def __repr__(self):
        if self.closed:
            return "<lfd.VecEnv closed>"
        return "<lfd.VecEnv %s x%d>" % (self.name, self.num_envs)
