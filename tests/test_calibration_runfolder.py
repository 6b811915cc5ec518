"""One run, one folder state (issue 11 item 4): a run killed while it writes leaves the previous complete run
or the new one, never a mix, and no temporary file in the output folder; the next run removes what it left."""
import json
import os
import signal
import subprocess
import sys
import textwrap

import pytest

from calibration import runfolder
from calibration.pipeline import run
from calibration.scene import load_scene
from common.io import TEMP_GLOB, is_temporary, temporaries, write_text

from scenes import CONTACT_TOML, SETA_TOML

FE = "[fe]\nelements = 12\nfit_levels = 3\n[region]\nn = 30\n"
OUTPUTS = ["stiffness", "region"]


def scene_file(tmp_path, modulus, name):
    text = SETA_TOML.replace("modulus = 1600000000.0", f"modulus = {modulus!r}") + CONTACT_TOML + FE
    text += f"[outputs]\nwanted = {OUTPUTS!r}\n"
    p = tmp_path / name
    p.write_text(text)
    return str(p)


# the child: run B into OUT and SIGKILL itself at the chosen point of the write stage
CHILD = textwrap.dedent("""
    import os, signal, sys
    import common.io, calibration.runfolder as rf
    from calibration.pipeline import run
    from calibration.scene import load_scene

    scene, out, point = sys.argv[1], sys.argv[2], sys.argv[3]
    die = lambda: os.kill(os.getpid(), signal.SIGKILL)
    if point.startswith(("file", "cache")):  # inside the n-th atomic write of the outputs (or the cache),
        # its temporary file half written
        n, count, real = int(point.lstrip("filecah")), [0], common.io.atomic
        def atomic(path, writer):
            if (rf.STAGING_MARK in path) == point.startswith("file"):
                count[0] += 1
            if count[0] == n:
                def half(tmp):
                    open(tmp, "wb").write(b"half")
                    die()
                return real(path, half)
            return real(path, writer)
        common.io.atomic = atomic
    elif point == "swap":  # the manifest and the carried entries are in place, not swapped yet
        rf._exchange = lambda a, b: die()
    elif point == "cleanup":  # swapped, the previous run not removed yet
        real_rmtree = rf.shutil.rmtree
        rf.shutil.rmtree = lambda *a, **k: die()
    run(load_scene(scene), out)
""")


def run_id(out):
    return json.loads((out / "summary.json").read_text())["run_id"]


def files_of(out):
    return sorted(os.path.relpath(os.path.join(r, f), out) for r, _, fs in os.walk(out) for f in fs
                  if ".cache" not in r and f != "user.txt")


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Run A into OUT (with a file of the user's in it) and the files run B writes on its own."""
    tmp = tmp_path_factory.mktemp("runs")
    a, b = scene_file(tmp, 1.6e9, "a.toml"), scene_file(tmp, 2.4e9, "b.toml")
    ref_b = tmp / "ref-b"
    run(load_scene(b), ref_b)
    return tmp, a, b, files_of(ref_b)


@pytest.mark.parametrize("point", ["cache1", "file1", "file7", "swap", "cleanup"])
def test_a_run_killed_while_writing_leaves_one_complete_run(runs, tmp_path, point):
    tmp, a, b, b_files = runs
    out = tmp_path / "out"
    run(load_scene(a), out)
    (out / "user.txt").write_text("mine")
    id_a, a_files = run_id(out), files_of(out)
    env = {**os.environ, "MPLBACKEND": "Agg"}
    p = subprocess.run([sys.executable, "-c", CHILD, b, str(out), point], env=env, capture_output=True)
    assert p.returncode == -signal.SIGKILL, p.stderr.decode()[-2000:]
    assert runfolder.verify(str(out)) == []  # one run, every file as its manifest says
    if point == "cleanup":  # the swap had happened: the new run is complete
        assert run_id(out) != id_a and files_of(out) == b_files
    else:
        assert run_id(out) == id_a and files_of(out) == a_files
    assert (out / "user.txt").read_text() == "mine"
    # a kill while the cache stores an FE result leaves its temporary in OUT/.cache; the outputs never do
    assert temporaries(out) == ([] if point != "cache1" else temporaries(out / ".cache")) and \
        (point != "cache1" or len(temporaries(out)) == 1)
    # the next run removes what the killed one left in and beside OUT
    run(load_scene(a), out)
    assert [e for e in os.listdir(tmp_path) if e != "out"] == []
    assert runfolder.verify(str(out)) == [] and temporaries(tmp_path) == []


def test_stale_temporaries_in_the_folder_are_removed_by_the_next_run(runs, tmp_path):
    tmp, a, _, _ = runs
    out = tmp_path / "out"
    run(load_scene(a), out)
    stale = out / "vtk" / ".seta_0003.seta-tmp.abcd1234.vtu"
    stale.parent.mkdir(exist_ok=True)
    stale.write_text("half")
    assert is_temporary(stale.name) and temporaries(out) == [str(stale)]
    run(load_scene(a), out)
    assert temporaries(out) == []


def test_a_changed_file_fails_verification(runs, tmp_path):
    tmp, a, b, _ = runs
    out = tmp_path / "out"
    run(load_scene(a), out)
    other = tmp_path / "other"
    run(load_scene(b), other)
    (out / "stiffness.csv").write_bytes((other / "stiffness.csv").read_bytes())  # a mix, by hand
    assert runfolder.verify(str(out)) == ["stiffness.csv: changed since the run"]


def test_the_writer_names_its_temporaries_by_the_exported_pattern(tmp_path):
    """The leftover-file tests look for TEMP_GLOB: the names the writer really makes must match it."""
    seen = []

    def writer(tmp):
        seen.append(os.path.basename(tmp))
        open(tmp, "w").write("x")

    import common.io

    common.io.atomic(str(tmp_path / "a.vtu"), writer)
    assert len(seen) == 1 and is_temporary(seen[0]) and seen[0].startswith(".a.") and seen[0].endswith(".vtu")
    assert tmp_path.glob(TEMP_GLOB) is not None and not is_temporary("a.vtu") and not is_temporary(".cache")
    write_text(str(tmp_path / "b.json"), "{}")
    assert temporaries(tmp_path) == []


def test_a_folder_that_holds_the_working_directory_is_filled_in_place(runs, tmp_path, monkeypatch):
    """``seta run --out .``: swapping the folder would leave the shell in a removed directory; the files are moved
    in instead, the previous run's outputs removed, the manifest last."""
    tmp, a, b, b_files = runs
    out = tmp_path / "here"
    run(load_scene(a), out)
    (out / "user.txt").write_text("mine")
    monkeypatch.chdir(out)
    inode = os.stat(out).st_ino
    run(load_scene(b), ".")
    assert os.stat(out).st_ino == inode and os.path.samefile(os.getcwd(), out)
    assert runfolder.verify(str(out)) == [] and files_of(out) == b_files
    assert (out / "user.txt").read_text() == "mine" and temporaries(out) == []
