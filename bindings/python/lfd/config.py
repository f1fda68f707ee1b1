"""lfd.Config: key/value settings for envs and learners."""

from . import _native as N
from ._handle import Handle, new_handle
import ctypes


def _text(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


class Config(Handle):
    """Config(settings=None, **kwargs): settings may be a dict or a
    "key=value;key2=value2" string; values are converted with str() (bools
    as "true"/"false"). Unknown keys are reported by the object that uses
    the config (Env, Learner) as LFDError LFD_E_CONFIG."""

    _destroy_name = "lfd_config_destroy"
    _kind = "config"

    def __init__(self, settings=None, **kwargs):
        ptr = new_handle()
        N.check(N.lib.lfd_config_create(ctypes.byref(ptr)))
        super().__init__(ptr)
        if isinstance(settings, str):
            self.parse(settings)
        elif settings is not None:
            for key, value in dict(settings).items():
                self.set(key, value)
        for key, value in kwargs.items():
            self.set(key, value)

    def set(self, key, value):
        N.check(N.lib.lfd_config_set(self._h, N.encode(key, "key"),
                                     N.encode(_text(value), "value")))

    def get(self, key, default=None):
        """The value of key as a str, or default if it is not set."""
        value = N.get_string(N.lib.lfd_config_value, self._h, N.encode(key, "key"), absent_ok=True)
        return default if value is None else value

    def keys(self):
        """The keys set, in ascending byte order."""
        return N.list_strings(N.lib.lfd_config_key_at, self._h)

    def parse(self, text):
        """Sets every pair of "key=value;key2=value2" (all or nothing)."""
        N.check(N.lib.lfd_config_parse(self._h, N.encode(text, "text")))

    def __setitem__(self, key, value):
        self.set(key, value)

    def __getitem__(self, key):
        value = self.get(key)
        if value is None:
            raise KeyError(key)
        return value


class _ConfigArg:
    """A Config from whatever a caller passed (None, dict, str, Config),
    closed afterwards if it was made here."""

    def __init__(self, config):
        self._owned = None
        if config is None:
            self.handle = None
        elif isinstance(config, Config):
            self.handle = config._h
        else:
            self._owned = Config(config)
            self.handle = self._owned._h

    def __enter__(self):
        return self.handle

    def __exit__(self, *exc):
        if self._owned is not None:
            self._owned.close()
        return False
