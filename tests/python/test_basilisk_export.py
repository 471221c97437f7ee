"""`facetray solve/export --format basilisk-xml` (docs/basilisk-xml.md) read back with a real XML parser
(xml.etree.ElementTree, the one Basilisk's own SRPLookupTableHandler uses), against Basilisk's cube_lookup.xml and
the analytic cube facet law. Standard library only. Needs FACETRAY_EXE; CTest's python_basilisk_export sets it
(tests/extra.cmake)."""
import math
import os
import pathlib
import subprocess
import xml.etree.ElementTree as ET

import pytest

HERE = pathlib.Path(__file__).resolve().parent
DATA = pathlib.Path(os.environ.get("FACETRAY_TEST_DATA", HERE.parent / "data"))
EXE = os.environ.get("FACETRAY_EXE", "")
C = 299792458.0
P_CUBE = 1372.5398 / C  # the flux cube_lookup.xml was made with (tests/data/README.md)

pytestmark = pytest.mark.skipif(not EXE or not os.access(EXE, os.X_OK), reason="FACETRAY_EXE is not set")


def cli(*args):
    return subprocess.run([EXE, *map(str, args)], capture_output=True, text=True, timeout=600)


def cli_error(*args):
    """The message of an InputError (exit status 2)."""
    r = cli(*args)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    assert r.stderr.startswith("facetray: error: "), r.stderr
    return r.stderr


def read_lookup(path):
    """(sHat, force, torque) lists the way Basilisk's parser fills them: children of the three groups by index."""
    root = ET.parse(path).getroot()
    assert root.tag == "srp_values"
    assert [child.tag for child in root] == ["sHatBValues", "forceBValues", "torqueBValues"]
    out = []
    for group, element in (("sHatBValues", "sHat_B"), ("forceBValues", "force_B"), ("torqueBValues", "torque_B")):
        nodes = list(root.find(group))
        rows = [None] * len(nodes)
        for node in nodes:
            assert node.tag == element
            values = {v.tag: float(v.text) for v in node}
            assert sorted(values) == ["value_1", "value_2", "value_3"]
            rows[int(node.attrib["index"])] = (values["value_1"], values["value_2"], values["value_3"])
        assert None not in rows, f"{group}: indices are not 0..N-1"
        out.append(rows)
    assert len(out[0]) == len(out[1]) == len(out[2])
    return out


def cube_obj(half):
    v = [(x, y, z) for z in (-half, half) for y in (-half, half) for x in (-half, half)]
    faces = ["1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"]  # outward winding
    return "".join("v %r %r %r\n" % p for p in v) + "".join(f"f {f}\n" for f in faces)


def write_cube(folder, rho_s, rho_d, reference_point=(0.0, 0.0, 0.0)):
    """Basilisk's cube: 2 m, centred on the origin, one material (tests/solver/test_solver_validation.cpp)."""
    (folder / "cube.obj").write_text(cube_obj(1.0))
    (folder / "cube.toml").write_text(
        'name = "basilisk-cube"\nunits = "m"\nreference_point = [%r, %r, %r]\n' % tuple(reference_point)
        + f"[materials.m]\nspecular = {rho_s}\ndiffuse = {rho_d}\ndrag_cd = 2.2\n"
        + '[[components]]\nname = "body"\nmesh = "cube.obj"\nmaterial = "m"\n')
    return folder / "cube.toml"


def facet_law(s, rho_s, rho_d, about):
    """F/P and T/P on the 2 m cube centred on the origin, summed over lit faces (docs/physics.md)."""
    force, torque = [0.0] * 3, [0.0] * 3
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = [0.0] * 3
            n[axis] = sign
            c = s[axis] * sign
            if c <= 0:
                continue
            f = [-4.0 * c * ((1 - rho_s) * s[k] + (2 * rho_s * c + 2.0 / 3.0 * rho_d) * n[k]) for k in range(3)]
            arm = [n[k] - about[k] for k in range(3)]  # face centre minus the reference point
            t = [arm[1] * f[2] - arm[2] * f[1], arm[2] * f[0] - arm[0] * f[2], arm[0] * f[1] - arm[1] * f[0]]
            force = [force[k] + f[k] for k in range(3)]
            torque = [torque[k] + t[k] for k in range(3)]
    return force, torque


def test_solve_reproduces_cube_lookup(tmp_path):
    ref_s, ref_f, ref_t = read_lookup(DATA / "basilisk" / "cube_lookup.xml")
    assert len(ref_s) == 200
    dirs = tmp_path / "dirs.txt"
    dirs.write_text("".join("%.17g,%.17g,%.17g\n" % s for s in ref_s))
    out = tmp_path / "cube.xml"
    r = cli("solve", write_cube(tmp_path, 0.2, 0.3), "--dirs", dirs, "--format", "basilisk-xml",
            "--solar-flux", "1372.5398", "--out", out)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stdout and "200 directions" in r.stdout
    s, f, t = read_lookup(out)
    assert len(s) == 200
    worst_f = worst_t = worst_s = 0.0
    for i in range(200):
        for k in range(3):
            worst_s = max(worst_s, abs(s[i][k] - ref_s[i][k]))
            worst_f = max(worst_f, abs(f[i][k] - ref_f[i][k]))
            worst_t = max(worst_t, abs(t[i][k] - ref_t[i][k]))
    print(f"cube_lookup: max |dsHat| {worst_s:.3g}, max |dF| {worst_f:.3g} N, max |dT| {worst_t:.3g} N m")
    assert worst_s < 1e-15  # the directions come back as given (normalised)
    assert worst_f < 1e-10
    assert worst_t < 1e-10


