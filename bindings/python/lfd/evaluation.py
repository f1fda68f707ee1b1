"""lfd.evaluate, lfd.record and lfd.boost: the rollout loops of the library."""

import ctypes

from . import _native as N
from ._progress import ProgressAdapter
from .dataset import Dataset
from .env import check_with_callbacks
from .info import EvalResult, _from_struct


def evaluate(policy, env, episodes=10, seed=0, progress=None):
    """Runs `episodes` deterministic episodes (episode i reset with seed+i)
    and returns an EvalResult (mean/std return, success rate, mean length).
    progress(p) as for Learner.train (units: episodes)."""
    out = N.EvalResultStruct()
    adapter = ProgressAdapter(progress)
    options = N.EvalOptionsStruct()
    N.check(N.lib.lfd_eval_options_init(ctypes.byref(options), ctypes.sizeof(options)))
    options.episodes = episodes
    options.seed = seed
    if progress is not None:
        options.progress = adapter.c_fn
    status = N.lib.lfd_eval(policy._h, env._h, ctypes.byref(options), ctypes.byref(out))
    adapter.reraise()
    check_with_callbacks(status, env)
    return _from_struct(EvalResult, out)


def record(env, dataset=None, *, episodes=10, seed=0, quality_level=0, noise=0.0,
           only_successful=False, max_attempts=0, policy=None, random_prob=0.0,
           progress=None):
    """Rolls out the env's scripted expert (or `policy`) with noise and
    appends the episodes to `dataset` (a new Dataset matching env if None).
    Returns the dataset. noise: box, Gaussian std as a fraction of half the
    action range; discrete, the probability of a random action. random_prob:
    the probability per step of a uniform random action instead (at 1 no
    policy or expert is needed)."""
    if dataset is None:
        dataset = Dataset.for_env(env)
    options = N.RecordOptionsStruct()
    N.check(N.lib.lfd_record_options_init(ctypes.byref(options), ctypes.sizeof(options)))
    options.episodes = episodes
    options.seed = seed
    options.quality_level = quality_level
    options.only_successful = 1 if only_successful else 0
    options.noise = noise
    options.max_attempts = max_attempts
    options.random_prob = random_prob
    adapter = ProgressAdapter(progress)
    status = N.lib.lfd_record(env._h, policy._h if policy is not None else None,
                              ctypes.byref(options), dataset._h, adapter.c_fn, None)
    adapter.reraise()
    check_with_callbacks(status, env)
    return dataset


_BOOST_BY = {"length": 0, "return": 1, "smoothness": 2, "none": 3}
_BOOST_SCOPE = {"key": 0, "global": 1}


def boost(dataset, policy, env, *, by="length", scope="key", episodes=0, seed=0, cell=0.05,
          progress=None):
    """IRPO's boosting operator (docs/learners/irpo.md): rolls `policy` (None:
    the env's scripted expert) out for `episodes` episodes (0 = as many as
    the dataset holds; episode i reset with seed+i) and lets each rollout
    replace the worst demonstration it competes with when it is better by
    `by` ("length": success, then shorter, then return; "return";
    "smoothness"; "none": always), within its goal or start (scope "key",
    cells of `cell`) or the whole dataset ("global"). Changes `dataset` in
    place (only when everything succeeded) and returns a dict with
    candidates, replaced, added and rejected. Experimental in the C API."""
    if by not in _BOOST_BY:
        raise ValueError("by must be one of %s, not %r" % (", ".join(_BOOST_BY), by))
    if scope not in _BOOST_SCOPE:
        raise ValueError("scope must be key or global, not %r" % (scope,))
    options = N.BoostOptionsStruct()
    options.by = _BOOST_BY[by]
    options.scope = _BOOST_SCOPE[scope]
    options.episodes = episodes
    options.seed = seed
    options.cell = cell
    out = N.BoostResultStruct()
    adapter = ProgressAdapter(progress)
    status = N.lib.lfd_dataset_boost(dataset._h, policy._h if policy is not None else None,
                                     env._h, ctypes.byref(options), ctypes.byref(out),
                                     adapter.c_fn, None)
    adapter.reraise()
    check_with_callbacks(status, env)
    return {"candidates": out.candidates, "replaced": out.replaced, "added": out.added,
            "rejected": out.rejected}
