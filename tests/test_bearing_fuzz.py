"""Property tests: malformed bearing laws in model files end in a ModelError naming the field.

Every leaf of the bearings of a model with every kind of stiffness law is
replaced by an arbitrary TOML value or scaled by an arbitrary factor; loading
must succeed or raise `ModelError` with a path inside that bearing, never
anything from numpy, scipy or Python.
"""

import copy

from hypothesis import given
from hypothesis import strategies as st

from drivetrain_mbs.gearbox.model_file import gearbox_to_dict
from test_bearing_laws import _rolling_box
from test_model_fuzz import _get, _leaves, _load, dotted, toml_values

DOC = gearbox_to_dict(_rolling_box())
LEAVES = [(k, v) for k, v in _leaves(DOC) if k[0] == "bearings"]
NUMBERS = [(k, v) for k, v in LEAVES if isinstance(v, float) and not isinstance(v, bool)]


@given(st.sampled_from(LEAVES), toml_values)
def test_any_bearing_leaf_replaced_by_any_value(leaf, value):
    keys, _ = leaf
    doc = copy.deepcopy(DOC)
    _get(doc, keys[:-1])[keys[-1]] = value
    err = _load(doc)
    if err is not None:
        assert err.path.startswith(dotted(keys[:2])), (dotted(keys), err)


@given(st.sampled_from(NUMBERS), st.floats(-30.0, 30.0, allow_nan=False))
def test_any_bearing_number_scaled(leaf, factor):
    keys, value = leaf
    doc = copy.deepcopy(DOC)
    _get(doc, keys[:-1])[keys[-1]] = value * factor
    err = _load(doc)
    if err is not None:
        assert err.path.startswith(dotted(keys[:2])), (dotted(keys), err)
