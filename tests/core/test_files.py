import os
import stat

import pytest

from medialedit.core.errors import MedialEditError
from medialedit.core.files import STDOUT, WriteError, transaction, write_atomic, write_text_atomic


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


# ------------------------------------------------------------------ the rules of every write (issue #12, section 1)


def _tree(folder) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file() and not p.is_symlink()}


def test_a_fifo_and_a_folder_are_refused_without_blocking(tmp_path):
    fifo = tmp_path / "out.fifo"
    os.mkfifo(fifo)
    with pytest.raises(WriteError, match="FIFO, not a regular file"):
        write_text_atomic(fifo, "x")  # a write that opened the FIFO would block here forever
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)
    (tmp_path / "dir").mkdir()
    with pytest.raises(WriteError, match="folder, not a regular file"):
        write_text_atomic(tmp_path / "dir", "x")
    assert (tmp_path / "dir").is_dir() and sorted(os.listdir(tmp_path)) == ["dir", "out.fifo"]


@pytest.mark.skipif(os.geteuid() != 0, reason="making a device node needs root")
def test_a_device_node_stays_a_device_node(tmp_path):
    null = tmp_path / "null"
    os.mknod(null, stat.S_IFCHR | 0o666, os.makedev(1, 3))  # a copy of /dev/null
    with pytest.raises(WriteError, match="device node"):
        write_text_atomic(null, "{}")
    assert stat.S_ISCHR(os.lstat(null).st_mode)


def test_a_symlink_is_followed_and_its_target_replaced(tmp_path):
    target = tmp_path / "real.txt"
    target.write_text("old")
    link = tmp_path / "link.txt"
    link.symlink_to(target.name)
    write_text_atomic(link, "new")
    assert link.is_symlink() and os.readlink(link) == "real.txt"
    assert target.read_text() == "new"
    dangling = tmp_path / "dangling.txt"
    dangling.symlink_to("created.txt")
    write_text_atomic(dangling, "made")
    assert (tmp_path / "created.txt").read_text() == "made" and dangling.is_symlink()


def test_a_symlink_loop_is_named(tmp_path):
    (tmp_path / "a").symlink_to("b")
    (tmp_path / "b").symlink_to("a")
    with pytest.raises(WriteError, match="symlink loop"):
        write_text_atomic(tmp_path / "a", "x")


def test_an_output_that_is_an_input_is_refused_also_through_links(tmp_path):
    src = tmp_path / "in.png"
    src.write_bytes(b"picture")
    (tmp_path / "alias.png").symlink_to(src.name)
    os.link(src, tmp_path / "hard.png")
    for out in (src, tmp_path / "alias.png", tmp_path / "hard.png", tmp_path / "." / "in.png"):
        with pytest.raises(WriteError, match="input"):
            write_text_atomic(out, "x", inputs=[src])
    assert src.read_bytes() == b"picture"


def test_two_outputs_that_are_one_file_are_refused_and_nothing_is_written(tmp_path):
    (tmp_path / "link.json").symlink_to("x.json")
    with pytest.raises(WriteError, match="same file"):
        with transaction() as tx:
            tx.reserve(tmp_path / "x.json", "-o")
            tx.reserve(tmp_path / "link.json", "--json")
    assert not (tmp_path / "x.json").exists()


def test_new_files_follow_the_umask_and_replaced_files_keep_their_mode(tmp_path):
    old = os.umask(0o027)
    try:
        write_text_atomic(tmp_path / "new.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(os.stat(tmp_path / "new.txt").st_mode) == 0o640
    kept = tmp_path / "kept.txt"
    kept.write_text("old")
    kept.chmod(0o604)
    write_text_atomic(kept, "new")
    assert stat.S_IMODE(os.stat(kept).st_mode) == 0o604 and kept.read_text() == "new"


@pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to another owner needs root")
def test_as_root_a_replaced_file_keeps_its_owner(tmp_path):
    kept = tmp_path / "theirs.txt"
    kept.write_text("old")
    os.chown(kept, 12345, 23456)
    write_text_atomic(kept, "new")
    st = os.stat(kept)
    assert (st.st_uid, st.st_gid) == (12345, 23456) and kept.read_text() == "new"


def test_a_read_only_file_is_refused(tmp_path):
    ro = tmp_path / "ro.txt"
    ro.write_text("keep me")
    ro.chmod(0o444)
    with pytest.raises(WriteError, match="read-only"):
        write_text_atomic(ro, "new")
    assert ro.read_text() == "keep me" and os.listdir(tmp_path) == ["ro.txt"]


def test_an_empty_name_is_a_clear_message():
    with pytest.raises(WriteError, match="file name is empty"):
        write_text_atomic("", "x")


def test_several_outputs_all_or_none_when_a_later_one_fails(tmp_path):
    (tmp_path / "a.txt").write_text("earlier a")
    before = _tree(tmp_path)
    with pytest.raises(WriteError, match="does not exist"):
        with transaction():
            write_text_atomic(tmp_path / "a.txt", "new a")
            write_text_atomic(tmp_path / "b.txt", "new b")
            write_text_atomic(tmp_path / "missing" / "c.txt", "c")
    assert _tree(tmp_path) == before
    with transaction():
        write_text_atomic(tmp_path / "a.txt", "new a")
        write_text_atomic(tmp_path / "b.txt", "new b")
        assert (tmp_path / "a.txt").read_text() == "earlier a"  # nothing is in place before the commit
    assert _tree(tmp_path) == {"a.txt": b"new a", "b.txt": b"new b"}


def test_a_failed_rename_restores_the_files_already_replaced(tmp_path, monkeypatch):
    (tmp_path / "a.txt").write_text("earlier a")
    before = _tree(tmp_path)
    real_replace = os.replace
    calls = []

    def second_fails(src, dst):
        calls.append(dst)
        if len(calls) == 2:
            raise OSError(5, "Input/output error")
        return real_replace(src, dst)

    monkeypatch.setattr(os, "replace", second_fails)
    with pytest.raises(WriteError, match="Input/output error"):
        with transaction():
            write_text_atomic(tmp_path / "a.txt", "new a")
            write_text_atomic(tmp_path / "b.txt", "new b")
    monkeypatch.undo()
    assert _tree(tmp_path) == before


def test_dash_is_standard_output_only_when_asked(tmp_path, capsys, monkeypatch):
    with transaction(stdout=STDOUT):
        write_text_atomic("-", "to stdout\n")
    assert capsys.readouterr().out == "to stdout\n"
    with pytest.raises(WriteError, match="only one output"):
        with transaction(stdout=STDOUT) as tx:
            tx.reserve("-", "--json")
            tx.reserve("-", "--svg")
    monkeypatch.chdir(tmp_path)
    write_text_atomic("-", "a file named -")  # outside the command line, '-' is just a name
    assert (tmp_path / "-").read_text() == "a file named -"
