"""The facetray Python module against the `facetray` CLI (same C++ underneath, so results must agree to
round-off), plus shapes, speed and error translation. Needs FACETRAY_EXE (the CLI) and PYTHONPATH holding the
built module; CTest's python_facetray test sets both (python/CMakeLists.txt)."""
import json
import os
import pathlib
import subprocess
import time

import numpy as np
import pytest

import facetray

HERE = pathlib.Path(__file__).resolve().parent
DATA = pathlib.Path(os.environ.get("FACETRAY_TEST_DATA", HERE.parent / "data"))
EXE = os.environ.get("FACETRAY_EXE", "")

needs_cli = pytest.mark.skipif(not EXE or not os.access(EXE, os.X_OK), reason="FACETRAY_EXE is not set")


def cli(*args):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=600)


def cli_error(*args):
    """The message the CLI prints for an InputError (exit status 2)."""
    r = cli(*args)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    prefix = "facetray: error: "
    assert r.stderr.startswith(prefix), r.stderr
    return r.stderr[len(prefix):].rstrip("\n")


def unit_dirs(n, seed):
    d = np.random.default_rng(seed).normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def write_dirs(path, dirs):
    path.write_text("".join("%.17g,%.17g,%.17g\n" % tuple(d) for d in dirs))
    return path


@pytest.fixture(scope="module")
def spad_table(tmp_path_factory):
    """A third-party table: GMAT's JWST SPAD area file (tests/data/spad) converted by `facetray import-spad`."""
    if not EXE:
        pytest.skip("FACETRAY_EXE is not set")
    out = tmp_path_factory.mktemp("spad") / "jwst.exr"
    r = cli("import-spad", DATA / "spad" / "JWST-10cm1R.spo", "--out", out)
    assert r.returncode == 0, r.stderr
    return out


def build_available():
    return bool(EXE) and cli("build", "--help").returncode == 0


CUBE_OBJ = """v -0.5 -0.5 -0.5
v 0.5 -0.5 -0.5
v -0.5 0.5 -0.5
v 0.5 0.5 -0.5
v -0.5 -0.5 0.5
v 0.5 -0.5 0.5
v -0.5 0.5 0.5
v 0.5 0.5 0.5
f 1 3 4 2
f 5 6 8 7
f 1 2 6 5
f 3 7 8 4
f 1 5 7 3
f 2 4 8 6
"""

# A 1 m cube bus with a thin wing beside it (which shadows it for some directions), three materials.
MATERIALS = {"mli": (0.1, 0.5, 2.2), "cells": (0.05, 0.15, 2.0), "kapton": (0.3, 0.6, 2.1)}


def model_toml(materials):
    text = 'name = "py-test-sat"\nreference_point = [0.05, -0.1, 0.02]\n'
    for name, (rho_s, rho_d, cd) in materials.items():
        text += f"[materials.{name}]\nspecular = {rho_s}\ndiffuse = {rho_d}\ndrag_cd = {cd}\n"
    return text + ('[[components]]\nname = "bus"\nmesh = "bus.obj"\nmaterial = "mli"\n'
                   '[[components]]\nname = "wing"\nmesh = "wing.obj"\nmaterial = "cells"\nback_material = "kapton"\n'
                   "[rays]\npixel = 0.02\n")


@pytest.fixture(scope="module")
def built_table(tmp_path_factory):
    """A table built by `facetray build --basis` from a small cube-and-wing model at a 30 degree step."""
    if not build_available():
        pytest.skip("`facetray build` is not in this facetray yet")
    folder = tmp_path_factory.mktemp("built")
    (folder / "bus.obj").write_text(CUBE_OBJ)
    (folder / "wing.obj").write_text("v -0.4 0.8 -0.6\nv 0.4 0.8 -0.6\nv 0.4 0.8 0.6\nv -0.4 0.8 0.6\nf 1 2 3 4\n")
    (folder / "model.toml").write_text(model_toml(MATERIALS))
    out = folder / "sat.exr"
    r = cli("build", folder / "model.toml", "--out", out, "--step", "30", "--basis", "--quiet")
    assert r.returncode == 0, r.stderr
    return out


