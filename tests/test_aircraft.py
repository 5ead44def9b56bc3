"""Aircraft files, the loader's messages, aerodynamic models and the atmosphere."""

import math
import re
import shutil

import numpy as np
import pytest

from aircraft import (
    DEG,
    AircraftFileError,
    Atmosphere,
    AtmosphereError,
    UnknownAircraftError,
    load_aircraft,
    load_aircraft_file,
    shipped_aircraft_files,
    shipped_aircraft_names,
)

REPORT_TABLE = {  # SPEC section 3: C_La/deg, alpha_0L, C_D0, K, alpha_e, W, T, T/W, S
    "F-4": (0.058, -2.0, 0.092, 0.13, 0, 58000, 30000, 0.52, 530),
    "A-10": (0.100, -1.5, 0.098, 0.13, -5, 41000, 14000, 0.34, 506),
    "F-15": (0.071, -2.53, 0.064, 0.13, 0, 56000, 40000, 0.71, 608),
    "F-16": (0.077, -5.0, 0.070, 0.13, 0, 35000, 20000, 0.57, 300),
}


def test_shipped_aircraft_carry_the_report_data():
    assert shipped_aircraft_names() == ["F-4", "A-10", "F-15", "F-16"]
    for name, (cla, a0, cd0, k, ae, w, t, tw, s) in REPORT_TABLE.items():
        ac = load_aircraft(name)
        assert (ac.aero.cl_alpha_per_deg, ac.aero.alpha_zero_lift_deg, ac.aero.cd0, ac.aero.k_induced) == (
            cla, a0, cd0, k)
        assert ac.thrust_angle_rad == pytest.approx(ae * DEG)
        assert (ac.weight_lb, ac.thrust_lb, ac.nominal_tw, ac.wing_area_ft2) == (w, t, tw, s)
        assert ac.pitch is not None and ac.iyy_slug_ft2 > 0
        assert all(src.strip() for src in ac.sources.values())


def test_names_are_forgiving_and_paths_work(tmp_path):
    assert load_aircraft("f15").name == load_aircraft("F-15").name == "F-15"
    copy = tmp_path / "mine.toml"
    shutil.copy(shipped_aircraft_files()["f16"], copy)
    assert load_aircraft(str(copy)).name == "F-16"
    with pytest.raises(UnknownAircraftError, match="unknown aircraft 'F-22': choose one of F-4, A-10, F-15, F-16"):
        load_aircraft("F-22")


def _broken(tmp_path, old, new):
    text = shipped_aircraft_files()["f16"].read_text()
    assert old in text
    path = tmp_path / "broken.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old, new, message", [
    ('cd0 = { value = 0.070,', 'cd0 = { value = -0.070,', r"aero\.cd0: value -0\.07 out of range: allowed >= 0"),
    ('cd0 = { value = 0.070, source = "report 2.5 aerodynamic table" }', 'cd0 = 0.070',
     r"aero\.cd0: must be \{ value = <number>, source"),
    ('cd0 = { value = 0.070, source = "report 2.5 aerodynamic table" }', 'cd0 = { value = 0.070, source = "" }',
     r"aero\.cd0: source must be a non-empty string"),
    ('k_induced =', 'k_induce =', r"aero\.k_induce: unknown field"),
    ('wing_area_ft2 = { value = 300,', 'wing_area_ft2 = { value = "300",',
     r"geometry\.wing_area_ft2: value must be a finite number, got '300'"),
    ('model = "analytic"', 'model = "magic"', r"aero\.model: got 'magic'; allowed: analytic, table"),
    ('[geometry]', '[geometry', r"not valid TOML"),
    ('schema = 1', 'schema = 2', r"schema: must be 1"),
    ('delta_rate_deg_s = { value = 60,', 'delta_rate_deg_s = { value = 0,', r"pitch\.delta_rate_deg_s: value 0"),
])
def test_broken_files_name_the_field(tmp_path, old, new, message):
    with pytest.raises(AircraftFileError, match=message):
        load_aircraft_file(_broken(tmp_path, old, new))


