"""Outputs: every writer (bixel, pixel, SVG, overlay files) goes through the one atomic
writer, which refuses destinations that are not regular files this user may write, keeps a
replaced file's mode and writes through links; the CLI refuses an output that is one of its
inputs or has the wrong extension for what it writes."""

from __future__ import annotations

import contextlib
import os
import shutil
import socket
import stat
import tempfile
from pathlib import Path

import numpy as np
import pytest

import bixels
from bixels import _core, cli
from bixels.pixels import TIFF_ROWS, write_pixel_strips
from support.bixel_files import edge_image

ROOT = os.geteuid() == 0
NOBODY = 65534


def _strips(path):
    a = np.full((TIFF_ROWS + 3, 4, 3), 0.5, np.float32)
    write_pixel_strips(path, a.shape, (a[y:y + TIFF_ROWS] for y in range(0, len(a), TIFF_ROWS)))


# Every writer of the package, with an output name it takes.
WRITERS = {
    "bixels": ("a.bxl", lambda p: bixels.write(p, edge_image())),
    "png": ("a.png", lambda p: bixels.write_pixels(p, np.full((4, 5, 3), 0.5))),
    "jpeg": ("a.jpg", lambda p: bixels.write_pixels(p, np.full((4, 5, 3), 0.5))),
    "tiff": ("a.tif", lambda p: bixels.write_pixels(p, np.full((4, 5, 3), 0.5))),
    "tiff strips": ("a.tiff", _strips),
    "exr pixels": ("a.exr", lambda p: bixels.write_pixels(p, np.full((4, 5, 3), 0.5))),
    "svg": ("a.svg", lambda p: bixels.boundaries_to_svg(edge_image(), p)),
    "overlay": ("a.png", lambda p: bixels.overlay(edge_image(), p, scale=2)),
}


@pytest.fixture(params=list(WRITERS))
def writer(request):
    return WRITERS[request.param]


def others(folder: Path, *keep: str) -> list[str]:
    """What is in folder besides the named entries: temporaries left behind, for one."""
    return sorted(p.name for p in folder.iterdir() if p.name not in keep)


# The one writer ----------------------------------------------------------------------


def test_python_writers_use_the_core_writer():
    import bixels.overlay
    import bixels.pixels
    import bixels.svg
    assert bixels.pixels.atomic_write is _core.atomic_write
    assert bixels.svg.atomic_write is _core.atomic_write
    with pytest.raises(ImportError):
        import bixels.atomic  # noqa: F401  (the Python writer is gone)


def test_atomic_write_gives_a_fresh_hidden_temporary_and_renames_it(tmp_path):
    seen = []

    def put(tmp):
        st = os.lstat(tmp)
        seen.append((Path(tmp).name, stat.S_ISREG(st.st_mode), st.st_size))
        Path(tmp).write_bytes(b"new")

    _core.atomic_write(tmp_path / "a.dat", put, "data file")
    (name, regular, size), = seen
    assert name.startswith(".a.dat.tmp-") and regular and size == 0
    assert (tmp_path / "a.dat").read_bytes() == b"new" and others(tmp_path, "a.dat") == []


def test_a_link_planted_at_the_old_predictable_name_is_not_followed(tmp_path):
    """The strip TIFF writer once opened '.NAME.tmp-PID' without O_EXCL."""
    victim = tmp_path / "victim"
    victim.write_bytes(b"keep me")
    planted = tmp_path / f".a.tiff.tmp-{os.getpid()}"
    planted.symlink_to(victim)
    _strips(tmp_path / "a.tiff")
    assert victim.read_bytes() == b"keep me" and planted.is_symlink()
    assert bixels.read_pixels(tmp_path / "a.tiff").shape == (TIFF_ROWS + 3, 4, 3)


