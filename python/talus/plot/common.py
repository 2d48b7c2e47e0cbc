"""What every figure module shares: the non-interactive backend, saving, axis ranges that do not
exaggerate or waste the axis, and columns of a history read safely."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DPI = 130


def figure(*args, **kw):
    """A new figure (constrained layout, so titles and legends outside the axes are not cut)."""
    kw.setdefault("layout", "constrained")
    return plt.subplots(*args, **kw)


def save(fig, folder, name):
    """Writes `fig` to folder/name and closes it; returns the path."""
    path = os.path.join(folder, name)
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def note(ax, text):
    """A grey message in the middle of empty axes."""
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center", color="0.4")


def column(df, name):
    """A DataFrame column as a float array, NaN where empty; NaNs of the frame's length when absent."""
    if df is None:
        return np.zeros(0)
    if name not in df:
        return np.full(len(df), np.nan)
    return df[name].to_numpy(dtype=float, na_value=np.nan)


def has_data(values):
    values = np.asarray(values, dtype=float)
    return values.size > 0 and bool(np.any(np.isfinite(values)))


def min_span_limits(values, min_span, pad=0.08):
    """(low, high) around the finite `values` that spans at least `min_span`, centred on the data when
    the data span less, so that a small spread is not blown up to fill the axis."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return None
    lo, hi = float(v.min()), float(v.max())
    span = hi - lo
    if span < min_span:
        mid = 0.5 * (lo + hi)
        return mid - 0.5 * min_span, mid + 0.5 * min_span
    return lo - pad * span, hi + pad * span


def log_limits(values, pad_decades=0.1):
    """(low, high) for a log axis over the positive finite `values` (exact zeros, which a log axis
    cannot show, and NaNs are ignored), padded by a tenth of a decade; None without such values."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return None
    f = 10.0 ** pad_decades
    return float(v.min()) / f, float(v.max()) * f