def test_missing_field_and_missing_table(tmp_path):
    path = _broken(tmp_path, 'mean_chord_ft = { value = 11.32, source = "JSBSim 1.3.3 aircraft/f16/f16.xml metrics '
                             'chord" }', "")
    with pytest.raises(AircraftFileError, match=r"geometry\.mean_chord_ft: missing"):
        load_aircraft_file(path)
    table = tmp_path / "t.toml"
    table.write_text(shipped_aircraft_files()["f15"].read_text())
    with pytest.raises(AircraftFileError, match=r"pitch\.table: data file .* not found"):
        load_aircraft_file(table)


def test_tabulated_aero_from_csv(tmp_path):
    """A table file made from the analytic F-16 gives back the same coefficients."""
    f16 = load_aircraft("F-16")
    alpha = np.arange(-10.0, 30.01, 1.0)
    cl, cd = f16.aero.coefficients(alpha * DEG)
    (tmp_path / "aero.csv").write_text("alpha_deg,cl,cd\n" + "\n".join(
        f"{a:g},{x:.15g},{y:.15g}" for a, x, y in zip(alpha, cl, cd, strict=True)))
    text = shipped_aircraft_files()["f16"].read_text()
    start = text.index("[aero]")
    end = text.index("[pitch]")
    aero = ('[aero]\nmodel = "table"\ninterpolation = "cubic"\n'
            'table = { file = "aero.csv", source = "test: the analytic F-16 tabulated" }\n\n')
    text = text[:start] + aero + text[end:]
    (tmp_path / "tab.toml").write_text(text)
    tab = load_aircraft_file(tmp_path / "tab.toml")
    a = np.linspace(-9.5, 29.5, 57) * DEG
    np.testing.assert_allclose(tab.aero.coefficients(a), f16.aero.coefficients(a), rtol=1e-12, atol=1e-14)
    bad = tmp_path / "aero.csv"
    bad.write_text("alpha_deg,cl,cd\n0,0.1,0.02\n0,0.2,0.03\n")
    (tmp_path / "tab.toml").write_text(text.replace('interpolation = "cubic"\n', ""))
    with pytest.raises(AircraftFileError, match="alpha_deg must increase strictly"):
        load_aircraft_file(tmp_path / "tab.toml")


def test_f15_pitch_table_interpolates_its_rows():
    f15 = load_aircraft("F-15")
    cm = f15.pitch.moment
    assert cm.cm(15 * DEG, 0.0, 0.0) == pytest.approx(-0.1469)
    assert cm.cm(15 * DEG, -26 * DEG, 0.0) == pytest.approx(-0.1469 + 0.0081 * 26)
    assert cm.cm(12.5 * DEG, 0.0, 0.0) == pytest.approx(0.5 * (-0.0840 - 0.1469))
    assert cm.cm_delta(10 * DEG, -5 * DEG) == pytest.approx(-0.0081 / DEG, rel=1e-9)


def test_standard_atmosphere():
    assert Atmosphere().density_slug_ft3 == 0.0023769
    # ISA at 10,000 ft: sigma 0.7385 (standard tables)
    assert Atmosphere(10000.0).density_ratio == pytest.approx(0.7385, abs=2e-4)
    hot = Atmosphere(0.0, 15.0)
    assert hot.density_ratio == pytest.approx(288.15 / 303.15, rel=1e-12)
    with pytest.raises(AtmosphereError, match=re.escape("`altitude_ft` 50000 ft is not allowed: it must be in "
                                                        "[-1000, 36089] ft")):
        Atmosphere(50000.0)
    with pytest.raises(AtmosphereError, match=re.escape("`temp_offset_c` 80 C is not allowed: it must be in [-60, 60] "
                                                        "C")):
        Atmosphere(0.0, 80.0)
    assert math.isfinite(Atmosphere(-1000.0, -40).density_slug_ft3)
