import os

import pytest

from medialedit.core.errors import MedialEditError
from medialedit.core.files import write_atomic, write_text_atomic


def test_write_replaces_whole_file_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")
    write_text_atomic(target, "new content")
    assert target.read_text() == "new content"
    assert os.listdir(tmp_path) == ["out.txt"]


def test_failure_while_writing_keeps_the_earlier_file(tmp_path):
    target = tmp_path / "out.bin"
    target.write_bytes(b"earlier")

    def explode(f):
        f.write(b"half")
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError):
        write_atomic(target, explode)
    assert target.read_bytes() == b"earlier"
    assert os.listdir(tmp_path) == ["out.bin"]


def test_missing_folder_is_a_user_error(tmp_path):
    with pytest.raises(MedialEditError, match="does not exist"):
        write_text_atomic(tmp_path / "nope" / "x.txt", "x")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_read_only_folder_keeps_the_earlier_file(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("earlier")
    tmp_path.chmod(0o500)
    try:
        with pytest.raises(MedialEditError, match="cannot write"):
            write_text_atomic(target, "new")
    finally:
        tmp_path.chmod(0o700)
    assert target.read_text() == "earlier"


def test_full_disk_keeps_the_earlier_file(tmp_path, monkeypatch):
    target = tmp_path / "out.txt"
    target.write_text("earlier")

    def no_space(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", no_space)
    with pytest.raises(MedialEditError, match="No space left"):
        write_text_atomic(target, "new")
    assert target.read_text() == "earlier"
    assert os.listdir(tmp_path) == ["out.txt"]


def test_permission_denied_keeps_the_earlier_file(tmp_path, monkeypatch):
    # As root (CI) chmod cannot make a folder read-only, so refuse the temporary file the way the OS would.
    import tempfile

    target = tmp_path / "out.txt"
    target.write_text("earlier")

    def denied(*args, **kwargs):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(tempfile, "mkstemp", denied)
    with pytest.raises(MedialEditError, match="Permission denied"):
        write_text_atomic(target, "new")
    assert target.read_text() == "earlier"
