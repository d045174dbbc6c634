"""Status codes and exceptions of the binding (values as in whitted.h)."""

RT_OK = 0
RT_HIT = 1
RT_MISS = 0
RT_ERR_INVALID_ARG = -1
RT_ERR_NO_MEMORY = -2
RT_ERR_NOT_COMMITTED = -3
RT_ERR_COMMITTED = -4
RT_ERR_PARSE = -5
RT_ERR_ABI = -6
RT_ERR_BAD_ID = -7
RT_ERR_DEGENERATE = -8
RT_ERR_RANGE = -9
RT_ERR_NOT_FOUND = -10
RT_ERR_CANCELLED = -11

STATUS_NAMES = {v: k for k, v in list(globals().items()) if k.startswith("RT_ERR_")}


class WhittedError(Exception):
    """A call into the library failed.

    status  -- the rt_status code (negative, e.g. -5 for RT_ERR_PARSE)
    name    -- its name ("RT_ERR_PARSE")
    message -- the library's own message (rt_scene_last_error or
               rt_render_check), or the binding's when the C call has none
    """

    def __init__(self, status, message):
        self.status = status
        self.name = STATUS_NAMES.get(status, "status %d" % status)
        self.message = message
        super().__init__("%s: %s" % (self.name, message))


class WhittedLibraryError(WhittedError, ImportError):
    """libwhitted.so could not be found, or does not match this binding
    (version or struct sizes): raised by `import whitted`."""
