"""Output writers (taichi_flap/core/output.py): whole files or nothing."""
import os

import pytest

from taichi_flap.core import output


def test_atomic_write_replaces_the_whole_file(tmp_path):
    p = tmp_path / "a" / "summary.json"
    output.atomic_write(p, "first version, long text\n")
    output.atomic_write(p, "second\n")
    assert p.read_text() == "second\n"
    assert os.listdir(p.parent) == ["summary.json"]


def test_an_interrupted_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch):
    """If the write fails half-way, the previous file is intact and no temporary is left."""
    p = tmp_path / "timeseries.csv"
    output.atomic_write(p, "old,complete\n")

    def broken_replace(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(output.os, "replace", broken_replace)
    with pytest.raises(KeyboardInterrupt):
        output.atomic_write(p, "new,partial")
    assert p.read_text() == "old,complete\n"
    assert os.listdir(tmp_path) == ["timeseries.csv"]


def test_write_csv_writes_the_rows_under_their_header_and_leaves_out_other_keys(tmp_path):
    import csv

    rows = [{"name": "a", "abs": 1.5, "modes": [1, 2]}, {"name": "b", "abs": 0.25}]
    output.write_csv(tmp_path / "t.csv", rows, ["name", "abs"])
    with open(tmp_path / "t.csv", newline="") as f:
        got = list(csv.DictReader(f))
    assert got == [{"name": "a", "abs": "1.5"}, {"name": "b", "abs": "0.25"}]
    output.write_csv(tmp_path / "u.csv", rows[1:])        # the first row's keys by default
    assert (tmp_path / "u.csv").read_text() == "name,abs\nb,0.25\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv", "u.csv"]
