"""Atomic writes of user files."""

import os

import pytest

from hfa.files import write_atomic


def test_text_and_bytes_are_written_and_folders_made(tmp_path):
    path = write_atomic(tmp_path / "a" / "b.txt", "héllo\n")
    assert path.read_text(encoding="utf-8") == "héllo\n"
    write_atomic(path, b"\x00\xff")
    assert path.read_bytes() == b"\x00\xff"
    assert sorted(p.name for p in path.parent.iterdir()) == ["b.txt"]


@pytest.mark.parametrize("victim", ["replace", "fsync"])
def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path, monkeypatch, victim):
    path = write_atomic(tmp_path / "f.json", "old")

    def boom(*args):
        raise OSError("disk full")

    monkeypatch.setattr(os, victim, boom)
    with pytest.raises(OSError, match="disk full"):
        write_atomic(path, "new")
    monkeypatch.undo()
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["f.json"]