def test_a_temporary_swapped_for_a_link_while_written_is_not_installed(tmp_path):
    """A writer reopens the temporary by name: if the name no longer leads to the file
    created, commit refuses rather than renaming someone's link into place."""
    victim = tmp_path / "victim"
    victim.write_bytes(b"keep me")

    def swap(tmp):
        os.unlink(tmp)
        os.symlink(victim, tmp)

    with pytest.raises(bixels.BixelsFileError, match="a.dat.*was replaced"):
        _core.atomic_write(tmp_path / "a.dat", swap, "data file")
    assert not os.path.lexists(tmp_path / "a.dat") and victim.read_bytes() == b"keep me"
    assert others(tmp_path, "victim") == []


def test_a_failing_callback_names_the_file_and_leaves_nothing(tmp_path):
    def fail(tmp):
        raise OSError(28, "No space left on device")

    with pytest.raises(bixels.BixelsFileError, match=r"cannot write data file '.*a.dat': No space left"):
        _core.atomic_write(tmp_path / "a.dat", fail, "data file")
    assert others(tmp_path) == []


# Destinations that are not regular files -----------------------------------------------


def make_fifo(path: Path):
    os.mkfifo(path)


def make_folder(path: Path):
    path.mkdir()


def make_socket(path: Path):
    s = socket.socket(socket.AF_UNIX)
    s.bind(str(path))
    s.close()


def make_device(path: Path):
    """A copy of /dev/null's node (as `mknod fake_null c 1 3`): root only."""
    if not ROOT:
        pytest.skip("mknod needs root")
    os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))


@pytest.mark.parametrize("make, kind", [(make_fifo, "FIFO"), (make_folder, "folder"), (make_socket, "socket"),
                                        (make_device, "character device")])
def test_an_output_that_is_not_a_regular_file_is_refused_and_kept(tmp_path, writer, make, kind):
    name, write = writer
    out = tmp_path / name
    make(out)
    mode = os.lstat(out).st_mode
    with pytest.raises(bixels.BixelsFileError, match=f"{name}.*{kind}"):
        write(out)
    assert os.lstat(out).st_mode == mode and others(tmp_path, name) == []


def test_a_link_to_a_device_is_refused(tmp_path):
    make_fifo(tmp_path / "fifo")
    (tmp_path / "a.png").symlink_to(tmp_path / "fifo")
    with pytest.raises(bixels.BixelsFileError, match="FIFO"):
        bixels.write_pixels(tmp_path / "a.png", np.zeros((2, 2)))
    assert stat.S_ISFIFO(os.stat(tmp_path / "a.png").st_mode) and (tmp_path / "a.png").is_symlink()


# Links ---------------------------------------------------------------------------------


def test_a_link_is_written_through_and_stays_a_link(tmp_path, writer):
    name, write = writer
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    target = elsewhere / ("real" + Path(name).suffix)
    target.write_bytes(b"old")
    target.chmod(0o640)
    link = tmp_path / name
    link.symlink_to(os.path.relpath(target, tmp_path))
    write(link)
    assert link.is_symlink() and target.read_bytes() != b"old"
    assert target.stat().st_mode & 0o777 == 0o640
    assert others(tmp_path, name, "elsewhere") == [] and others(elsewhere, target.name) == []


def test_a_dangling_link_is_refused(tmp_path, writer):
    name, write = writer
    link = tmp_path / name
    link.symlink_to(tmp_path / "nowhere")
    with pytest.raises(bixels.BixelsFileError, match="symbolic link to a missing file"):
        write(link)
    assert link.is_symlink() and not (tmp_path / "nowhere").exists() and others(tmp_path, name) == []


# Modes and owners ----------------------------------------------------------------------


@pytest.mark.parametrize("mode", [0o600, 0o640, 0o660, 0o604])
def test_a_replaced_file_keeps_its_mode(tmp_path, writer, mode):
    name, write = writer
    out = tmp_path / name
    out.write_bytes(b"old")
    out.chmod(mode)
    write(out)
    assert out.read_bytes() != b"old" and out.stat().st_mode & 0o777 == mode


