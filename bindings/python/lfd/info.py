"""Plain-data results: the info structs of lfd.h as dataclasses."""

from dataclasses import dataclass, fields


def _from_struct(cls, struct):
    values = {}
    for f in fields(cls):
        v = getattr(struct, f.name)
        values[f.name] = v.decode("utf-8", "replace") if isinstance(v, bytes) else v
    return cls(**values)


@dataclass
class DatasetInfo:
    obs_dim: int
    act_dim: int
    action_kind: int  # lfd.SPACE_BOX or lfd.SPACE_DISCRETE
    n_actions: int
    num_levels: int
    episodes: int
    steps: int
    num_fields: int
    open_episode: int
    mean_return: float
    success_rate: float


@dataclass
class LevelInfo:
    level: int
    episodes: int
    steps: int
    mean_return: float
    std_return: float
    success_rate: float
    mean_length: float


@dataclass
class EpisodeInfo:
    quality_level: int
    steps: int
    end_flags: int
    episode_return: float


@dataclass
class EnvInfo:
    obs_dim: int
    act_dim: int
    action_kind: int
    n_actions: int
    horizon: int
    has_bounds: int
    has_expert: int
    state_dim: int
    num_fields: int
    name: str


@dataclass
class PolicyInfo:
    obs_dim: int
    act_dim: int
    action_kind: int
    n_actions: int
    act_kind: int  # lfd.ACT_MEAN, ACT_ARGMAX or ACT_PROCEDURE
    num_networks: int
    num_parameters: int
    algorithm: str


@dataclass
class TrainReport:
    finished: int
    iteration: int
    steps: int
    loss: float
    validation_loss: float
    train_return: float
    elapsed_seconds: float


@dataclass
class EvalResult:
    episodes: int
    mean_return: float
    std_return: float
    success_rate: float
    mean_length: float


@dataclass
class Progress:
    """What a progress callback receives."""
    done: int
    total: int
    elapsed_seconds: float
    loss: float
    value: float
    phase: str
    stage: str = ""       # the learner's stage ("bc", "rl 2/3", ...), "" if one
    loss_name: str = ""   # what loss is ("critic loss", ...), "" when loss is NaN
    value_name: str = ""  # what value is ("validation loss", "training return", ...)
