"""What a command wrote against the vocabulary (aircraft/vocabulary.py): its JSON keys and CSV columns."""

import pandas as pd

from aircraft.vocabulary import TERMS


def keys_of(obj, found=None):
    """Every key of every object in a JSON document."""
    found = set() if found is None else found
    if isinstance(obj, dict):
        for k, v in obj.items():
            found.add(k)
            keys_of(v, found)
    elif isinstance(obj, list):
        for v in obj:
            keys_of(v, found)
    return found


def not_in_vocabulary(doc) -> list:
    """The keys of a JSON document (recursively) that the vocabulary lacks."""
    return sorted(keys_of(doc) - set(TERMS))


def columns_not_in_vocabulary(csv) -> list:
    return sorted(set(pd.read_csv(csv, nrows=1).columns) - set(TERMS))
