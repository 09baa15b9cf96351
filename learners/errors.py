"""The one error type for bad user input, shared by every layer."""


class InputError(ValueError):
    """Bad input from a user (an option, a file, a value).

    The ``steer`` command prints ``str(error)`` as a single line and exits with status 2.
    Messages name what is wrong and where, e.g. ``"--epsilon: must be in [0, 1], got 1.5"``.
    """
