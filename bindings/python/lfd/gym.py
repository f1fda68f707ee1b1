"""lfd.gym: lfd's envs with the Gymnasium API, and Gymnasium-API envs as lfd envs.

    env = lfd.gym.make("builtin:point_reach", horizon=100)
    obs, info = env.reset(seed=0)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

    envs = lfd.gym.make_vec("builtin:point_reach", num_envs=8)  # same-step autoreset

    lfd_env = lfd.Env.from_gym(my_gymnasium_env)            # one lfd.Env
    venv = lfd.Env.from_gym(make_my_env, num_envs=3)        # a PyVecEnv of 3 lfd.Envs

Spaces are gymnasium.spaces.Box / Discrete / MultiDiscrete when gymnasium can
be imported (and LFD_NO_GYMNASIUM is unset); otherwise this module's minimal
Box, Discrete and MultiDiscrete, which have the attributes and methods
Gymnasium code reads (shape, dtype, low, high, n, start, nvec, sample,
contains, seed, np_random). numpy is required here (as Gymnasium requires it),
but only when something of this module is used: `import lfd` works without
numpy. docs/python_gym.md has the space mapping, seeding and autoreset rules.
"""

import math
import os

from . import _native as N
from ._handle import ClosesOnExit
from .env import Env, VecEnv

try:
    import numpy as np
except ImportError:  # lfd works without numpy; lfd.gym does not
    np = None

__all__ = ["make", "make_vec", "from_gym", "GymEnv", "GymVecEnv", "PyVecEnv", "Box",
           "Discrete", "MultiDiscrete", "EnvSpec", "have_gymnasium", "episode_seed",
           "AUTORESET_MODE"]

# The value of metadata["autoreset_mode"] of GymVecEnv (gymnasium 1.1's
# AutoresetMode.SAME_STEP when gymnasium is importable).
AUTORESET_MODE = "SameStep"

_U64 = 1 << 64
_MASK64 = _U64 - 1


def _need_numpy():
    if np is None:
        raise ImportError("lfd.gym needs numpy (Gymnasium's spaces and observations are numpy "
                          "arrays); the rest of lfd works without it")


_gym_module = False  # False: not looked for yet; None: not importable


def _gymnasium():
    """The gymnasium module, or None (not importable, or LFD_NO_GYMNASIUM set).
    Imported on first use, so that `import lfd` does not pay for it."""
    global _gym_module
    if _gym_module is False:
        _gym_module = None
        if not os.environ.get("LFD_NO_GYMNASIUM"):
            try:
                import gymnasium
                import gymnasium.spaces  # noqa: F401
                _gym_module = gymnasium
            except Exception:  # absent or broken: the minimal spaces serve
                _gym_module = None
    return _gym_module


def have_gymnasium():
    """True when gymnasium is importable (and LFD_NO_GYMNASIUM is unset): then
    the envs of this module use gymnasium's spaces and base classes."""
    return _gymnasium() is not None


def _seeded_generator(seed=None):
    """(numpy Generator, seed) as gymnasium.utils.seeding.np_random makes
    them: PCG64 over SeedSequence(seed); seed None draws OS entropy."""
    _need_numpy()
    if seed is not None and (not isinstance(seed, (int, np.integer)) or isinstance(seed, bool)
                             or seed < 0):
        raise ValueError("seed must be a non-negative int or None, not %r" % (seed,))
    seq = np.random.SeedSequence(None if seed is None else int(seed))
    return np.random.Generator(np.random.PCG64(seq)), int(seq.entropy)


def _check_episode_seed(seed):
    if not isinstance(seed, (int, np.integer)) or isinstance(seed, bool) or not 0 <= seed < _U64:
        raise ValueError("seed must be an int in [0, 2**64) or None, not %r" % (seed,))
    return int(seed)


def _splitmix64(x):
    x = (x + 0x9E3779B97F4A7C15) & _MASK64
    z = x
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK64
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK64
    return z ^ (z >> 31)


def episode_seed(seed, index, episode):
    """The seed lfd's vector env resets env `index`'s `episode`-th episode
    (0, 1, ...) with after reset(seed) (sdk/env/vec_env.cc); PyVecEnv uses
    the same, so both give the same episodes."""
    mix = _splitmix64
    return mix(mix(mix(seed & _MASK64) ^ (index + 1)) ^ (episode & _MASK64))


# ---------------------------------------------------------------- spaces

