"""Small helpers for the loosely structured JSON the runs write."""
import math


def fnum(x):
    """x as a finite float, else None (JSON null, NaN, missing, text)."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def get(d, *keys):
    """d[k0][k1]... or None where a level is missing."""
    for k in keys:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d
