"""Status codes (values as in whitted.h) and the exceptions they map to.

Every failing library call raises a subclass of WhittedError chosen by its
rt_status, with the library's own message:

    WhittedError                      .status (negative rt_status), .name, .message
    +-- InvalidArgumentError  ValueError    RT_ERR_INVALID_ARG, _BAD_ID, _DEGENERATE, _RANGE
    |   +-- ParseError                      RT_ERR_PARSE (the message has file:line)
    +-- CapacityError         MemoryError   RT_ERR_NO_MEMORY (a capacity of the scene is full)
    +-- SceneStateError       RuntimeError  RT_ERR_NOT_COMMITTED, RT_ERR_COMMITTED
    +-- NotFoundError         LookupError   RT_ERR_NOT_FOUND (unknown built-in, missing file)
    +-- CancelledError                      RT_ERR_CANCELLED (a render stopped by its caller)
    +-- WhittedLibraryError   ImportError   RT_ERR_ABI, or no library: raised by `import whitted`

Each also derives from the builtin named beside it, so `except ValueError`
catches bad input whether Python or C noticed it.  Arguments Python checks
itself before calling C (array shapes, dtypes) raise plain ValueError or
TypeError.  A render interrupted by Ctrl-C raises KeyboardInterrupt.
"""
from typing import Dict, Optional, Type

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

STATUS_NAMES: Dict[int, str] = {v: k for k, v in list(globals().items())
                                if k.startswith("RT_ERR_")}


class WhittedError(Exception):
    """A call into the library failed.

    status  -- the rt_status code (negative, e.g. -5 for RT_ERR_PARSE)
    name    -- its name ("RT_ERR_PARSE")
    message -- the library's own message (rt_scene_last_error or
               rt_render_check), or the binding's when the C call has none

    WhittedError(status, message) builds the subclass the status maps to.
    """

    def __new__(cls, status: int = RT_ERR_INVALID_ARG, message: str = "", *args, **kwargs):
        if cls is WhittedError:
            cls = _CLASS_OF.get(status, WhittedError)
        return Exception.__new__(cls)  # not super(): MemoryError.__new__ refuses subclasses

    def __init__(self, status: int, message: str):
        name = STATUS_NAMES.get(status, "status %d" % status)
        super().__init__("%s: %s" % (name, message))
        # After the base __init__: ImportError's sets its own .name.
        self.status, self.name, self.message = status, name, message

    def __reduce__(self):
        return (WhittedError, (self.status, self.message))


class InvalidArgumentError(WhittedError, ValueError):
    """Bad input the library refused: NaN, an unknown id, a degenerate
    shape, a value out of range."""


class ParseError(InvalidArgumentError):
    """Malformed scene text; the message says file:line and what was expected."""


class CapacityError(WhittedError, MemoryError):
    """The scene's block is full: make the scene with a larger capacity."""


class SceneStateError(WhittedError, RuntimeError):
    """Wrong order: an add after the scene was committed (or a query before)."""


class NotFoundError(WhittedError, LookupError):
    """No such built-in scene or file."""


class CancelledError(WhittedError):
    """A render was stopped by its caller before the end."""


class WhittedLibraryError(WhittedError, ImportError):  # type: ignore[misc]
    """libwhitted.so could not be found, or does not match this binding
    (version or struct sizes): raised by `import whitted`."""


_CLASS_OF: Dict[int, Type[WhittedError]] = {
    RT_ERR_INVALID_ARG: InvalidArgumentError, RT_ERR_BAD_ID: InvalidArgumentError,
    RT_ERR_DEGENERATE: InvalidArgumentError, RT_ERR_RANGE: InvalidArgumentError,
    RT_ERR_PARSE: ParseError, RT_ERR_NO_MEMORY: CapacityError,
    RT_ERR_NOT_COMMITTED: SceneStateError, RT_ERR_COMMITTED: SceneStateError,
    RT_ERR_NOT_FOUND: NotFoundError, RT_ERR_CANCELLED: CancelledError,
    RT_ERR_ABI: WhittedLibraryError,
}


def error_class(status: int) -> Type[WhittedError]:
    """The exception class an rt_status maps to."""
    return _CLASS_OF.get(status, WhittedError)


def make_error(status: int, message: Optional[str] = None) -> WhittedError:
    """The exception for status, with message (default: the status name)."""
    return error_class(status)(status, message if message is not None else STATUS_NAMES.get(
        status, "status %d" % status))