def test_solve_xml_numbers_round_trip(tmp_path):
    """The file holds the shortest text that reads back to the solver's double: it equals solve --json times P."""
    import json

    model = write_cube(tmp_path, 0.2, 0.3, (0.1, -0.2, 0.3))
    out = tmp_path / "two.xml"
    args = ["solve", model, "--dir", "0.3,-0.5,0.8", "--dir", "-1,0.2,0.1", "--format", "basilisk-xml", "--out", out]
    r = cli(*args, "--json")
    assert r.returncode == 0, r.stderr
    results = json.loads(r.stdout)["results"]  # stdout stays pure JSON with --format
    s, f, t = read_lookup(out)
    p = 1361.0 / C  # the default flux
    for i, res in enumerate(results):
        assert list(s[i]) == res["dir"]
        assert list(f[i]) == [p * v for v in res["srp"]["force"]]
        assert list(t[i]) == [p * v for v in res["srp"]["torque"]]
    assert "1361" in out.read_text().split("<srp_values>")[0]  # the flux is noted in the header comment


def test_table_export_matches_facet_law_and_grid(tmp_path):
    rho_s, rho_d, about = 0.6, 0.2, (0.1, -0.2, 0.3)
    model = write_cube(tmp_path, rho_s, rho_d, about)
    table = tmp_path / "cube.exr"
    r = cli("build", model, "--az-step", "30", "--el-step", "15", "--out", table, "--quiet")
    assert r.returncode == 0, r.stderr
    out = tmp_path / "cube.xml"
    r = cli("export", table, "--format", "basilisk-xml", "--out", out, "--solar-flux", "1400")
    assert r.returncode == 0, r.stderr
    s, f, t = read_lookup(out)
    n_az, n_el = 13, 13
    assert len(s) == n_az * n_el
    p = 1400.0 / C
    worst_f = worst_t = 0.0
    for j in range(n_el):
        for i in range(n_az):
            k = j * n_az + i  # el-major from el = -90, azimuth fastest from -180 (TableData order)
            az, el = math.radians(-180 + 30 * i), math.radians(-90 + 15 * j)
            expect = (math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el))
            assert max(abs(s[k][a] - expect[a]) for a in range(3)) < 1e-15, (i, j, s[k])
            if abs(math.degrees(el)) < 90 and abs(math.degrees(az)) < 180:  # az/el read back where defined
                assert abs(math.degrees(math.atan2(s[k][1], s[k][0])) - (-180 + 30 * i)) < 1e-9
                assert abs(math.degrees(math.asin(s[k][2])) - (-90 + 15 * j)) < 1e-9
            force, torque = facet_law(s[k], rho_s, rho_d, about)
            worst_f = max(worst_f, max(abs(f[k][a] - p * force[a]) for a in range(3)))
            worst_t = max(worst_t, max(abs(t[k][a] - p * torque[a]) for a in range(3)))
    print(f"table export vs facet law: max |dF| {worst_f:.3g} N, max |dT| {worst_t:.3g} N m (P = {p:.6g} Pa)")
    # Table values are 32-bit floats (relative 6e-8) of forces up to ~10 m^2 per unit P.
    assert worst_f < 1e-6 * 10 * p
    assert worst_t < 1e-6 * 10 * p


def test_errors_are_clear_and_leave_no_file(tmp_path):
    model = write_cube(tmp_path, 0.2, 0.3)
    table = tmp_path / "cube.exr"
    assert cli("build", model, "--step", "45", "--out", table, "--quiet").returncode == 0
    out = tmp_path / "out.xml"
    msg = cli_error("export", table, "--format", "basilisk", "--out", out)
    assert "--format" in msg and "basilisk-xml" in msg and "netcdf" in msg and "csv" in msg
    for flux in ("0", "-1361", "inf", "nan"):
        r = cli("export", table, "--format", "basilisk-xml", "--out", out, "--solar-flux", flux)
        assert r.returncode != 0 and "--solar-flux" in r.stderr, (flux, r.stderr)
        r = cli("solve", model, "--dir", "1,0,0", "--format", "basilisk-xml", "--out", out, "--solar-flux", flux)
        assert r.returncode != 0 and "--solar-flux" in r.stderr, (flux, r.stderr)
    assert "--solar-flux" in cli_error("export", table, "--format", "csv", "--out", tmp_path / "t.csv",
                                       "--solar-flux", "1361")
    assert "--out" in cli_error("solve", model, "--dir", "1,0,0", "--format", "basilisk-xml")
    assert "--format" in cli_error("solve", model, "--dir", "1,0,0", "--format", "json", "--out", out)
    assert "--out" in cli_error("solve", model, "--dir", "1,0,0", "--out", out)
    assert "--solar-flux" in cli_error("solve", model, "--dir", "1,0,0", "--solar-flux", "1361")
    # A SPAD drag file has no SRP: its zero-filled srp channels must not become a Basilisk table.
    msg = cli_error("export", DATA / "spad" / "JWST-10cm1R.spo", "--spad-kind", "drag", "--format", "basilisk-xml",
                    "--out", out)
    assert "drag-only" in msg
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if ".tmp-" in p.name]
    # An unwritable place: an error naming the file, nothing left behind.
    msg = cli_error("export", table, "--format", "basilisk-xml", "--out", tmp_path / "missing" / "t.xml")
    assert "t.xml" in msg
