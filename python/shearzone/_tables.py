"""CSV tables with 'name[unit]' headers, as every shearzone output table has."""
import re

import pandas as pd

_HEADER = re.compile(r"^\s*([^\[\]]+?)\s*(?:\[(.*)\])?\s*$")


def split_header(header):
    """'W_err[m]' -> ('W_err', 'm'); 'r2' -> ('r2', '')."""
    m = _HEADER.match(header)
    if not m:
        return header, ""
    return m.group(1), m.group(2) or ""


def read_table(path):
    """The table as a DataFrame whose columns are the bare names; the units
    (SI, as in the header; '' where none) are in df.attrs["units"]. 'nan'
    cells read as NaN; text columns (e.g. segregation.csv's 'axis') stay text."""
    # round_trip: every number reads back as the double that was written
    # (pandas' default parser may be off by an ulp).
    df = pd.read_csv(path, float_precision="round_trip")
    names, units = [], {}
    for h in df.columns:
        name, unit = split_header(str(h))
        names.append(name)
        units[name] = unit
    df.columns = names
    df.attrs["units"] = units
    return df
