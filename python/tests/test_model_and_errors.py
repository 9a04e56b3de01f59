"""Models from presets, files and keywords; errors as exceptions with the library's one-line
message (the command line's, without its `error: `), never a panic across the boundary."""

import math

import numpy as np
import pytest

import backlash


def test_models_come_from_presets_files_and_keywords(tmp_path):
    model = backlash.Model.preset("table1_b01")
    assert model.name == "table1_b01" and model.get("b") == model.get("half_backlash")
    changed = model.with_(damping=0.02, omega=0.9)
    assert (changed.get("damping"), changed.get("omega"), model.get("omega")) == (0.02, 0.9, 0.85)
    assert changed != model and model.with_() == model
    # A preset written out reads back as the same model.
    path = tmp_path / "mine.toml"
    path.write_text(changed.to_toml())
    assert backlash.Model.from_toml(str(path)) == changed
    assert backlash.Model.preset(str(path)) == changed
    parameters = changed.to_dict()
    assert parameters["damping"] == 0.02 and parameters == backlash.model_dict(changed)
    assert "table1_b01" in backlash.presets()
    assert ("mean_force", "Fm") in backlash.parameters()
    assert backlash.methods() == ["exact", "integration", "perturbation", "ritz", "hbm"]
    assert backlash.__version__ and backlash.PROGRAM == "backlash " + backlash.__version__
    assert model.sweep_range == (0.6, 1.1, 200) and model.initial == (0.0, 0.0)


def test_errors_are_the_command_lines_in_their_own_class(cli_error, tmp_path, monkeypatch):
    # The user's folder the command line is run with (the fixtures' own).
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path))
    model = backlash.Model.preset("table1_b01")
    cases = [
        (lambda: backlash.steady(model, -1.0), ["steady", "--preset", "table1_b01", "--omega", "-1"], backlash.InputError),
        (
            lambda: backlash.steady(model, method="hbm", harmonics=0),
            ["steady", "--preset", "table1_b01", "--method", "hbm", "--opt", "harmonics=0"],
            backlash.InputError,
        ),
        (lambda: backlash.Model.preset("nope"), ["steady", "--preset", "nope"], backlash.InputError),
        (
            lambda: backlash.sweep(model, 1.0, 0.5, 0),
            ["sweep", "--preset", "table1_b01", "--from", "1", "--to", "0.5", "--points", "0"],
            backlash.InputError,
        ),
    ]
    for call, args, kind in cases:
        with pytest.raises(kind) as raised:
            call()
        message = str(raised.value)
        assert "\n" not in message
        assert message == cli_error(*args), args
        assert isinstance(raised.value, backlash.BacklashError)


def test_input_that_means_nothing_is_refused():
    model = backlash.Model.preset("table1_b01")
    for call, words in [
        (lambda: backlash.Model(damping="x"), "expected a number"),
        (lambda: backlash.Model(nonsense=1.0), "nonsense"),
        (lambda: backlash.Model(damping=math.nan), "damping"),
        (lambda: backlash.sweep(model, 0.5, 1.0, 3, direction="sideways"), "up, down or both"),
        (lambda: backlash.steady(model, method="nope"), "unknown method `nope`; valid: exact"),
        (lambda: backlash.time(model, periods=0), "end time"),
        (lambda: backlash.time(model, samples_per_period=1), "samples_per_period"),
        (lambda: backlash.time(model, at=[1.0, math.inf]), "finite"),
        (lambda: backlash.branch(model, "omega", 0.6), "both start and stop"),
        (lambda: backlash.branch(model, "omega", 0.6, 1.0, max_points=1), "max_points"),
        (lambda: backlash.boundary(model, "nope", ("omega", 0.6, 1.0), ("mean_force", 0, 0.1)), "nope"),
    ]:
        with pytest.raises(backlash.InputError) as raised:
            call()
        assert words in str(raised.value), str(raised.value)
    with pytest.raises(backlash.UnsupportedError, match="gear train"):
        backlash.Model.preset("idler_train")
    with pytest.raises(backlash.InputError, match="exact flow"):
        backlash.attractors("idler_train", method="hbm")
    with pytest.raises(backlash.InputError, match="clearances 1 to 2"):
        backlash.steady("idler_train", clearance=3)
    with pytest.raises(backlash.InputError, match="takes 4 numbers"):
        backlash.steady("idler_train", initial=[0, 0])
    with pytest.raises(TypeError):
        backlash.steady(3.0)


