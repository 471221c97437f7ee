"""`facetray export --format netcdf` (docs/netcdf.md) read back with xarray: every channel equals the table's
(through the bit-exact CSV export), `.sel(az=, el=, method="nearest")` equals `facetray query` at grid nodes, and
the CF attributes and the model hash are there. Needs FACETRAY_EXE and /usr/bin/python3 with Debian's xarray and
netCDF4; CTest's python_netcdf_export sets FACETRAY_EXE and FACETRAY_NETCDF (tests/extra.cmake)."""
import csv
import json
import os
import pathlib
import subprocess

import pytest

HERE = pathlib.Path(__file__).resolve().parent
EXE = os.environ.get("FACETRAY_EXE", "")
BUILT_WITH_NETCDF = os.environ.get("FACETRAY_NETCDF", "1") == "1"

pytestmark = pytest.mark.skipif(not EXE or not os.access(EXE, os.X_OK), reason="FACETRAY_EXE is not set")

try:
    import numpy as np
    import xarray as xr
    import netCDF4  # noqa: F401  (the engine xarray opens NetCDF-4 with)

    MISSING = ""
except ImportError as e:  # CI installs python3-xarray and python3-netcdf4 (scripts/setup.sh): this is local only
    MISSING = f"xarray/netCDF4 not importable ({e}); install python3-xarray python3-netcdf4"

needs_xarray = pytest.mark.skipif(bool(MISSING), reason=MISSING or "-")
needs_netcdf = pytest.mark.skipif(not BUILT_WITH_NETCDF, reason="facetray built without NetCDF")

CUBE_OBJ = "".join("v %r %r %r\n" % (x, y, z) for z in (-0.5, 0.5) for y in (-0.5, 0.5) for x in (-0.5, 0.5)) + \
    "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n"
MODEL = """name = "netcdf-test-sat"
reference_point = [0.05, -0.1, 0.02]
[materials.mli]
specular = 0.1
diffuse = 0.5
drag_cd = 2.2
[materials."solar.cells"]
specular = 0.05
diffuse = 0.15
drag_cd = 2.0
[[components]]
name = "bus"
mesh = "bus.obj"
material = "mli"
[[components]]
name = "wing"
mesh = "wing.obj"
material = "solar.cells"
back_material = "mli"
[rays]
pixel = 0.02
"""


def cli(*args):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    """A cube-and-wing table with basis and error channels, different az and el steps (30 and 15 degrees)."""
    folder = tmp_path_factory.mktemp("netcdf")
    (folder / "bus.obj").write_text(CUBE_OBJ)
    (folder / "wing.obj").write_text("v -0.4 0.8 -0.6\nv 0.4 0.8 -0.6\nv 0.4 0.8 0.6\nv -0.4 0.8 0.6\nf 1 2 3 4\n")
    (folder / "model.toml").write_text(MODEL)
    out = folder / "sat.exr"
    r = cli("build", folder / "model.toml", "--out", out, "--az-step", "30", "--el-step", "15", "--basis", "--quiet")
    assert r.returncode == 0, r.stderr
    return out


@pytest.fixture(scope="module")
def exported(table):
    out = table.with_suffix(".nc")
    r = cli("export", table, "--format", "netcdf", "--out", out)
    assert r.returncode == 0, r.stderr
    return out


@pytest.mark.skipif(BUILT_WITH_NETCDF, reason="facetray built with NetCDF")
def test_without_netcdf_the_export_is_refused(table, tmp_path):
    r = cli("export", table, "--format", "netcdf", "--out", tmp_path / "t.nc")
    assert r.returncode == 2 and "built without NetCDF" in r.stderr, r.stderr
    assert not (tmp_path / "t.nc").exists()


@needs_netcdf
@needs_xarray
def test_layout_and_channels_equal_the_table(table, exported, tmp_path):
    csv_path = tmp_path / "t.csv"
    assert cli("export", table, "--format", "csv", "--out", csv_path).returncode == 0
    with open(csv_path) as f:
        rows = list(csv.reader(line for line in f if not line.startswith("#")))
    title, rows = rows[0], rows[1:]
    columns = {name: np.array([float(r[k]) for r in rows], dtype=np.float32) for k, name in enumerate(title)}
    with xr.open_dataset(exported) as ds:
        assert dict(ds.sizes) == {"el": 13, "az": 13, "xyz": 3}
        np.testing.assert_array_equal(ds.az.values, np.arange(-180, 181, 30.0))
        np.testing.assert_array_equal(ds.el.values, np.arange(-90, 91, 15.0))
        assert list(ds.xyz.values) == ["x", "y", "z"]
        assert ds.srp_force.dims == ("az", "el", "xyz") and ds.lit_area.dims == ("az", "el")
        seen = set()
        for name, var in ds.data_vars.items():
            if name == "dir":
                continue
            channels = var.attrs["facetray_channels"].split(" ")
            seen.update(channels)
            for a, c in enumerate(channels):
                values = var.values[..., a] if len(channels) == 3 else var.values
                assert values.dtype == np.float32
                # CSV rows: el-major from -90, azimuth fastest: the (az, el) array transposed, then flattened
                np.testing.assert_array_equal(values.T.reshape(-1), columns[c], err_msg=f"{name} {c}")
        assert seen == set(title[5:])  # every table channel, once
        for a, axis in enumerate("xyz"):
            np.testing.assert_allclose(ds.dir.values[..., a].T.reshape(-1), columns["dir_" + axis], atol=1e-15)
        # basis channels of a material with a dot in its name
        assert ds.basis_solar_cells_specular_force.attrs["facetray_channels"].startswith("basis.solar.cells.")


