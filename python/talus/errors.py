"""The errors of talus as Python exceptions, with the text the talus program prints after "talus: error: "
(for bad input: file, line, key and what was expected)."""


class InputError(ValueError):
    """Bad input: a config, a --set value, an FE spec or a sweep file (the program's exit status 2)."""


class RunError(RuntimeError):
    """A run that could not be done or failed (the program's exit status 1)."""