def test_results_are_numpy_columns_of_their_types():
    model = backlash.Model.preset("table1_b01")
    state = backlash.steady(model, 0.8)
    multipliers = state.floquet_multipliers
    assert len(multipliers) == 2 and all(isinstance(m, complex) for m in multipliers)
    # The multipliers' product is det M = exp(-C T) (model.md), a physical identity.
    product = multipliers[0] * multipliers[1]
    assert abs(product - math.exp(-model.get("damping") * 2 * math.pi / 0.8)) < 1e-9
    assert state.exact_check.verdict == "orbit"
    response = backlash.sweep(model, 0.6, 1.0, 5)
    assert response["amplitude"].dtype == np.float64 and response["amplitude"].shape == (10,)
    assert response["direction"].dtype == object and set(response["direction"]) == {"up", "down"}
    # Flags are True, False or None whatever the rows are: a column's kind is its name's.
    assert response["stable"].dtype == object and set(response["stable"]) <= {True, False, None}
    free = backlash.sweep("free_play", 0.8, 1.2, 20, direction="up")
    assert free["stable"].dtype == object and (free["stable"] == True).sum() + (free["stable"] == False).sum() > 0  # noqa: E712
    assert all(isinstance(v, bool) or v is None for v in free["stable"])
    # A value a row does not have is NaN, not a number that looks like an answer: only Ritz
    # has a residual J.
    assert np.isnan(response["residual_j"]).all()
    ritz = backlash.sweep(model, 0.6, 1.0, 3, method="ritz")
    assert not np.isnan(ritz["residual_j"]).any() and ritz["residual_j"].dtype == np.float64
    # The columns are the command line's CSV's.
    assert response.columns[:4] == ["omega", "direction", "amplitude", "max"] and "verdict" in response.columns
    trajectory = backlash.time(model, 0.8, periods=1, samples_per_period=4)
    assert trajectory.values.shape == (5, 3) and trajectory.values.dtype == np.float64
    assert trajectory["t"][-1] == 2 * math.pi / 0.8
    grid = backlash.map("table1_b01", ("omega", 0.6, 1.0, 3), ("mean_force", 0.0, 0.01, 2))
    assert grid["row"].dtype == np.int64 and grid["error"].dtype == object and grid["regime"].dtype == object
    frame = response.to_pandas()
    assert list(frame.columns) == response.columns and len(frame) == 10
    with pytest.raises(KeyError, match="no column `nope`"):
        response["nope"]
    with pytest.raises(AttributeError, match="no field `nope`"):
        state.nope


def test_arguments_are_what_they_say():
    model = backlash.Model.preset("table1_b01")
    for call, words in [
        (lambda: backlash.sweep(model, 0.6, 1.1, 10.5), "points: expected a whole number, got 10.5"),
        (lambda: backlash.steady(model, "0.8"), "omega: expected a number, got '0.8'"),
        (lambda: backlash.steady(model, 0.8, initial=[1, 2, 3]), "2 numbers (d, v), not 3"),
        (lambda: backlash.time(model, at=[5.0, 1.0]), "the times must increase"),
        (lambda: model.with_(damping=True), "expected a number, got True"),
        (lambda: backlash.poincare(model, periods=2.5), "periods: expected a whole number"),
    ]:
        with pytest.raises(backlash.InputError) as raised:
            call()
        assert words in str(raised.value), str(raised.value)
    with pytest.raises(TypeError, match="progress: expected a callable"):
        backlash.steady(model, progress=42)
    assert type(backlash.InputError("x")).__module__ == "backlash"


def test_results_compare_and_say_what_they_are():
    model = backlash.Model.preset("table1_b01")
    assert backlash.steady(model, 0.8) == backlash.steady(model, 0.8)
    assert backlash.steady(model, 0.8) != backlash.steady(model, 0.9)
    assert "changed" in repr(model.with_(damping=0.07)) and "changed" not in repr(model)
    assert "changed" in repr(backlash.Train.preset("idler_train").with_(omega=1.0))
    # The progress callback's last call is the work's end, however short the work.
    seen = []
    backlash.sweep(model, 0.6, 1.1, 10, direction="up", progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (10, 10)
    compared = backlash.compare(model, 0.8)
    assert compared.columns[:3] == ["method", "period", "amplitude"]
    assert compared["method"].tolist() == backlash.methods()
    assert compared["verdict"][0] == "orbit" and compared["d_amplitude"][0] == 0.0
