"""Recorded columns are NumPy views of the recorder's memory, without a copy (docs/python.md)."""
import gc

import numpy as np
import pytest

import coxswain


@pytest.fixture(scope="module")
def result():
    return coxswain.run("paper/straight-weak", set={"output.lyapunov": True})


def address(a):
    return a.__array_interface__["data"][0]


def test_data_is_the_whole_record_without_a_copy(result):
    data = result.data
    assert data.shape == (result.rows, len(result.columns))
    assert data.flags.c_contiguous and not data.flags.owndata and not data.flags.writeable
    assert data.base is result
    assert address(data) == address(result.data)  # the same memory on every access


def test_every_column_is_a_strided_view_into_the_record(result):
    data = result.data
    row_bytes = len(result.columns) * data.itemsize
    for j, name in enumerate(result.columns):
        col = result[name]
        assert col.shape == (result.rows,)
        assert col.strides == (row_bytes,)
        assert col.base is result and not col.flags.owndata
        assert address(col) == address(data) + j * data.itemsize
        assert np.shares_memory(col, data)
        assert np.array_equal(col, data[:, j], equal_nan=True)


def test_views_are_read_only(result):
    with pytest.raises(ValueError):
        result["y_e"][0] = 1.0
    with pytest.raises(ValueError):
        result.data[0, 0] = 1.0


def test_a_view_keeps_the_record_alive():
    col = coxswain.run("paper/straight-weak")["y_e"]  # the Result itself is gone
    expected = np.array(col)  # a copy
    gc.collect()
    for _ in range(20):  # reuse freed memory, if the record had been freed
        coxswain.run("paper/curve-weak", set={"duration": 50})
    assert np.array_equal(col, expected)
    assert isinstance(col.base, coxswain.Result)


def test_new_columns_appear_by_name(result):
    # Every column the recorder declares is reachable, with no binding of its own.
    assert result.columns[:3] == ["t", "x", "y"]
    assert "lyapunov_V" in result and "Theta_r_hat" in result.columns
    with pytest.raises(KeyError, match="did you mean 'y_e'"):
        result["y_ee"]
    assert list(result.metrics) == coxswain.metric_names()


def test_signal_values_is_a_live_view_of_the_controller():
    s = coxswain.load("paper/straight-weak")
    c = coxswain.make_controller(s)
    c.reset(coxswain.measure(0.0, s.initial_state))
    view = c.signal_values
    assert view.base is c and not view.flags.writeable
    before = np.array(view)
    c.update(coxswain.measure(0.0, s.initial_state))
    assert not np.array_equal(view, before)  # the view follows the update
    assert list(c.signals.values()) == list(view)
    assert list(c.signals) == c.signal_names


def test_to_pandas_when_pandas_is_installed(result):
    pd = pytest.importorskip("pandas")
    df = result.to_pandas()
    assert list(df.columns) == result.columns
    assert np.array_equal(df["y_e"].to_numpy(), result["y_e"])
    assert isinstance(df, pd.DataFrame)


def test_to_pandas_without_pandas_says_how_to_get_it(result):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="python3-pandas"):
            result.to_pandas()
    else:
        pytest.skip("pandas is installed")