def test_new_files_follow_the_umask(tmp_path, writer):
    name, write = writer
    old = os.umask(0o027)
    try:
        write(tmp_path / name)
    finally:
        os.umask(old)
    assert (tmp_path / name).stat().st_mode & 0o777 == 0o640


@pytest.mark.skipif(not ROOT, reason="giving a file to another user needs root")
def test_root_replacing_a_users_file_keeps_its_owner(tmp_path, writer):
    name, write = writer
    out = tmp_path / name
    out.write_bytes(b"old")
    os.chown(out, NOBODY, NOBODY)
    write(out)
    st = out.stat()
    assert (st.st_uid, st.st_gid) == (NOBODY, NOBODY) and out.read_bytes() != b"old"


@contextlib.contextmanager
def unprivileged_folder():
    """A folder this test may write in, and a context to act in as an ordinary user: root
    becomes nobody (effective ids), for whom a file's mode bits count."""
    if not ROOT:
        folder = Path(tempfile.mkdtemp())
        try:
            yield folder, contextlib.nullcontext
        finally:
            shutil.rmtree(folder, ignore_errors=True)
        return

    @contextlib.contextmanager
    def as_nobody():
        os.setegid(NOBODY)
        os.seteuid(NOBODY)
        try:
            yield
        finally:
            os.seteuid(0)
            os.setegid(0)

    folder = Path(tempfile.mkdtemp(dir="/tmp"))
    try:
        os.chown(folder, NOBODY, NOBODY)
        yield folder, as_nobody
    finally:
        shutil.rmtree(folder, ignore_errors=True)


def test_a_file_the_user_may_not_write_is_refused(writer):
    """A 444 file in a folder the user may write in was replaced silently (rename needs only
    the folder): it is refused, as open(2) would refuse it."""
    name, write = writer
    with unprivileged_folder() as (folder, as_user):
        out = folder / name
        out.write_bytes(b"read only")
        out.chmod(0o444)
        if ROOT:
            os.chown(out, NOBODY, NOBODY)
        with as_user(), pytest.raises(bixels.BixelsFileError, match=f"{name}.*read-only"):
            write(out)
        assert out.read_bytes() == b"read only" and others(folder, name) == []


@pytest.mark.skipif(not ROOT, reason="root's own rule")
def test_root_may_replace_a_read_only_file_which_stays_read_only(tmp_path, writer):
    name, write = writer
    out = tmp_path / name
    out.write_bytes(b"old")
    out.chmod(0o444)
    write(out)
    assert out.read_bytes() != b"old" and out.stat().st_mode & 0o777 == 0o444


# The command line ----------------------------------------------------------------------


