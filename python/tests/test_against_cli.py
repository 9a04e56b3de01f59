"""Each function against the command line's JSON for the same inputs, equal to the last bit
(both make the same library calls and write the same document)."""

import pytest

import backlash


def test_steady_is_the_command_lines(cli):
    model = backlash.Model.preset("table1_b01")
    assert backlash.steady(model, 0.8).to_dict() == cli("steady", "--preset", "table1_b01", "--omega", "0.8")
    # A method's settings are --opt's; an initial state is --initial's.
    got = backlash.steady(model, 0.8, "hbm", harmonics=10, tolerance=1e-10)
    want = cli("steady", "--preset", "table1_b01", "--omega", "0.8", "--method", "hbm", "--opt", "harmonics=10", "--opt", "tolerance=1e-10")
    assert got.to_dict() == want
    got = backlash.steady(model, 1.1, "integration", initial=(0.2, -0.1))
    want = cli("steady", "--preset", "table1_b01", "--omega", "1.1", "--method", "integration", "--initial", "0.2,-0.1")
    assert got.to_dict() == want
    # A preset's own initial state is the default, as on the command line.
    assert backlash.steady("kahraman_singh").to_dict() == cli("steady", "--preset", "kahraman_singh")


def test_a_model_with_parameters_is_set(cli):
    model = backlash.Model.preset("free_play").with_(damping=0.03, Fm=0.05)
    want = cli("steady", "--preset", "free_play", "--set", "damping=0.03", "--set", "Fm=0.05")
    assert backlash.steady(model).to_dict() == want
    # Model() is the command line's default preset.
    assert backlash.steady(backlash.Model(omega=0.9)).to_dict() == cli("steady", "--omega", "0.9")


def test_sweep_is_the_command_lines(cli):
    model = backlash.Model.preset("table1_b01")
    got = backlash.sweep(model, 0.6, 1.0, 5)
    assert got.to_dict() == cli("sweep", "--preset", "table1_b01", "--from", "0.6", "--to", "1.0", "--points", "5")
    got = backlash.sweep(model, 0.6, 1.0, 4, method="ritz", direction="down")
    want = cli("sweep", "--preset", "table1_b01", "--from", "0.6", "--to", "1.0", "--points", "4", "--method", "ritz", "--direction", "down")
    assert got.to_dict() == want
    assert len(got) == 4 and got.columns[:3] == ["omega", "direction", "amplitude"]
    assert got["amplitude"].tolist() == [p["amplitude"] for p in want["points"]]


def test_time_is_the_command_lines(cli):
    model = backlash.Model.preset("table1_b01")
    got = backlash.time(model, 0.8, periods=2, samples_per_period=16)
    want = cli("time", "--preset", "table1_b01", "--omega", "0.8", "--periods", "2", "--samples-per-period", "16")
    assert got.columns == want["columns"] == ["t", "d", "v"]
    assert got.values.tolist() == want["rows"]
    assert got.to_dict() == want
    at = backlash.time(model, 0.8, at=[0.5, 1.25, 3.0], method="integration")
    want = cli("time", "--preset", "table1_b01", "--omega", "0.8", "--at", "3,0.5,1.25", "--method", "integration")
    assert at.values.tolist() == want["rows"]
    # A transmission error adds u = d - e(t).
    ks = backlash.time("kahraman_singh", periods=1, samples_per_period=8)
    assert ks.columns == ["t", "d", "v", "u"]
    assert ks.values.tolist() == cli("time", "--preset", "kahraman_singh", "--periods", "1", "--samples-per-period", "8")["rows"]


def test_compare_is_the_command_lines_but_its_timings(cli):
    got = backlash.compare("table1_b01", 0.8).to_dict()
    want = cli("compare", "--preset", "table1_b01", "--omega", "0.8")
    for row in got["methods"] + want["methods"]:
        assert row.pop("seconds") >= 0
    assert got == want


def test_branch_and_boundary_are_the_command_lines(cli):
    model = backlash.Model.preset("table1_b01")
    got = backlash.branch(model, "omega", 0.6, 1.1)
    assert got.to_dict() == cli("branch", "--preset", "table1_b01", "--param", "omega=0.6:1.1")
    kinds = [e.kind for e in got.events]
    assert kinds.count("fold") == 2, kinds
    got = backlash.boundary(model, "grazing_drive", ("omega", 0.6, 1.1), ("mean_force", 0.0, 0.05), points=200)
    want = cli("boundary", "--preset", "table1_b01", "--event", "grazing_drive", "--x", "omega=0.6:1.1", "--y", "mean_force=0:0.05", "--points", "200")
    assert got.to_dict() == want
    assert len(got.curves) >= 1
    # The points of every curve as columns, as the CSV has them.
    assert got.columns[:5] == ["curve", "event", "knot", "x", "y"]
    assert got["x"].tolist() == [p["x"] for c in want["curves"] for p in c["points"]]