@needs_netcdf
@needs_xarray
def test_sel_nearest_equals_query_at_nodes(table, exported):
    nodes = [(-180, -90), (-150, -45), (0, 0), (30, 15), (90, 60), (120, -75), (180, 90), (-60, 30)]
    with xr.open_dataset(exported) as ds:
        dirs = [ds.dir.sel(az=az, el=el).values for az, el in nodes]
        r = cli("query", table, *sum((["--dir", "%.17g,%.17g,%.17g" % tuple(d)] for d in dirs), []), "--json")
        assert r.returncode == 0, r.stderr
        results = json.loads(r.stdout)["results"]
        worst = 0.0
        for (az, el), res in zip(nodes, results):
            # a little off the node: nearest still picks it
            at = dict(az=az + 4.0 * (1 if az < 180 else -1), el=el + 2.0 * (1 if el < 90 else -1), method="nearest")
            for var, key in (("srp_force", ("srp", "force")), ("srp_torque", ("srp", "torque")),
                             ("drag_force", ("drag", "force")), ("drag_torque", ("drag", "torque"))):
                got = ds[var].sel(**at).values.astype(np.float64)
                want = np.array(res[key[0]][key[1]])
                np.testing.assert_allclose(got, want, rtol=2e-7, atol=1e-7, err_msg=f"{var} at {az}, {el}")
                worst = max(worst, float(np.max(np.abs(got - want))))
            np.testing.assert_allclose(float(ds.lit_area.sel(**at)), res["lit_area"], rtol=2e-7, atol=1e-7)
        print(f"sel(method='nearest') vs facetray query at {len(nodes)} nodes: max |diff| {worst:.3g}")


@needs_netcdf
@needs_xarray
def test_attributes(table, exported):
    info = json.loads(cli("info", table, "--json").stdout)
    with xr.open_dataset(exported) as ds:
        g = ds.attrs
        assert g["Conventions"] == "CF-1.8"
        assert g["model_hash"] == info["metadata"]["model_hash"] and len(g["model_hash"]) == 16
        assert json.loads(g["solver_settings"]) == json.loads(info["metadata"]["solver_settings"])
        assert g["model_name"] == "netcdf-test-sat" and "netcdf-test-sat" in g["title"]
        assert g["facetray_version"] == info["written_by"]
        assert "export sat.exr --format netcdf" in g["history"]
        assert g["az_step_deg"] == 30 and g["el_step_deg"] == 15
        np.testing.assert_array_equal(g["reference_point"], info["reference_point"])
        for var, units in (("srp_force", "m2"), ("srp_torque", "m3"), ("drag_force", "m2"), ("drag_torque", "m3"),
                           ("lit_area", "m2"), ("error_srp_force", "m2"), ("error_drag_torque", "m3"),
                           ("basis_mli_absorb_torque", "m3")):
            assert ds[var].attrs["units"] == units, var
            assert ds[var].attrs["long_name"] and ds[var].attrs["description"]
        assert ds.az.attrs["units"] == "degrees" and ds.el.attrs["units"] == "degrees"
        assert ds.az.attrs["long_name"] and ds.el.attrs["long_name"]


@needs_netcdf
def test_errors_leave_no_file(table, tmp_path):
    r = cli("export", table, "--format", "netcdf", "--out", tmp_path / "missing" / "t.nc")
    assert r.returncode == 2 and "t.nc" in r.stderr, r.stderr
    r = cli("export", table, "--format", "netcdf", "--out", tmp_path / "t.nc", "--sign", "stk")
    assert r.returncode == 2 and "--sign" in r.stderr
    assert list(tmp_path.iterdir()) == []
    # an existing file is replaced whole
    (tmp_path / "t.nc").write_text("old")
    assert cli("export", table, "--format", "netcdf", "--out", tmp_path / "t.nc").returncode == 0
    assert (tmp_path / "t.nc").read_bytes()[:4] == b"\x89HDF"
    assert [p.name for p in tmp_path.iterdir()] == ["t.nc"]


def test_xarray_present_or_reported():
    """CI must run the checks above: the skip reason is printed (pytest -rs) and CTest marks the test skipped."""
    if MISSING:
        pytest.skip(MISSING)
