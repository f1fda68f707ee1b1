"""The one exception type of the package."""


class LFDError(Exception):
    """A failed lfd call (or an argument the binding refused before calling).

    Attributes: status (int, an LFD_E_* code), status_name ("LFD_E_DIMENSION"),
    message (the library's lfd_last_error() text, or the binding's own).
    """

    def __init__(self, status, status_name, message):
        super().__init__("%s: %s" % (status_name, message))
        self.status = status
        self.status_name = status_name
        self.message = message