class _Space:
    """What the minimal spaces share: a lazily seeded numpy Generator."""

    def __init__(self, shape, dtype, seed=None):
        _need_numpy()
        self._shape = tuple(shape)
        self.dtype = np.dtype(dtype)
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def shape(self):
        """The shape of an element, a tuple."""
        return self._shape

    @property
    def np_random(self):
        """The space's numpy Generator (seeded from OS entropy on first use
        unless seed() was called)."""
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Reseeds sample(); returns [the seed used] as gymnasium does."""
        self._np_random, used = _seeded_generator(seed)
        return [used]

    def __contains__(self, x):
        return self.contains(x)

    def __ne__(self, other):
        return not self == other


class Box(_Space):
    """Box(low, high, shape=None, dtype=numpy.float32, seed=None): the
    elements of `shape` with low <= x <= high, as gymnasium.spaces.Box. low
    and high are scalars or arrays (broadcast to shape); +-inf is unbounded.
    sample() draws uniform on bounded coordinates, normal on unbounded ones,
    shifted exponential on half-bounded ones (gymnasium's rule)."""

    def __init__(self, low, high, shape=None, dtype=None, seed=None):
        _need_numpy()
        dtype = np.dtype(np.float32 if dtype is None else dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        shape = tuple(int(s) for s in (shape if isinstance(shape, (tuple, list)) else (shape,)))
        super().__init__(shape, dtype, seed)
        self.low = np.full(shape, low, dtype=dtype) if np.isscalar(low) else \
            np.broadcast_to(np.asarray(low, dtype=dtype), shape).copy()
        self.high = np.full(shape, high, dtype=dtype) if np.isscalar(high) else \
            np.broadcast_to(np.asarray(high, dtype=dtype), shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low must not exceed high")
        self.bounded_below = np.isfinite(self.low) if dtype.kind == "f" else np.ones(shape, bool)
        self.bounded_above = np.isfinite(self.high) if dtype.kind == "f" else np.ones(shape, bool)

    def is_bounded(self, manner="both"):
        """Whether every coordinate is bounded: manner "both", "below" or
        "above"."""
        below, above = bool(np.all(self.bounded_below)), bool(np.all(self.bounded_above))
        if manner == "both":
            return below and above
        if manner == "below":
            return below
        if manner == "above":
            return above
        raise ValueError("manner must be 'both', 'below' or 'above', not %r" % (manner,))

    def sample(self, mask=None):
        """A random element (an array of shape and dtype)."""
        if mask is not None:
            raise ValueError("Box.sample takes no mask")
        rng = self.np_random
        high = self.high.astype(np.float64) + (1 if self.dtype.kind in "iu" else 0)
        low = self.low.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        unbounded = ~self.bounded_below & ~self.bounded_above
        upp = ~self.bounded_below & self.bounded_above
        low_only = self.bounded_below & ~self.bounded_above
        both = self.bounded_below & self.bounded_above
        out[unbounded] = rng.normal(size=unbounded[unbounded].shape)
        out[low_only] = rng.exponential(size=low_only[low_only].shape) + low[low_only]
        out[upp] = -rng.exponential(size=upp[upp].shape) + high[upp]
        out[both] = rng.uniform(low[both], high[both], size=both[both].shape)
        if self.dtype.kind in "iu":
            out = np.floor(out)
        return np.clip(out, low, self.high.astype(np.float64)).astype(self.dtype)

    def contains(self, x):
        """True when x has the shape, a dtype that casts safely to the
        space's, and lies within the bounds (gymnasium's test)."""
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (ValueError, TypeError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape
                    and np.all(x >= self.low) and np.all(x <= self.high))

    def _bound_repr(self, values):
        flat = values.reshape(-1)
        if flat.size and np.all(flat == flat[0]):
            return str(flat[0])
        return str(values)

    def __repr__(self):
        return "Box(%s, %s, %s, %s)" % (self._bound_repr(self.low), self._bound_repr(self.high),
                                        self.shape, self.dtype)

    def __eq__(self, other):
        return (isinstance(other, Box) and self.shape == other.shape
                and self.dtype == other.dtype and np.allclose(self.low, other.low)
                and np.allclose(self.high, other.high))

    __hash__ = None


class Discrete(_Space):
    """Discrete(n, seed=None, start=0): the integers start .. start+n-1, as
    gymnasium.spaces.Discrete (shape (), dtype int64)."""

    def __init__(self, n, seed=None, start=0):
        _need_numpy()
        if int(n) < 1:
            raise ValueError("Discrete: n must be positive, not %r" % (n,))
        super().__init__((), np.int64, seed)
        self.n = np.int64(n)
        self.start = np.int64(start)

    def sample(self, mask=None):
        """A random element, a numpy int64."""
        if mask is not None:
            raise ValueError("Discrete.sample takes no mask")
        return np.int64(self.start + self.np_random.integers(self.n))

    def contains(self, x):
        """True for an int (or numpy integer, or 0-d integer array) in range."""
        if isinstance(x, bool):
            return False
        if isinstance(x, (int, np.integer)):
            value = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and x.dtype.kind in "iu":
            value = int(x)
        else:
            return False
        return int(self.start) <= value < int(self.start) + int(self.n)

    def __repr__(self):
        if self.start != 0:
            return "Discrete(%d, start=%d)" % (self.n, self.start)
        return "Discrete(%d)" % self.n

    def __eq__(self, other):
        return isinstance(other, Discrete) and self.n == other.n and self.start == other.start

    __hash__ = None


class MultiDiscrete(_Space):
    """MultiDiscrete(nvec, dtype=numpy.int64, seed=None, start=None): arrays
    whose i-th value is in start[i] .. start[i]+nvec[i]-1, as
    gymnasium.spaces.MultiDiscrete; the batched space of a Discrete."""

    def __init__(self, nvec, dtype=np.int64 if np is not None else None, seed=None, start=None):
        _need_numpy()
        self.nvec = np.array(nvec, dtype=dtype, copy=True)
        self.start = (np.zeros(self.nvec.shape, dtype=dtype) if start is None
                      else np.array(start, dtype=dtype, copy=True))
        if self.start.shape != self.nvec.shape:
            raise ValueError("MultiDiscrete: start and nvec must have one shape")
        if np.any(self.nvec < 1):
            raise ValueError("MultiDiscrete: every nvec value must be positive")
        super().__init__(self.nvec.shape, dtype, seed)

    def sample(self, mask=None):
        """A random element, an array of shape and dtype."""
        if mask is not None:
            raise ValueError("MultiDiscrete.sample takes no mask")
        return (self.np_random.random(self.nvec.shape) * self.nvec).astype(self.dtype) + \
            self.start

    def contains(self, x):
        """True for an integer array of the shape with every value in range."""
        if isinstance(x, (list, tuple)):
            x = np.array(x)
        if not isinstance(x, np.ndarray) or x.shape != self.shape or x.dtype.kind not in "iu":
            return False
        return bool(np.all(x >= self.start) and np.all(x - self.start < self.nvec))

    def __repr__(self):
        if np.any(self.start != 0):
            return "MultiDiscrete(%s, start=%s)" % (self.nvec, self.start)
        return "MultiDiscrete(%s)" % (self.nvec,)

    def __eq__(self, other):
        return (isinstance(other, MultiDiscrete) and self.dtype == other.dtype
                and self.shape == other.shape and np.all(self.nvec == other.nvec)
                and np.all(self.start == other.start))

    __hash__ = None


def _spaces():
    """(Box, Discrete, MultiDiscrete) classes: gymnasium's or this module's."""
    gym = _gymnasium()
    if gym is not None:
        return gym.spaces.Box, gym.spaces.Discrete, gym.spaces.MultiDiscrete
    return Box, Discrete, MultiDiscrete


def _lfd_spaces(info, bounds):
    """(observation_space, action_space) of an lfd env from its EnvInfo and
    (low, high) action bounds (None for discrete)."""
    box, discrete, _ = _spaces()
    obs = box(-np.inf, np.inf, shape=(info.obs_dim,), dtype=np.float32)
    if info.action_kind == N.SPACE_DISCRETE:
        return obs, discrete(int(info.n_actions))
    low = np.asarray(bounds[0], dtype=np.float32).reshape(info.act_dim)
    high = np.asarray(bounds[1], dtype=np.float32).reshape(info.act_dim)
    return obs, box(low, high, shape=(info.act_dim,), dtype=np.float32)


def _batch_space(space, n):
    """The space of n stacked elements of `space` (gymnasium's batch_space
    for Box and Discrete)."""
    gym = _gymnasium()
    if gym is not None:
        from gymnasium.vector.utils import batch_space
        return batch_space(space, n)
    if isinstance(space, Box):
        return Box(np.tile(space.low[None], (n,) + (1,) * len(space.shape)),
                   np.tile(space.high[None], (n,) + (1,) * len(space.shape)),
                   dtype=space.dtype)
    return MultiDiscrete(np.full((n,), space.n, dtype=space.dtype), dtype=space.dtype,
                         start=np.full((n,), space.start, dtype=space.dtype))


class EnvSpec:
    """The part of gymnasium.envs.registration.EnvSpec that Gymnasium code
    reads: id (the lfd env's name with its options), entry_point ("lfd.gym:make"),
    max_episode_steps (the horizon, None if 0), kwargs (make's arguments, so
    entry_point(**kwargs) makes the same env), additional_wrappers, and the
    flags reward_threshold, nondeterministic, order_enforce,
    disable_env_checker, vector_entry_point, and make(**kwargs). Used when
    gymnasium is absent; with gymnasium, env.spec is gymnasium's EnvSpec where
    its id parser accepts the name."""

    def __init__(self, id, entry_point, max_episode_steps, kwargs, vector_entry_point=None):
        self.id = id
        self.entry_point = entry_point
        self.max_episode_steps = max_episode_steps
        self.kwargs = dict(kwargs)
        self.reward_threshold = None
        self.nondeterministic = False
        self.order_enforce = True
        self.disable_env_checker = False
        self.additional_wrappers = ()
        self.vector_entry_point = vector_entry_point
        self.namespace, self.name, self.version = None, id, None

    def make(self, **kwargs):
        """The env this spec describes, made again (kwargs override)."""
        args = dict(self.kwargs, **kwargs)
        if self.entry_point is None:
            return make_vec(**args)
        return make(**args)

    def __repr__(self):
        return "EnvSpec(id=%r, entry_point=%r, max_episode_steps=%r, kwargs=%r)" % (
            self.id, self.entry_point, self.max_episode_steps, self.kwargs)

    def __eq__(self, other):
        return isinstance(other, EnvSpec) and vars(self) == vars(other)

    __hash__ = None


def _make_spec(name, horizon, kwargs, vector):
    gym = _gymnasium()
    steps = horizon or None
    if gym is not None:
        try:
            from gymnasium.envs.registration import EnvSpec as GymEnvSpec
            if vector:
                return GymEnvSpec(id=name, entry_point=None, vector_entry_point="lfd.gym:make_vec",
                                  max_episode_steps=steps, kwargs=kwargs)
            return GymEnvSpec(id=name, entry_point="lfd.gym:make", max_episode_steps=steps,
                              kwargs=kwargs)
        except Exception:  # an id gymnasium's parser refuses ("?k=v"): ours
            pass
    if vector:
        return EnvSpec(name, None, steps, kwargs, vector_entry_point="lfd.gym:make_vec")
    return EnvSpec(name, "lfd.gym:make", steps, kwargs)


def _options_config(options, max_episode_steps):
    config = dict(options)
    if max_episode_steps is not None:
        if "horizon" in config:
            raise TypeError("give horizon or max_episode_steps, not both")
        config["horizon"] = int(max_episode_steps)
    return config


def _config_kwargs(config):
    """make()'s keyword arguments for a config given as a dict, str or Config."""
    if config is None:
        return {}
    if isinstance(config, dict):
        return dict(config)
    if isinstance(config, str):
        pairs = [p.split("=", 1) for p in config.split(";") if p]
        return {k: v for k, v in pairs}
    return {k: config[k] for k in config.keys()}


def _check_render_mode(render_mode):
    if render_mode not in (None, "rgb_array"):
        raise ValueError("lfd envs render only as rgb_array (render() returns the frame): "
                         "render_mode must be None or 'rgb_array', not %r" % (render_mode,))


def _check_vec_render_mode(render_mode):
    if render_mode is not None:
        raise ValueError("lfd's vector envs do not render: render_mode must be None, not %r "
                         "(lfd.gym.make(spec, render_mode='rgb_array') renders one env)" %
                         (render_mode,))


def _check_reset_options(options):
    if options:
        raise ValueError("lfd envs take no reset options (got %s); set env options in "
                         "lfd.gym.make(spec, key=value)" % ", ".join(sorted(map(str, options))))


def _flags_info(flags):
    return {"success": bool(flags & N.END_SUCCESS), "end_flags": int(flags)}


# ---------------------------------------------------------------- lfd -> Gymnasium

class GymEnv(ClosesOnExit):
    """An lfd env with the Gymnasium API; made by lfd.gym.make(spec, **options).

    Attributes: observation_space (Box(-inf, inf, (obs_dim,), float32)),
    action_space (Box of the action bounds, float32, or Discrete(n_actions)),
    metadata, render_mode (None or "rgb_array", set at make), spec
    (EnvSpec-like: id, max_episode_steps, kwargs), unwrapped (self),
    np_random, lfd_env (the lfd.Env underneath, for lfd.record /
    lfd.evaluate / Learner.set_env). A subclass of gymnasium.Env when
    gymnasium is importable.
    """

    metadata = {"render_modes": ["rgb_array"]}
    render_mode = None

    def __init__(self, spec, config=None, *, render_mode=None, render_width=480,
                 render_height=480, render_camera=None, _make_kwargs=None):
        _need_numpy()
        _check_render_mode(render_mode)
        self.lfd_env = Env(spec, config)
        self.closed = False
        self.render_mode = render_mode
        self._render_args = (render_width, render_height, render_camera)
        if render_mode is not None:
            # Fails here, not at the first render(), for an env that cannot
            # render (LFD_E_UNSUPPORTED), a bad size or an unknown camera.
            try:
                self.lfd_env.render(*self._render_args)
            except BaseException:
                self.lfd_env.close()
                raise
        info = self.lfd_env.info()
        bounds = None if self.lfd_env.discrete else self.lfd_env.action_bounds()
        self.observation_space, self.action_space = _lfd_spaces(info, bounds)
        kwargs = {"spec": spec}
        kwargs.update(_make_kwargs if _make_kwargs is not None else _config_kwargs(config))
        if _make_kwargs is None and render_mode is not None:
            kwargs.update(render_mode=render_mode, render_width=render_width,
                          render_height=render_height, render_camera=render_camera)
        self.spec = _make_spec(self.lfd_env.name, self.lfd_env.horizon, kwargs, vector=False)
        self._np_random = None
        self._np_random_seed = None
        self._discrete = self.lfd_env.discrete

    @property
    def unwrapped(self):
        """The base env: this one."""
        return self

    @property
    def np_random(self):
        """The Generator episode seeds are drawn from by reset() without a
        seed; seeded by reset(seed=s), else from OS entropy on first use."""
        if self._np_random is None:
            self._np_random, self._np_random_seed = _seeded_generator()
        return self._np_random

    @np_random.setter
    def np_random(self, value):
        self._np_random = value
        self._np_random_seed = -1

    @property
    def np_random_seed(self):
        """The seed of np_random (-1 if np_random was set directly)."""
        if self._np_random_seed is None:
            self._np_random, self._np_random_seed = _seeded_generator()
        return self._np_random_seed

    def _reset_seed(self, seed):
        """The lfd seed of a reset: `seed` itself, np_random reseeded from it;
        or, for None, one drawn from np_random."""
        if seed is None:
            return int(self.np_random.integers(0, _U64, dtype=np.uint64))
        seed = _check_episode_seed(seed)
        self._np_random, self._np_random_seed = _seeded_generator(seed)
        return seed

    def reset(self, *, seed=None, options=None):
        """Starts an episode; returns (obs, info). reset(seed=s) resets the
        lfd env with seed s exactly (as lfd.Env.reset(s)) and reseeds
        np_random from s; reset() draws the episode seed from np_random, so
        resets after a seeded one continue a deterministic sequence. info
        holds "episode_seed". options must be empty (set env options at
        make)."""
        _check_reset_options(options)
        episode = self._reset_seed(seed)
        obs = self.lfd_env.reset(episode)
        return np.asarray(obs, dtype=np.float32), {"episode_seed": episode}

    def _action(self, action):
        if self._discrete:
            if isinstance(action, np.ndarray) and action.size == 1:
                action = action.reshape(()).item()
            if isinstance(action, bool) or not isinstance(action, (int, np.integer)):
                raise TypeError("action of a Discrete env must be an int, not %r" % (action,))
            return [float(action)]
        return np.asarray(action, dtype=np.float32)

    def step(self, action):
        """Takes an action; returns (obs, reward, terminated, truncated,
        info): obs a float32 array, reward a float, terminated / truncated
        bools from lfd's END_TERMINATED / END_TRUNCATED flags (the horizon
        truncates), info {"success": bool, "end_flags": the lfd.END_* flags}.
        Box actions outside the bounds are clipped by lfd. step() before
        reset() or after the episode ended raises lfd.LFDError LFD_E_STATE."""
        obs, reward, flags = self.lfd_env.step(self._action(action))
        return (np.asarray(obs, dtype=np.float32), float(reward),
                bool(flags & N.END_TERMINATED), bool(flags & N.END_TRUNCATED),
                _flags_info(flags))

    def render(self):
        """With render_mode "rgb_array": the current state as a uint8 array
        (render_height, render_width, 3), as lfd.Env.render draws it; with
        render_mode None: None (as Gymnasium's envs without a render mode)."""
        if self.render_mode is None:
            return None
        return self.lfd_env.render(*self._render_args)

    def close(self):
        """Destroys the lfd env. Calling it again does nothing."""
        if not self.closed:
            self.closed = True
            self.lfd_env.close()

    def get_wrapper_attr(self, name):
        """getattr(self, name), as gymnasium.Env.get_wrapper_attr."""
        return getattr(self, name)

    def has_wrapper_attr(self, name):
        """hasattr(self, name), as gymnasium.Env.has_wrapper_attr."""
        return hasattr(self, name)

    def set_wrapper_attr(self, name, value, *, force=True):
        """setattr(self, name, value), as gymnasium.Env.set_wrapper_attr."""
        setattr(self, name, value)

    def __str__(self):
        return "<GymEnv<%s>>" % self.spec.id

    def __repr__(self):
        return str(self)


class GymVecEnv(ClosesOnExit):
    """num_envs copies of an lfd env with Gymnasium's vector API over
    lfd.VecEnv (stepped by a pool of threads); made by lfd.gym.make_vec.

    Autoreset is gymnasium 1.1's same-step mode (metadata["autoreset_mode"]):
    an env whose episode ends in step() is reset in that same call; its row
    of obs is the new episode's first observation, and the ended episode's
    last observation is in infos["final_obs"] (mask infos["_final_obs"]),
    its info in infos["final_info"]. Attributes: num_envs,
    single_observation_space, single_action_space, observation_space and
    action_space (batched: Box (num_envs, dim) or MultiDiscrete), metadata,
    render_mode (None), spec, unwrapped, np_random, closed, lfd_vec_env.
    A subclass of gymnasium.vector.VectorEnv when gymnasium is importable.
    """

    metadata = {"render_modes": [], "autoreset_mode": AUTORESET_MODE}
    render_mode = None

    def __init__(self, spec, num_envs, config=None, num_threads=0, *, _make_kwargs=None):
        _need_numpy()
        # A single env tells the spaces (the vector env has no bounds call)
        # and checks the spec and options before threads start.
        with Env(spec, config) as probe:
            info = probe.info()
            bounds = None if probe.discrete else probe.action_bounds()
            self._discrete = probe.discrete
            horizon = probe.horizon
            name = probe.name
        self.lfd_vec_env = VecEnv(spec, num_envs, num_threads, config)
        self.closed = False
        self.num_envs = self.lfd_vec_env.num_envs
        self.single_observation_space, self.single_action_space = _lfd_spaces(info, bounds)
        self.observation_space = _batch_space(self.single_observation_space, self.num_envs)
        self.action_space = _batch_space(self.single_action_space, self.num_envs)
        gym = _gymnasium()
        mode = AUTORESET_MODE
        if gym is not None:
            try:
                mode = gym.vector.AutoresetMode.SAME_STEP
            except AttributeError:  # gymnasium < 1.1 names no modes
                pass
        self.metadata = {"render_modes": [], "autoreset_mode": mode}
        kwargs = {"spec": spec, "num_envs": num_envs}
        kwargs.update(_make_kwargs if _make_kwargs is not None else _config_kwargs(config))
        self.spec = _make_spec(name, horizon, kwargs, vector=True)
        self._np_random = None
        self._np_random_seed = None
        self._obs_dim = info.obs_dim
        self._act_dim = info.act_dim

    @property
    def unwrapped(self):
        """The base vector env: this one."""
        return self

    np_random = GymEnv.np_random
    np_random_seed = GymEnv.np_random_seed
    _reset_seed = GymEnv._reset_seed

    def reset(self, *, seed=None, options=None):
        """Resets every env; returns (obs (num_envs, obs_dim) float32, {}).
        seed: an int (lfd.VecEnv.reset(seed): env i's k-th episode is seeded
        with lfd.gym.episode_seed(seed, i, k)) or None (drawn from
        np_random). A list of per-env seeds is refused: lfd's vector env
        derives them all from one."""
        _check_reset_options(options)
        if isinstance(seed, (list, tuple)) or (np is not None and isinstance(seed, np.ndarray)):
            raise TypeError("lfd's vector env derives every env's seeds from one: pass an int "
                            "seed, not a sequence")
        top = self._reset_seed(seed)
        obs = self.lfd_vec_env.reset(top)
        return np.asarray(obs, dtype=np.float32).reshape(self.num_envs, self._obs_dim), {}

    def step(self, actions):
        """Steps every env with one action each (rows of act_dim, or num_envs
        ints for discrete); returns (obs, rewards float64, terminations,
        truncations, infos). infos["success"] and infos["end_flags"] (with
        all-true masks "_success", "_end_flags") describe the step just
        taken, also for envs that ended and were reset; for those,
        infos["final_obs"] and infos["final_info"] hold the ended episode's
        last observation and info (masks "_final_obs", "_final_info")."""
        n = self.num_envs
        if self._discrete:
            acts = np.asarray(actions)
            if acts.dtype.kind not in "iu" or acts.size != n:
                raise TypeError("actions of a Discrete vector env must be %d ints, got %r" %
                                (n, actions))
            acts = acts.reshape(n, 1).astype(np.float32)
        else:
            acts = np.asarray(actions, dtype=np.float32)
        obs, rewards, flags, final_obs = self.lfd_vec_env.step(acts)
        obs = np.asarray(obs, dtype=np.float32).reshape(n, self._obs_dim)
        flags = np.asarray(flags, dtype=np.uint32)
        terminated = (flags & N.END_TERMINATED) != 0
        truncated = (flags & N.END_TRUNCATED) != 0
        success = (flags & N.END_SUCCESS) != 0
        ones = np.ones(n, dtype=np.bool_)
        infos = {"success": success, "_success": ones, "end_flags": flags,
                 "_end_flags": ones.copy()}
        ended = terminated | truncated
        if ended.any():
            fin = np.zeros((n, self._obs_dim), dtype=np.float32)
            fin[ended] = np.asarray(final_obs, dtype=np.float32).reshape(n, self._obs_dim)[ended]
            infos["final_obs"], infos["_final_obs"] = fin, ended.copy()
            infos["final_info"] = {"success": success & ended, "_success": ended.copy(),
                                   "end_flags": np.where(ended, flags, 0).astype(np.uint32),
                                   "_end_flags": ended.copy()}
            infos["_final_info"] = ended.copy()
        return (obs, np.asarray(rewards, dtype=np.float64).reshape(n), terminated, truncated,
                infos)

    def render(self):
        """None: lfd envs do not render."""
        return None

    def close(self, **kwargs):
        """Destroys the vector env. Calling it again does nothing."""
        if not self.closed:
            self.closed = True
            self.lfd_vec_env.close()

    def close_extras(self, **kwargs):
        """Nothing beyond close() (gymnasium's VectorEnv hook)."""

    def __repr__(self):
        return "GymVecEnv(%s, num_envs=%d)" % (self.spec.id, self.num_envs)


_classes = {}


def _env_class(cls):
    """cls, or with gymnasium importable, cls mixed with gymnasium.Env /
    gymnasium.vector.VectorEnv so that gymnasium's wrappers accept it (their
    constructors check isinstance)."""
    gym = _gymnasium()
    if gym is None:
        return cls
    if cls not in _classes:
        base = gym.Env if cls is GymEnv else gym.vector.VectorEnv
        _classes[cls] = type(cls.__name__, (cls, base), {"__doc__": cls.__doc__,
                                                          "__module__": __name__})
    return _classes[cls]


def make(spec, *, render_mode=None, render_width=480, render_height=480, render_camera=None,
         max_episode_steps=None, **options):
    """An lfd env with the Gymnasium API (a GymEnv). spec: an lfd task such
    as "builtin:point_reach" or "mujoco:hopper" (lfd.envs() lists them);
    options: the task's options (lfd.describe(spec) lists them), e.g.
    make("builtin:mountain_car", actions="continuous", horizon=300);
    max_episode_steps sets the "horizon" option. An unknown option raises
    lfd.LFDError LFD_E_CONFIG naming the valid ones.
    render_mode: None, or "rgb_array": render() returns the current frame,
    a uint8 array (render_height, render_width, 3), drawn from
    render_camera (None: the env's default view). (Gymnasium's MuJoCo envs
    call these width, height and camera_name; here those names would be
    task options, e.g. inverted_double_pendulum's height.) Only MuJoCo envs
    render: for others, or without a GL context, make raises LFDError
    LFD_E_UNSUPPORTED."""
    _need_numpy()
    _check_render_mode(render_mode)
    kwargs = dict(options)
    if max_episode_steps is not None:
        kwargs["max_episode_steps"] = max_episode_steps
    render = {}
    if render_mode is not None:
        render = {"render_mode": render_mode, "render_width": render_width,
                  "render_height": render_height, "render_camera": render_camera}
        kwargs.update(render)
    env = _env_class(GymEnv).__new__(_env_class(GymEnv))
    GymEnv.__init__(env, spec, _options_config(options, max_episode_steps) or None,
                    _make_kwargs=kwargs, **render)
    return env


def make_vec(spec, num_envs=1, *, num_threads=0, autoreset_mode=None, render_mode=None,
             max_episode_steps=None, **options):
    """num_envs copies of an lfd env with Gymnasium's vector API (a
    GymVecEnv over lfd.VecEnv), options as for make. num_threads: lfd's
    stepping threads (0 = one per core; results do not depend on it).
    autoreset_mode: None or same-step (gymnasium's AutoresetMode.SAME_STEP or
    "SameStep"), the only mode lfd's vector env has (it resets an ended env
    inside the step); next-step and disabled raise ValueError."""
    _need_numpy()
    _check_vec_render_mode(render_mode)
    if autoreset_mode is not None and getattr(autoreset_mode, "value", autoreset_mode) != \
            AUTORESET_MODE:
        raise ValueError("lfd's vector env resets an ended env inside the same step: "
                         "autoreset_mode must be SAME_STEP, not %r" % (autoreset_mode,))
    kwargs = dict(options)
    if max_episode_steps is not None:
        kwargs["max_episode_steps"] = max_episode_steps
    if num_threads:
        kwargs["num_threads"] = num_threads
    cls = _env_class(GymVecEnv)
    env = cls.__new__(cls)
    GymVecEnv.__init__(env, spec, num_envs, _options_config(options, max_episode_steps) or None,
                       num_threads, _make_kwargs=kwargs)
    return env


# ---------------------------------------------------------------- Gymnasium -> lfd

class _FromGymEnv(Env):
    """An lfd.Env over a Python Gymnasium-API env (lfd.Env.from_gym): close()
    also closes the Python env (attribute gym_env)."""

    gym_env = None

    def close(self):
        super().close()
        genv, self.gym_env = self.gym_env, None
        if genv is not None and hasattr(genv, "close"):
            genv.close()

    def __repr__(self):
        if self.closed:
            return "<lfd.Env closed>"
        return "<lfd.Env %s obs %d act %d (from gym)>" % (self.name, self.obs_dim, self.act_dim)


def _space_kind(space, what):
    """"box" or "discrete" for a Gymnasium-style space, TypeError otherwise."""
    shape = getattr(space, "shape", None)
    if hasattr(space, "low") and hasattr(space, "high") and shape is not None and \
            len(tuple(shape)) >= 1:
        return "box"
    if hasattr(space, "n") and (shape is None or tuple(shape) == ()) and \
            not hasattr(space, "nvec"):
        return "discrete"
    raise TypeError("%s %r is neither a Box (shape, low, high) nor a Discrete (n); flatten it "
                    "first (e.g. gymnasium.wrappers.FlattenObservation)" % (what, space))


def _is_env(obj):
    return not isinstance(obj, type) and hasattr(obj, "reset") and hasattr(obj, "step")


def _gym_shape(genv):
    """What lfd needs of a Gymnasium-style env's spaces (a dict)."""
    obs_space = genv.observation_space
    act_space = genv.action_space
    obs_kind = _space_kind(obs_space, "observation_space")
    act_kind = _space_kind(act_space, "action_space")
    shape = {"obs_dim": int(np.prod(obs_space.shape)) if obs_kind == "box" else 1,
             "act_kind": act_kind}
    if act_kind == "box":
        shape["act_shape"] = tuple(act_space.shape)
        shape["act_dtype"] = np.dtype(getattr(act_space, "dtype", np.float32) or np.float32)
        shape["act_dim"] = int(np.prod(shape["act_shape"]))
        shape["low"] = np.asarray(act_space.low, dtype=np.float64).reshape(-1)
        shape["high"] = np.asarray(act_space.high, dtype=np.float64).reshape(-1)
        shape["n_actions"], shape["start"] = 0, 0
    else:
        shape["act_dim"], shape["n_actions"] = 1, int(act_space.n)
        shape["start"] = int(getattr(act_space, "start", 0))
    return shape


def _gym_instance(genv, shape):
    """The reset/step/close callables lfd drives one Python env through."""
    act_kind = shape["act_kind"]

    def reset(seed):
        result = genv.reset(seed=int(seed))
        if not isinstance(result, tuple) or len(result) != 2:
            raise TypeError("reset() of %r must return (obs, info), as Gymnasium's API does" %
                            (genv,))
        return np.asarray(result[0], dtype=np.float32).reshape(-1)

    def step(act):
        if act_kind == "box":
            action = np.asarray(act, dtype=shape["act_dtype"]).reshape(shape["act_shape"])
        else:
            action = shape["start"] + int(act[0])
        result = genv.step(action)
        if not isinstance(result, tuple) or len(result) != 5:
            raise TypeError("step() of %r must return (obs, reward, terminated, truncated, "
                            "info), as Gymnasium's API does" % (genv,))
        obs, reward, terminated, truncated, info = result
        flags = (N.END_TERMINATED if terminated else 0) | (N.END_TRUNCATED if truncated else 0)
        # lfd's success flag ends an episode, so only the last step's counts.
        if flags and isinstance(info, dict) and (info.get("success") or info.get("is_success")):
            flags |= N.END_SUCCESS
        return np.asarray(obs, dtype=np.float32).reshape(-1), float(reward), flags

    def close():
        if hasattr(genv, "close"):
            genv.close()

    return {"reset": reset, "step": step, "close": close}


def _wrap_gym(genv, horizon=None, name=None, factory=None):
    shape = _gym_shape(genv)
    spec = getattr(genv, "spec", None)
    if horizon is None:
        horizon = getattr(spec, "max_episode_steps", None) or 0
    if name is None:
        name = "python:" + str(getattr(spec, "id", None) or type(genv).__name__)
    bounded = False
    if shape["act_kind"] == "box":
        # lfd's callback table takes finite bounds for every coordinate or none.
        bounded = bool(np.all(np.isfinite(shape["low"])) and np.all(np.isfinite(shape["high"])))
    inst = _gym_instance(genv, shape)

    clone = None
    if factory is not None:
        def clone():
            # A learner's copy (num_envs > 1): a new Python env from the factory,
            # which must have the same spaces.
            copy = _call_factory(factory)
            other = _gym_shape(copy)
            same = all(np.array_equal(other[k], shape[k]) if isinstance(shape[k], np.ndarray)
                       else other[k] == shape[k] for k in shape)
            if not same:
                if hasattr(copy, "close"):
                    copy.close()
                raise ValueError("the factory made an env whose spaces differ from the first one's")
            return _gym_instance(copy, other)

    env = _FromGymEnv.from_callbacks(
        shape["obs_dim"], shape["act_dim"], inst["reset"], inst["step"],
        n_actions=shape["n_actions"], horizon=int(horizon),
        action_low=shape["low"].astype(np.float32) if bounded else None,
        action_high=shape["high"].astype(np.float32) if bounded else None, name=name,
        clone=clone)
    env.gym_env = genv
    return env


def from_gym(env_or_factory, num_envs=None, *, horizon=None, name=None):
    """Wraps a Python env with the Gymnasium API (reset(seed=...) -> (obs,
    info); step(a) -> (obs, reward, terminated, truncated, info);
    observation_space / action_space Box (shape, low, high) or Discrete (n))
    as lfd envs, for lfd.record, lfd.evaluate, lfd.boost and learners.

    num_envs None: env_or_factory is an env, or a factory called once;
    returns one lfd.Env. Made from a factory, that env can copy itself: an
    online learner configured with num_envs = N calls the factory for each
    of its N - 1 copies (lfd_env_callbacks.clone). num_envs N >= 1:
    env_or_factory must be a factory (a callable returning a new env, e.g.
    a class or lambda: gym.make(id)); returns a PyVecEnv of N independent
    lfd.Envs, one per call, for recording and evaluation.

    Observations are flattened to float32 (a Discrete observation is one
    float, its value); a Box action space becomes lfd box actions of its
    flattened size (bounds passed to lfd only when all are finite), a
    Discrete(n, start) one lfd's n discrete actions (index i -> start + i).
    end flags: terminated -> END_TERMINATED, truncated -> END_TRUNCATED, and
    END_SUCCESS on the last step when its info has a true "success" or
    "is_success". horizon: lfd's step limit (default: env.spec.max_episode_
    steps, else none); name: the lfd env name (default "python:" + the
    spec id or class name). lfd calls reset(seed=s) with lfd's episode seed.
    An exception raised in the Python env makes the lfd call raise
    lfd.LFDError LFD_E_CALLBACK with the exception as __cause__. The lfd
    env owns the Python env: close() closes both.
    """
    _need_numpy()
    if num_envs is None:
        if _is_env(env_or_factory):
            return _wrap_gym(env_or_factory, horizon, name)
        # Made by a factory: the env can copy itself (learners' num_envs > 1).
        return _wrap_gym(_call_factory(env_or_factory), horizon, name, factory=env_or_factory)
    if isinstance(num_envs, bool) or not isinstance(num_envs, int) or num_envs < 1:
        raise ValueError("num_envs must be a positive int, not %r" % (num_envs,))
    if _is_env(env_or_factory):
        raise TypeError("num_envs=%d needs a factory (a callable returning a new env), not an "
                        "env instance: one Python env cannot be stepped as several" % num_envs)
    envs = []
    try:
        for _ in range(num_envs):
            envs.append(_wrap_gym(_call_factory(env_or_factory), horizon, name))
        return PyVecEnv(envs)
    except BaseException:
        for e in envs:
            e.close()
        raise


def _call_factory(factory):
    if not callable(factory):
        raise TypeError("from_gym takes a Gymnasium-API env or a callable making one, not %r" %
                        (factory,))
    genv = factory()
    if not _is_env(genv):
        raise TypeError("the factory returned %r, which has no reset/step" % (genv,))
    return genv


class PyVecEnv(ClosesOnExit):
    """lfd.VecEnv's interface over several lfd.Envs made by lfd.Env.from_gym
    (Python envs, stepped in turn on the calling thread): reset(seed) ->
    (num_envs, obs_dim) rows; step(actions) -> (obs, rewards, end_flags,
    final_obs) with auto-reset, and env i's k-th episode seeded with
    lfd.gym.episode_seed(seed, i, k), exactly as lfd.VecEnv. It is also a
    list of its lfd.Envs (len, [i], iteration) for lfd.record, lfd.evaluate
    and Learner.set_env; they are independent (separate Python envs).
    Attributes: num_envs, obs_dim, act_dim, discrete, n_actions, horizon,
    name, envs. close() closes every env (and its Python env)."""

    def __init__(self, envs):
        envs = list(envs)
        if not envs:
            raise ValueError("PyVecEnv needs at least one env")
        first = envs[0]
        for i, e in enumerate(envs[1:], 1):
            if (e.obs_dim, e.act_dim, e.discrete, e.n_actions) != \
                    (first.obs_dim, first.act_dim, first.discrete, first.n_actions):
                raise N.LFDError(N.E_DIMENSION, "LFD_E_DIMENSION",
                                 "env %d (%s) has other spaces than env 0 (%s)" %
                                 (i, e.name, first.name))
        self.envs = envs
        self.num_envs = len(envs)
        self.obs_dim, self.act_dim = first.obs_dim, first.act_dim
        self.discrete, self.n_actions = first.discrete, first.n_actions
        self.horizon, self.name = first.horizon, first.name
        self._seed = None
        self._episodes = [0] * self.num_envs

    def __len__(self):
        return self.num_envs

    def __getitem__(self, i):
        return self.envs[i]

    def __iter__(self):
        return iter(self.envs)

    @property
    def closed(self):
        """True once close() was called."""
        return all(e.closed for e in self.envs)

    def reset(self, seed=0):
        """Starts every env (env i with episode_seed(seed, i, 0)); returns
        num_envs observation rows."""
        self._seed = None
        rows = []
        for i, env in enumerate(self.envs):
            rows.append(np.asarray(env.reset(episode_seed(seed, i, 0)), dtype=np.float32))
            self._episodes[i] = 1
        self._seed = seed
        return np.stack(rows)

    def step(self, actions):
        """actions: num_envs rows of act_dim (discrete: num_envs indices).
        Returns (obs, rewards, end_flags, final_obs) as lfd.VecEnv.step: rows
        of envs that ended hold the new episode's first observation in obs and
        the ended one's last in final_obs (other rows of final_obs are 0).
        Every action is checked before any env steps. After a failed step
        (e.g. LFD_E_CALLBACK) the vector env must be reset."""
        if self._seed is None:
            N.fail(N.E_STATE, "vector env of '%s' must be reset before step" % self.name)
        n = self.num_envs
        acts = np.asarray(actions, dtype=np.float32)
        if acts.size != n * self.act_dim:
            N.fail(N.E_DIMENSION, "actions has %d values, expected %d" %
                   (acts.size, n * self.act_dim))
        acts = acts.reshape(n, self.act_dim)
        for i in range(n):
            if not np.all(np.isfinite(acts[i])):
                N.fail(N.E_NUMERIC, "env %d of the vector env: act has a non-finite value" % i)
            if self.discrete and not (0 <= acts[i, 0] < self.n_actions and
                                      acts[i, 0] == math.floor(acts[i, 0])):
                N.fail(N.E_INVALID_ARGUMENT, "env %d of the vector env: act %r is not an index "
                       "0..%d" % (i, float(acts[i, 0]), self.n_actions - 1))
        obs = np.zeros((n, self.obs_dim), dtype=np.float32)
        final = np.zeros((n, self.obs_dim), dtype=np.float32)
        rewards = np.zeros(n, dtype=np.float32)
        flags = [0] * n
        seed, self._seed = self._seed, None  # set again only if every env stepped
        for i, env in enumerate(self.envs):
            o, r, f = env.step(acts[i])
            rewards[i], flags[i] = r, f
            if f & (N.END_TERMINATED | N.END_TRUNCATED):
                final[i] = o
                o = env.reset(episode_seed(seed, i, self._episodes[i]))
                self._episodes[i] += 1
            obs[i] = o
        self._seed = seed
        return obs, rewards, flags, final

    def close(self):
        """Closes every env and its Python env."""
        for env in self.envs:
            env.close()

    def __repr__(self):
        return "<lfd.gym.PyVecEnv %s x%d>" % (self.name, self.num_envs)
