"""What the modules of rlvsim share: the trajectory's columns and units, the plant state's
names, and the checks of the arguments every call takes (overrides, numbers, flags)."""

from __future__ import annotations

import json
import os
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._errors import argument_type, argument_value

#: The trajectory's columns, in order (the CLI's CSV header).
COLUMNS: Tuple[str, ...] = tuple(_native.COLUMNS)
#: The unit of each column, by name (SI; ``"1"`` for a dimensionless number).
UNITS: Dict[str, str] = dict(zip(_native.COLUMNS, _native.UNITS))
#: The plant state's components, in order (:attr:`Simulation.state`), named as the trajectory's
#: columns (``alpha_rad``, ``h_m``): one vocabulary for every object of the package.
STATE: Tuple[str, ...] = tuple(_native.STATE)

PathLike = Union[str, "os.PathLike[str]"]
Overrides = Optional[Mapping[str, Union[float, str]]]
#: A scenario: its file, or a dict of its fields (:func:`scenario_dict`).
ScenarioLike = Union[PathLike, Mapping[str, Any]]

#: The name a scenario given as a dict has in errors, in the current folder (where its
#: ``base`` and the files it names are read from).
DICT_NAME = "<dict>"


def scenario_source(scenario: ScenarioLike) -> Tuple[str, Optional[str]]:
    """(path, dict JSON) for the native calls: a file's path and no dict, or for a dict the name
    it has in errors and its JSON text (a NaN or an infinity is refused here, naming it)."""
    if isinstance(scenario, Mapping):
        try:
            text = json.dumps(scenario, allow_nan=False)
        except (TypeError, ValueError) as e:
            raise argument_value(
                f"scenario: a scenario dict holds numbers, text, lists and dicts, all finite ({e})",
                "scenario",
            ) from None
        return os.path.join(os.getcwd(), DICT_NAME), text
    return os.fspath(scenario), None


def scenario_dict(path: PathLike) -> Dict[str, Any]:
    """The scenario file at ``path`` as a dict of its fields (a layer's bases merged), which
    :func:`run`, :func:`check` and :class:`Simulation` take in place of a file: a struct is a
    dict, an enum variant with fields a dict of one key (``{"Sine": {"period_s": 20.0, …}}``), a
    unit variant its name (``"Implicit"``). A dict may also name a ``base`` file (relative to the
    current folder) and give only the fields it changes, each replacing the base's whole, as a
    layer file does: ``{"base": "scenarios/paper.ron", "name": "mine", "duration_s": 5.0}``. A
    field the schema refuses raises ``ValueError`` naming it by its path (``field``)."""
    return json.loads(_native.scenario_json(os.fspath(path)))


def overrides_pairs(overrides: Overrides) -> List[Tuple[str, Union[float, str]]]:
    """The overrides as (path, value) pairs, in the mapping's order; types checked here. A value
    is a number, or text: the field's value written as in a scenario file (RON), for any field,
    enums included (``{"filter": "FirstOrder(tau_s: 0.05)"}``), as ``rlv-sim run --set``. The
    numbers are set and checked first, then the texts, each group checked as a file is (so a
    text value of a group replaces the numbers given inside it)."""
    if overrides is None:
        return []
    if not isinstance(overrides, Mapping):
        raise argument_type(
            "overrides: expected a mapping of field paths to numbers or to values written as in "
            "a scenario file, e.g. {'initial.beta_deg': 0.5, 'controller.derivative': 'AsPrinted'}; "
            f"got {type(overrides).__name__}",
            "overrides",
        )
    pairs = []
    for path, value in overrides.items():
        if not isinstance(path, str):
            raise argument_type(f"overrides: a field path is text, got {path!r}", "overrides")
        if isinstance(value, str):
            pairs.append((path, value))
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise argument_type(
                f"overrides: `{path}` takes a number, or its value written as in a scenario file "
                f"(text, such as 'FirstOrder(tau_s: 0.05)'), got {value!r}",
                path,
            )
        pairs.append((path, real(f"overrides: `{path}`", value, exact=True, field=path)))
    return pairs


def real(name: str, value: Any, exact: bool = False, field: Optional[str] = None) -> float:
    """``value`` as a float, or a ValueError naming ``name`` (its ``field`` ``field``, or
    ``name``): an integer too large for a double (``OverflowError``), or, when ``exact``, one
    that a double cannot hold exactly (beyond 2⁵³: a seed would be silently rounded to another
    one)."""
    field = name if field is None else field
    try:
        x = float(value)
    except OverflowError:
        raise argument_value(
            f"{name}: {value} is too large for a number of this field", field
        ) from None
    if exact and isinstance(value, (int, np.integer)) and int(x) != int(value):
        raise argument_value(
            f"{name}: the whole number {value} is beyond 2**53 and would be rounded to "
            f"{int(x)}; give one of at most 2**53 = {2**53}",
            field,
        )
    return x


def flag(name: str, value: Any) -> bool:
    """``value`` as a bool; a TypeError for anything but True or False (``"no"`` is true)."""
    if not isinstance(value, (bool, np.bool_)):
        raise argument_type(f"{name}: expected True or False, got {value!r}", name)
    return bool(value)