def query_json(table, dirs, tmp_path, *extra):
    r = cli("query", table, "--dirs", write_dirs(tmp_path / "dirs.txt", dirs), "--json", *extra)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def assert_matches_query(t, q, dirs):
    res = q["results"]
    assert len(res) == len(dirs)
    for key, method in (("srp", t.srp), ("drag", t.drag)):
        force, torque = method(dirs)
        np.testing.assert_allclose(force, [r[key]["force"] for r in res], rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(torque, [r[key]["torque"] for r in res], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(t.lit_area(dirs), [r["lit_area"] for r in res], rtol=1e-12, atol=1e-14)


@needs_cli
def test_table_queries_equal_cli_query(spad_table, tmp_path):
    t = facetray.Table(spad_table)
    dirs = unit_dirs(200, 1)
    q = query_json(spad_table, dirs, tmp_path)
    assert_matches_query(t, q, dirs)
    np.testing.assert_allclose(t.reference_point, q["reference_point"], rtol=0, atol=0)
    # channel() reads the same planes: srp.force.y is the y column of srp().
    np.testing.assert_allclose(t.channel("srp.force.y", dirs), t.srp(dirs)[0][:, 1], rtol=1e-12, atol=1e-14)


@needs_cli
def test_about_equals_cli_query_com(spad_table, tmp_path):
    com = [0.4, -1.25, 2.0]
    dirs = unit_dirs(50, 2)
    q = query_json(spad_table, dirs, tmp_path, "--com", "0.4,-1.25,2.0")
    assert_matches_query(facetray.Table(spad_table).about(com), q, dirs)


@needs_cli
def test_bicubic_equals_cli_bicubic(spad_table, tmp_path):
    t = facetray.Table(spad_table)
    t.interpolation = "bicubic"
    dirs = unit_dirs(50, 3)
    assert_matches_query(t, query_json(spad_table, dirs, tmp_path, "--bicubic"), dirs)
    with pytest.raises(facetray.InputError, match="bilinear"):
        t.interpolation = "nearest"


@needs_cli
def test_shapes_and_single_direction(spad_table):
    t = facetray.Table(spad_table)
    force, torque = t.srp([0.0, 0.6, 0.8])
    assert force.shape == (3,) and torque.shape == (3,)
    batch_force, _ = t.srp(np.array([[0.0, 0.6, 0.8]]))
    assert batch_force.shape == (1, 3)
    np.testing.assert_array_equal(force, batch_force[0])
    assert t.lit_area([1, 0, 0]).shape == ()
    assert t.lit_area(np.zeros((0, 3))).shape == (0,)
    assert t.errors(unit_dirs(4, 4)).shape == (4, 4)
    with pytest.raises(facetray.InputError, match=r"shape \(3,\) or \(N, 3\)"):
        t.srp(np.zeros((5, 2)))
    info = t.info
    assert info["grid"]["n_az"] * info["grid"]["n_el"] == info["grid"]["directions"]
    assert set(facetray_required()) <= set(info["channels"])
    assert isinstance(info["metadata"], dict)
    assert t.has_basis is False  # SPAD files carry no per-material basis


def facetray_required():
    axes = ("x", "y", "z")
    names = [f"{q}.{v}.{a}" for q in ("srp", "drag") for v in ("force", "torque") for a in axes]
    return names + ["lit_area"]


@needs_cli
def test_million_directions_well_under_a_second(spad_table):
    # The requirement for vectorised calls. CPU time of this process (all threads), so a busy machine
    # does not make it flaky; best of three.
    t = facetray.Table(spad_table)
    dirs = unit_dirs(1_000_000, 5)
    best = float("inf")
    for _ in range(3):
        start = time.process_time()
        force, torque = t.srp(dirs)
        best = min(best, time.process_time() - start)
    assert force.shape == (1_000_000, 3) and np.isfinite(force).all()
    assert best < 1.0, f"srp() on 1e6 directions took {best:.3f} s of CPU"


@needs_cli
def test_errors_carry_the_cli_messages(tmp_path):
    missing = tmp_path / "missing.exr"
    with pytest.raises(facetray.InputError) as e:
        facetray.Table(missing)
    assert str(e.value) == cli_error("query", missing, "--dir", "1,0,0")
    assert isinstance(e.value, ValueError)

    corrupt = tmp_path / "corrupt.exr"
    corrupt.write_bytes(bytes([0x76, 0x2F, 0x31, 0x01]) + b"\x02\x00\x00\x00not really an EXR file" * 4)
    with pytest.raises(facetray.InputError) as e:
        facetray.Table(corrupt)
    assert str(e.value) == cli_error("query", corrupt, "--dir", "1,0,0")
    assert "corrupt.exr" in str(e.value)

    with pytest.raises(facetray.InputError) as e:
        facetray.solve(tmp_path / "nothing.toml", [1, 0, 0])
    assert str(e.value) == cli_error("solve", tmp_path / "nothing.toml", "--dir", "1,0,0")


@needs_cli
def test_unknown_channel_raises(spad_table):
    with pytest.raises(facetray.InputError, match="no_such_channel"):
        facetray.Table(spad_table).channel("no_such_channel", [1, 0, 0])


@needs_cli
def test_solve_equals_cli_solve():
    model = DATA / "models" / "demo-sat.toml"
    dirs = unit_dirs(3, 6)
    args = ["solve", model, "--json", "--pixel", "0.05"]
    for d in dirs:
        args += ["--dir", "%.17g,%.17g,%.17g" % tuple(d)]
    r = cli(*args)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)["results"]
    out = facetray.solve(model, dirs, pixel=0.05)
    for key, (part, what) in {"srp_force": ("srp", "force"), "srp_torque": ("srp", "torque"),
                              "drag_force": ("drag", "force"), "drag_torque": ("drag", "torque")}.items():
        np.testing.assert_allclose(out[key], [x[part][what] for x in res], rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(out["lit_area"], [x["lit_area"] for x in res], rtol=1e-12)
    np.testing.assert_array_equal(out["rays"], [x["rays"] for x in res])
    errors = [[x["error"][k] for k in ("srp_force", "srp_torque", "drag_force", "drag_torque")] for x in res]
    np.testing.assert_allclose(out["errors"], errors, rtol=1e-12, atol=1e-15)
    np.testing.assert_array_equal(out["deepest_stack"], [x["deepest_stack"] for x in res])
    np.testing.assert_array_equal(out["tolerance_met"], [x["tolerance_met"] for x in res])
    assert out["method"] == [x["method"] for x in res]
    assert set(out["method"]) <= {"first-hit", "exact-sum"}
    # Each method on its own, as `--method` gives it; an unknown one is an InputError naming the argument.
    for method in ("first-hit", "exact-sum"):
        r = cli(*(args + ["--method", method]))
        assert r.returncode == 0, r.stderr
        res = json.loads(r.stdout)["results"]
        out = facetray.solve(model, dirs, pixel=0.05, method=method)
        assert out["method"] == [method] * len(dirs)
        np.testing.assert_allclose(out["srp_force"], [x["srp"]["force"] for x in res], rtol=1e-12, atol=1e-14)
    with pytest.raises(facetray.InputError, match="method"):
        facetray.solve(model, dirs, method="fast")
    with pytest.raises(facetray.InputError, match=r"dirs\[1\]"):
        facetray.solve(model, [[1, 0, 0], [0, 0, 0]])


@needs_cli
def test_solve_with_bounces_equals_cli_solve():
    # Reflections followed on: the Python call and `facetray solve --bounces` give the same numbers, and the
    # energy fractions (docs/physics.md, "Energy bookkeeping") add up to 1.
    model = DATA / "models" / "demo-sat.toml"
    dirs = unit_dirs(3, 11)
    args = ["solve", model, "--json", "--pixel", "0.05", "--bounces", "2", "--diffuse-samples", "4"]
    for d in dirs:
        args += ["--dir", "%.17g,%.17g,%.17g" % tuple(d)]
    r = cli(*args)
    assert r.returncode == 0, r.stderr
    res = json.loads(r.stdout)["results"]
    out = facetray.solve(model, dirs, pixel=0.05, bounces=2, diffuse_samples=4)
    np.testing.assert_allclose(out["srp_force"], [x["srp"]["force"] for x in res], rtol=1e-12, atol=1e-14)
    keys = ("retained", "reflected_escaped", "emitted_escaped", "in_flight")
    np.testing.assert_allclose(out["energy"], [[x["energy"][k] for k in keys] for x in res], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(out["energy"].sum(axis=1), 1.0, rtol=0, atol=1e-12)
    assert out["method"] == ["first-hit"] * len(dirs)
    with pytest.raises(facetray.InputError, match="bounces"):
        facetray.solve(model, dirs, bounces=17)


@needs_cli
def test_built_table_equals_cli_and_recombines(built_table, tmp_path):
    t = facetray.Table(built_table)
    dirs = unit_dirs(100, 7)
    assert_matches_query(t, query_json(built_table, dirs, tmp_path), dirs)
    assert t.has_basis
    # Recombining with the coefficients it was built with gives back the same table (the basis is linear).
    materials = json.loads(t.info["metadata"]["materials"])
    coeffs = {m: (materials[m]["specular"], materials[m]["diffuse"], materials[m]["drag_cd"])
              for m in t.info["basis_materials"]}
    same = t.recombined(coeffs)
    for a, b in zip(same.srp(dirs), t.srp(dirs)):
        np.testing.assert_allclose(a, b, rtol=1e-4, atol=1e-6 * np.abs(b).max())
    with pytest.raises(facetray.InputError):
        t.recombined({"no_such_material": (0.1, 0.2, 2.2)})


@needs_cli
def test_recombined_equals_a_rebuild_with_new_coefficients(built_table):
    # Truth: the model built again with the new coefficients (same rays: the seed and geometry are unchanged).
    folder = built_table.parent
    new = {"mli": (0.25, 0.35, 2.4), "cells": (0.02, 0.3, 1.9), "kapton": (0.5, 0.1, 2.6)}
    (folder / "model-new.toml").write_text(model_toml(new))
    rebuilt_path = folder / "sat-new.exr"
    r = cli("build", folder / "model-new.toml", "--out", rebuilt_path, "--step", "30", "--quiet")
    assert r.returncode == 0, r.stderr
    rebuilt = facetray.Table(rebuilt_path)
    mixed = facetray.Table(built_table).recombined(new)
    dirs = unit_dirs(100, 8)
    for a, b in zip(mixed.srp(dirs) + mixed.drag(dirs), rebuilt.srp(dirs) + rebuilt.drag(dirs)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-5 * np.abs(b).max())
