"""ringpatch.units against the values Perrine (2011) prints and against the C++ validate line."""
import math
import re

import pytest

from conftest import repository_root
from ringpatch import units

MASS = 4 / 3 * math.pi * 500.0  # a 1 m particle of 0.5 g/cm^3


def test_escape_speed_of_the_fiducial_particle():
    # Table 3.1 caption: 0.53 mm/s; §3.1: 2 v_esc = 1.06 mm/s.
    assert units.escape_speed(MASS, 1.0) == pytest.approx(0.53e-3, abs=0.005e-3)
    assert 2 * units.escape_speed(MASS, 1.0) == pytest.approx(1.06e-3, abs=0.005e-3)


def test_critical_wavelengths_of_the_patches():
    # §3.1: 880 x 350 m (A) and 695 x 280 m (B) are 10 x 4 critical wavelengths.
    assert units.critical_wavelength(500, units.orbital_frequency(1.3653e8)) == pytest.approx(88.0, abs=1.0)
    assert units.critical_wavelength(1000, units.orbital_frequency(1.0e8)) == pytest.approx(69.75, abs=0.75)


def test_strengths_and_impact_pressure():
    # §1.4 (beta = 1e-3: 100 Pa in the code ~ 1e5 Pa lab) and Appendix A.2 (25,000 Pa / 25 Pa).
    assert units.lab_strength(100, 1e-3) == pytest.approx(1e5, rel=1e-3)
    assert units.impact_pressure(1.0, 500, 0.5e-3, 1e-3, 0.01) == pytest.approx(25000, rel=1e-3)
    assert units.impact_pressure(1.0, 500, 0.5e-3, 2.0, 0.01) == pytest.approx(25)
    assert units.impact_speed_for_pressure(25, 1.0, 500, 2.0, 0.01) == pytest.approx(0.5e-3)


def test_hill_radius_and_toomre():
    planet = units.SATURN_GM / units.GRAVITATIONAL_CONSTANT
    salo = 0.82 * (5.69e26 / planet) ** (1 / 3) * (500 / 900) ** (1 / 3) * 1.3653
    assert units.hill_radius_ratio(MASS, MASS, planet, 1.3653e8, 2.0) == pytest.approx(salo, rel=0.01)
    omega = units.orbital_frequency(1.3653e8)
    assert units.toomre_q(3.36 * units.GRAVITATIONAL_CONSTANT * 500 / omega, omega, 500) == pytest.approx(1.0)


def test_python_and_cpp_agree(run_ringpatch, tmp_path):
    # `ringpatch validate` prints the same scales from the C++ functions.
    params = repository_root() / "params" / "a_ring_aggregates.toml"
    out = run_ringpatch(["validate", params], cwd=tmp_path).stdout
    line = next(l for l in out.splitlines() if l.startswith("# scales"))
    numbers = {}
    for name, value in re.findall(r"(v_esc|v_shear|lambda_crit|r_h) ([0-9.e+-]+)", line):
        numbers.setdefault(name, value)  # the first: "(v_esc / v_shear 1.44)" is the ratio
    omega = units.orbital_frequency(1.3653e8)
    planet = units.SATURN_GM / units.GRAVITATIONAL_CONSTANT
    assert float(numbers["v_esc"]) == pytest.approx(1e3 * units.escape_speed(MASS, 1.0), rel=1e-3)
    assert float(numbers["v_shear"]) == pytest.approx(1e3 * units.shear_speed(omega, 2.0), rel=1e-3)
    assert float(numbers["lambda_crit"]) == pytest.approx(units.critical_wavelength(500, omega), rel=1e-3)
    assert float(numbers["r_h"]) == pytest.approx(units.hill_radius_ratio(MASS, MASS, planet, 1.3653e8, 2.0),
                                                  rel=2e-3)
