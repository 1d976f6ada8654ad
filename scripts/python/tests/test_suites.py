"""params/suites/perrine2011.csv against Perrine (2011) Tables 3.1-3.4.

The dissertation's text (RINGPATCH_DISSERTATION, or the copy CI lays beside the checkout) is parsed independently of how the CSV was
made: every table row must be in the CSV with the printed M, F, S, Sigma, a (a "-" meaning the
suite's first row), in the column layout of docs/analysis_tables.md; duplicates must point at the first row that is
the same simulation.
"""
import csv
import os
import re
from pathlib import Path

import pytest

from conftest import repository_root

ROOT = repository_root()
CSV = ROOT / "params" / "suites" / "perrine2011.csv"
# The dissertation's text: RINGPATCH_DISSERTATION, else CI's copy beside the checkout.
SEED = Path(os.environ.get("RINGPATCH_DISSERTATION",
                           ROOT.parent / "shared" / "seeds" / "000_0cc7ff57af9a269c.txt"))
CONTRACT = ["index", "merge_limit_vesc", "frag_limit_vesc", "strength_pa", "surface_density",
            "orbit_radius_km", "population"]


def rows():
    with open(CSV) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def table_value(cell):
    cell = cell.strip().replace("$", "")
    if cell == "-":
        return None
    if cell == "Infinite":
        return float("inf")
    power = re.fullmatch(r"10\s*(?:<sup>|\^)\{?(-?\d+)\}?(?:</sup>)?", cell)
    return 10.0 ** int(power.group(1)) if power else float(cell)


def dissertation_tables():
    text = SEED.read_text().splitlines()
    out, first = [], {}
    for line in text:
        cells = line.split("\t")
        if len(cells) != 6 or not re.match(r"^(A|B|<i>a</i>)", cells[0]):
            continue
        index = cells[0].replace("<i>a</i> ", "a").replace("<i>a</i>", "a").strip()
        suite = index.rsplit("-", 1)[0]
        values = [table_value(c) for c in cells[1:]]
        if suite not in first:
            first[suite] = values
        out.append((index, [v if v is not None else f for v, f in zip(values, first[suite])]))
    return out


def test_layout_and_counts():
    table = rows()
    assert list(table[0].keys())[:7] == CONTRACT
    assert len(table) == 107
    assert len({r["index"] for r in table}) == 107
    assert len({r["same_as"] for r in table}) == 99  # "about 100 distinct simulations"
    assert {r["population"] for r in table} == {"mono", "poly"}


@pytest.mark.skipif(not SEED.is_file(), reason="the dissertation text is not here (set RINGPATCH_DISSERTATION)")
def test_every_table_row_with_its_printed_parameters():
    printed = dissertation_tables()
    assert len(printed) == 107
    table = {r["index"]: r for r in rows()}
    for index, (m, f, s, sigma, a) in printed:
        r = table[index]
        assert float(r["merge_limit_vesc"]) == m, index
        assert float(r["frag_limit_vesc"]) == f, index
        assert float(r["strength_pa"]) == s, index
        assert float(r["surface_density"]) == sigma, index
        assert float(r["orbit_radius_km"]) == a, index
        assert r["population"] == ("poly" if "-poly-" in index else "mono"), index


def test_duplicates_are_the_same_simulation():
    table = {r["index"]: r for r in rows()}
    # §3.1: "entries A-M1-mono-7, A-F-mono-3, and A-Sig-mono-5 are the same simulation".
    assert table["A-F-mono-3"]["same_as"] == "A-M1-mono-7"
    assert table["A-Sig-mono-5"]["same_as"] == "A-M1-mono-7"
    # "B-M2-mono-4 and B-F-mono-7 are independent simulations with the same parameters".
    assert table["B-F-mono-7"]["same_as"] == "B-F-mono-7"
    assert table["B-F-mono-7"]["seed"] != table["B-M2-mono-4"]["seed"]
    keys = [k for k in table["A-M1-mono-1"] if k not in ("index", "table", "suite", "same_as")]
    for r in table.values():
        first = table[r["same_as"]]
        assert [r[k] for k in keys] == [first[k] for k in keys], r["index"]
        assert first["same_as"] == first["index"]