@pytest.fixture
def files(tmp_path: Path, monkeypatch) -> Path:
    """in.bxl (with boundaries), its pixels px.png, a field f.exr, b.svg; the CLI runs here."""
    img = edge_image()
    bixels.write(tmp_path / "in.bxl", img)
    bixels.write_pixels(tmp_path / "px.png", bixels.render(img, 1))
    bixels.write_pixels(tmp_path / "f.exr", np.zeros((img.height, img.width, 2)))
    bixels.boundaries_to_svg(img, tmp_path / "b.svg")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def fails(capsys, *args: str) -> str:
    """Runs the CLI, which must fail with one line 'bixels: error: ...'; returns that line."""
    assert cli.main(list(args)) == 1
    err = capsys.readouterr().err
    assert err.startswith("bixels: error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    return err


def snapshot(folder: Path) -> dict:
    return {p.name: (p.is_symlink(), p.read_bytes() if p.is_file() else None) for p in folder.iterdir()}


@pytest.mark.parametrize("args, output, source", [
    (["boundaries", "in.bxl", "-o", "in.svg"], "in.svg", "in.bxl"),  # in.svg: a link to in.bxl
    (["overlay", "in.bxl", "-o", "in.png"], "in.png", "in.bxl"),  # in.png: a link to in.bxl
    (["resize", "in.bxl", "--scale", "2", "-o", "in.bxl"], "in.bxl", "in.bxl"),
    (["warp", "in.bxl", "--rotate", "5", "-o", "in.bxl"], "in.bxl", "in.bxl"),
    (["warp", "in.bxl", "--field", "f.exr", "-o", "f.exr"], "f.exr", "f.exr"),
    (["render", "in.bxl", "-o", "px.exr"], "px.exr", "in.bxl"),  # px.exr: a hard link to in.bxl
    (["make", "px.png", "-b", "b.svg", "-o", "px.bxl"], "px.bxl", "px.png"),  # px.bxl: a link to px.png
    (["make", "px.png", "--mask", "px.png", "-o", "m.bxl"], "m.bxl", "px.png"),  # m.bxl: a link to px.png
])
def test_an_output_that_is_an_input_is_refused(files, capsys, args, output, source):
    if output != source and not (files / output).exists():
        if output == "px.exr":
            os.link(files / source, files / output)
        else:
            (files / output).symlink_to(source)
    before = snapshot(files)
    err = fails(capsys, *args)
    assert f"'{output}'" in err and f"'{source}'" in err and "input" in err, err
    assert snapshot(files) == before


@pytest.mark.parametrize("args, expected", [
    (["boundaries", "in.bxl", "-o", "x.png"], ".svg"),
    (["overlay", "in.bxl", "-o", "x.jpg"], ".png"),
    (["resize", "in.bxl", "--scale", "2", "-o", "r.png"], ".bxl"),
    (["make", "px.png", "-b", "b.svg", "-o", "x.png"], ".bxl"),
    (["make", "px.png", "-o", "x.exr"], ".bxl"),
    (["render", "in.bxl", "-o", "r.bxl"], ".png, .jpg, .jpeg, .tif, .tiff, .exr"),
    (["render", "in.bxl", "-o", "r.svg"], ".png, .jpg, .jpeg, .tif, .tiff, .exr"),
    (["warp", "in.bxl", "--rotate", "5", "-o", "w.svg"], ".png, .jpg, .jpeg, .tif, .tiff, .exr, .bxl"),
])
def test_an_output_extension_that_does_not_match_what_is_written_is_refused(files, capsys, args, expected):
    before = snapshot(files)
    err = fails(capsys, *args)
    assert f"'{args[-1]}'" in err and expected in err, err
    assert snapshot(files) == before


def test_the_pixel_extensions_are_one_list():
    assert cli.OUTPUTS["render"][1] == bixels.pixels.EXTENSIONS
    assert set(bixels.pixels.EXTENSIONS) == {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".exr"}


@pytest.mark.parametrize("args, output", [
    (["render", "in.bxl", "-o", "out.png"], "out.png"),
    (["boundaries", "in.bxl", "-o", "out.svg"], "out.svg"),
    (["overlay", "in.bxl", "-o", "out.png"], "out.png"),
    (["resize", "in.bxl", "--scale", "2", "-o", "out.bxl"], "out.bxl"),
])
def test_the_cli_refuses_a_fifo_output_in_one_line(files, capsys, args, output):
    os.mkfifo(files / output)
    err = fails(capsys, *args)
    assert output in err and "FIFO" in err, err
    assert stat.S_ISFIFO(os.lstat(files / output).st_mode)


def test_the_cli_writes_through_a_link_to_an_earlier_output(files):
    (files / "real.png").write_bytes(b"old")
    (files / "out.png").symlink_to("real.png")
    assert cli.main(["-q", "render", "in.bxl", "-o", "out.png"]) == 0
    assert (files / "out.png").is_symlink() and bixels.read_pixels(files / "real.png").shape[2] == 3