def test_poincare_and_bifurcation_are_the_command_lines(cli):
    got = backlash.poincare("free_play", periods=3, transient=10)
    want = cli("poincare", "--preset", "free_play", "--periods", "3", "--transient", "10")
    assert got.columns == want["columns"] and got.values.tolist() == want["rows"]
    assert got.to_dict() == want
    got = backlash.bifurcation("free_play", 0.8, 1.0, 3, periods=4, transient=20)
    want = cli("bifurcation", "--preset", "free_play", "--from", "0.8", "--to", "1.0", "--points", "3", "--periods", "4", "--transient", "20")
    assert got.columns == want["columns"] == ["omega", "direction", "d", "v"]
    rows = [list(r) for r in zip(got["omega"].tolist(), got["direction"].tolist(), got["d"].tolist(), got["v"].tolist())]
    assert rows == want["rows"] and len(rows) == 24
    assert got.to_dict() == want


def test_attractors_and_map_are_the_command_lines(cli):
    got = backlash.attractors("table1_b01", 0.8, grid=3)
    assert got.to_dict() == cli("steady", "--preset", "table1_b01", "--omega", "0.8", "--all", "--grid", "3")
    assert abs(sum(got["share"]) - 1.0) < 1e-12
    measures = ["amplitude", "period", "regime", "stable", "lyapunov"]
    got = backlash.map("table1_b01", ("omega", 0.6, 1.0, 4), ("mean_force", 0.0, 0.02, 2), measures=measures, direction="down")
    want = cli("map", "--preset", "table1_b01", "--x", "omega=0.6:1.0:4", "--y", "mean_force=0:0.02:2", "--measure", ",".join(measures), "--direction", "down")
    assert got.columns == ["row", "x", "y", *measures, "error"]
    assert len(got) == len(want["cells"]) == 8
    for i, cell in enumerate(want["cells"]):
        for name in got.columns:
            mine = got[name][i]
            mine = mine.item() if hasattr(mine, "item") else mine
            assert mine == cell[name] or (cell[name] is None and mine != mine), (i, name, mine, cell[name])


def test_trains_are_the_command_lines(cli):
    train = backlash.Train.preset("idler_train")
    assert (train.coordinates, train.clearances, train.name) == (2, 2, "idler_train")
    assert backlash.steady(train).to_dict() == cli("steady", "--preset", "idler_train")
    changed = train.with_(**{"mesh.2.half_backlash": 0.05})
    want = cli("steady", "--preset", "idler_train", "--set", "mesh.2.half_backlash=0.05", "--clearance", "2", "--method", "hbm")
    assert backlash.steady(changed, method="hbm", clearance=2).to_dict() == want
    got = backlash.sweep("idler_train", 1.0, 1.2, 3, method="integration")
    want = cli("sweep", "--preset", "idler_train", "--from", "1", "--to", "1.2", "--points", "3", "--method", "integration")
    assert got.to_dict() == want
    assert "u2_amplitude" in got.columns and got["u2_amplitude"].shape == (6,)
    got = backlash.time("chain_unilateral", 0.6, periods=2, samples_per_period=8, initial=[1, 0, 0, 0])
    want = cli("time", "--preset", "chain_unilateral", "--omega", "0.6", "--periods", "2", "--samples-per-period", "8", "--initial", "1,0,0,0")
    assert got.columns == want["columns"] == ["t", "q1", "q2", "v1", "v2", "u1"]
    assert got.values.tolist() == want["rows"]
    assert "idler_train" in backlash.trains() and "mesh.2.half_backlash" in train.keys()
    assert train.to_dict()["meshes"][1]["half_backlash"] == 0.1 and changed.get("mesh.2.half_backlash") == 0.05


