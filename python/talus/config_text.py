"""A config given as a dict (as tomllib reads a case file, or `talus.load(DIR).config`) written as TOML
text for the case reader, and `set` values written as the program's `--set KEY=VALUE` arguments."""
import math


def value_text(v):
    """One value in TOML: strings quoted, booleans lower case, floats to the shortest text that reads back
    to the same double."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(value_text(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join("{} = {}".format(key_text(k), value_text(x)) for k, x in v.items()) + "}"
    raise TypeError("a config value must be a bool, number, string, list or dict, not {!r}".format(v))


def key_text(k):
    bare = k and all(c.isalnum() or c in "_-" for c in k)
    return k if bare else value_text(str(k))


def toml_text(config):
    """The TOML text of a nested dict: its plain values first, then each sub-dict as a [table]."""
    lines = []

    def table(d, prefix):
        for k, v in d.items():
            if not isinstance(v, dict):
                lines.append("{} = {}".format(key_text(k), value_text(v)))
        for k, v in d.items():
            if isinstance(v, dict):
                name = prefix + [key_text(k)]
                lines.append("[{}]".format(".".join(name)))
                table(v, name)

    table(config, [])
    return "\n".join(lines) + "\n"


def set_argument(key, value):
    """`KEY=VALUE` as `--set` takes it: a string as given (so "120 MPa" keeps its unit), any other value
    in TOML."""
    return "{}={}".format(key, value if isinstance(value, str) else value_text(value))