def test_a_trains_branch_compare_and_map_are_the_command_lines(cli):
    got = backlash.branch("chain_unilateral", "omega", 0.7, 0.6, max_points=300)
    want = cli("branch", "--preset", "chain_unilateral", "--param", "omega=0.7:0.6", "--max-points", "300")
    assert got.to_dict() == want
    assert "u1_amplitude" in got.columns and len(got) == len(want["rows"])
    got = backlash.compare("idler_train", clearance=2).to_dict()
    want = cli("compare", "--preset", "idler_train", "--clearance", "2")
    for row in got["methods"] + want["methods"]:
        row.pop("seconds")
    assert got == want
    got = backlash.map("idler_train", ("omega", 1.0, 1.2, 3), ("mesh.2.half_backlash", 0.05, 0.1, 2), measures=["u2_amplitude", "period"])
    want = cli("map", "--preset", "idler_train", "--x", "omega=1:1.2:3", "--y", "mesh.2.half_backlash=0.05:0.1:2", "--measure", "u2_amplitude,period")
    assert got.columns == ["row", "x", "y", "u2_amplitude", "period", "error"]
    assert [c["u2_amplitude"] for c in want["cells"]] == got["u2_amplitude"].tolist()


def test_a_trains_boundary_sections_and_attractors_are_the_command_lines(cli):
    window = (("omega", 0.6, 0.64), ("harmonic.1.amplitude.2", 0.098, 0.102))
    got = backlash.boundary("chain_unilateral", "neimark_sacker", *window, points=50)
    want = cli("boundary", "--preset", "chain_unilateral", "--event", "neimark_sacker", "--x", "omega=0.6:0.64", "--y", "harmonic.1.amplitude.2=0.098:0.102", "--points", "50")
    assert got.to_dict() == want and len(got) > 0 and got["curve"].dtype.kind == "i"
    got = backlash.poincare("chain_unilateral", 0.6, periods=3, transient=10)
    want = cli("poincare", "--preset", "chain_unilateral", "--omega", "0.6", "--periods", "3", "--transient", "10")
    assert got.to_dict() == want and len(got) == 3 and "u1" in got.columns
    got = backlash.bifurcation("idler_train", 1.0, 1.2, 3, periods=3, transient=10)
    want = cli("bifurcation", "--preset", "idler_train", "--from", "1", "--to", "1.2", "--points", "3", "--periods", "3", "--transient", "10")
    assert got.to_dict() == want and len(got) == 18
    got = backlash.attractors("idler_train", grid=2, clearance=2)
    assert got.to_dict() == cli("steady", "--preset", "idler_train", "--all", "--grid", "2", "--clearance", "2")
    with pytest.raises(backlash.InputError, match="a train's events are fold"):
        backlash.boundary("idler_train", "stage_boundary", ("omega", 1.0, 1.4), ("mesh.2.half_backlash", 0.05, 0.15))


def test_compare_over_a_range_is_the_command_lines(cli):
    got = backlash.compare("table1_b01", start=0.6, stop=1.0, points=3)
    want = cli("compare", "--preset", "table1_b01", "--from", "0.6", "--to", "1", "--points", "3")
    mine, theirs = got.to_dict(), want
    for row in mine["methods"] + theirs["methods"]:
        row.pop("seconds")
    assert mine == theirs
    assert got["method"].tolist() == backlash.methods() and got["verified"][0] == 6
    got = backlash.compare("idler_train", start=1.0, stop=1.1, points=2, clearance=2)
    want = cli("compare", "--preset", "idler_train", "--from", "1", "--to", "1.1", "--points", "2", "--clearance", "2")
    mine = got.to_dict()
    for row in mine["methods"] + want["methods"]:
        row.pop("seconds")
    assert mine == want and got["missed"][1] < 1e-8
    with pytest.raises(backlash.InputError, match="not both"):
        backlash.compare("table1_b01", 0.8, points=3)


def test_spectra_are_the_command_lines(cli):
    got = backlash.spectrum("table1_b01", 0.8, up_to=4)
    want = cli("spectrum", "--preset", "table1_b01", "--omega", "0.8", "--up-to", "4")
    assert got.to_dict() == want and got.columns == want["columns"]
    # A period-1 orbit's lines sit at whole orders of w.
    strong = got["order"][got["amplitude"] > 1e-3 * got["amplitude"].max()]
    assert all(abs(o - round(o)) < 1e-9 for o in strong), strong
    got = backlash.spectrum("idler_train", clearance=2, up_to=3)
    assert got.to_dict() == cli("spectrum", "--preset", "idler_train", "--clearance", "2", "--up-to", "3")
    with pytest.raises(backlash.InputError, match="positive finite multiple"):
        backlash.spectrum("table1_b01", up_to=0.0)
