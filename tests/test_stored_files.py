"""Files a run stores are data from outside (sparsecoord.archive, ResultsStore, RunResult.load,
replay DIR KEY): confined to their results folder, regular, bounded before they inflate, and
every failure a ValueError naming the file and the field."""

import io
import json
import os
import zipfile

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import sparsecoord
from sparsecoord import archive
from sparsecoord.cli import main
from sparsecoord.experiments.store import ResultsStore


@pytest.fixture(scope="module")
def kept(tmp_path_factory):
    """A results folder with one run that kept its policy."""
    out = tmp_path_factory.mktemp("kept")
    assert main(["bench", "--learners", "cq", "--games", "TTG", "--runs", "1", "--episodes", "50",
                 "--eval-episodes", "3", "--workers", "1", "--no-report", "--progress", "0", "--keep-policies",
                 "--out", str(out)]) == 0
    return out


def rewritten(folder, tmp_path, **fields):
    """A copy of ``folder``'s runs.jsonl (in ``tmp_path``) with the record's fields replaced."""
    target = tmp_path / "copy"
    target.mkdir()
    for sub in ("curves", "policies"):
        (target / sub).mkdir()
        for f in (folder / sub).iterdir():
            (target / sub / f.name).write_bytes(f.read_bytes())
    record = json.loads((folder / "runs.jsonl").read_text().splitlines()[0])
    record.update(fields)
    (target / "runs.jsonl").write_text(json.dumps(record) + "\n")
    return target, record


@pytest.mark.parametrize("name", ["../elsewhere.npz", "/etc/passwd", "policies/../../outside.npz"])
def test_a_records_path_outside_its_folder_is_refused(kept, tmp_path, name, capsys):
    policy = json.loads((kept / "runs.jsonl").read_text().splitlines()[0])["policy"]
    (tmp_path / "elsewhere.npz").write_bytes((kept / policy).read_bytes())  # a real policy, out of bounds
    folder, record = rewritten(kept, tmp_path, policy=name)
    with pytest.raises(ValueError, match="lies outside"):
        ResultsStore(folder).load_policy(record)
    assert main(["replay", str(folder), record["key"], "--quiet"]) == 2
    assert "lies outside" in capsys.readouterr().err


def test_a_link_out_of_the_folder_is_refused_and_a_fifo_does_not_hang(kept, tmp_path):
    folder, record = rewritten(kept, tmp_path)
    outside = tmp_path / "outside.npz"
    outside.write_bytes((folder / record["policy"]).read_bytes())
    (folder / "policies" / "link.npz").symlink_to(outside)
    with pytest.raises(ValueError, match="lies outside"):
        ResultsStore(folder).load_policy({**record, "policy": "policies/link.npz"})
    os.mkfifo(folder / "policies" / "fifo.npz")
    with pytest.raises(ValueError, match="is not a regular file"):
        ResultsStore(folder).load_policy({**record, "policy": "policies/fifo.npz"})


def test_an_archive_is_refused_before_it_inflates_past_the_bound(tmp_path, monkeypatch):
    path = tmp_path / "bomb.npz"
    np.savez_compressed(path, zeros=np.zeros(2_000_000))  # 16 MB of zeros in a few kB
    assert path.stat().st_size < 100_000
    monkeypatch.setattr(sparsecoord.limits, "MAX_ARCHIVE_BYTES", 1_000_000)
    with pytest.raises(ValueError, match=r"would inflate to 16,000,\d+ bytes, more than the 1,000,000 allowed"):
        archive.read_arrays(path, "curves file")
    with pytest.raises(ValueError, match="bomb.npz: the run saved by RunResult.save would inflate"):
        sparsecoord.RunResult.load(path)


def zipped(members):
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for name, data in members.items():
            z.writestr(name, data)
    return buffer.getvalue()


def npy(array):
    buffer = io.BytesIO()
    np.save(buffer, array)
    return buffer.getvalue()


GOOD_META = {"format": 1, "learner": "cq", "game": "TTG", "seed": 3, "params": {}, "summary": {}}


@pytest.mark.parametrize("content, message", [
    (b"", "not an .npz archive"),
    (b"PK\x03\x04 cut short", "damaged run saved by RunResult.save"),
    (zipped({"x.npy": npy(np.zeros(2))}), "no 'meta' member"),
    (zipped({"meta.npy": npy(np.array("{not json"))}), "'meta' is not JSON"),
    (zipped({"meta.npy": npy(np.array("[1, 2]"))}), "'meta' is not a JSON object"),
    (zipped({"meta.npy": npy(np.array(json.dumps({**GOOD_META, "seed": "3"})))}), "field 'seed' must be a JSON int"),
    (zipped({"meta.npy": npy(np.array(json.dumps({**GOOD_META, "seed": -1})))}), "seed must be in"),
    (zipped({"meta.npy": npy(np.array(json.dumps({**GOOD_META, "summary": []})))}), "field 'summary' must be"),
])
def test_a_damaged_saved_run_is_a_value_error_naming_the_file_and_field(tmp_path, content, message):
    path = tmp_path / "run.npz"
    path.write_bytes(content)
    with pytest.raises(ValueError, match=message) as caught:
        sparsecoord.RunResult.load(path)
    assert str(path) in str(caught.value)


@given(st.binary(max_size=300))
@settings(max_examples=60, deadline=None)
def test_any_bytes_load_as_a_run_or_raise_value_error(tmp_path_factory, content):
    path = tmp_path_factory.mktemp("any") / "run.npz"
    path.write_bytes(content)
    with pytest.raises(ValueError):
        sparsecoord.RunResult.load(path)


def test_replay_of_a_record_without_config_names_the_field(kept, tmp_path, capsys):
    folder, record = rewritten(kept, tmp_path, config={"game": "TTG"})
    assert main(["replay", str(folder), record["key"], "--quiet"]) == 2
    assert "config field 'max_steps' is missing or of the wrong type" in capsys.readouterr().err


# -- the files a sweep leaves: any tool's modes, and no lock file (issue 26) ------------------------
import stat
import subprocess
import sys
import textwrap


def folder_files(folder):
    return sorted(p for p in folder.rglob("*") if p.is_file())


@pytest.mark.parametrize("umask", [0o022, 0o002, 0o077])
def test_a_results_folder_is_written_with_the_umasks_modes_and_no_lock_left(tmp_path, umask):
    out = tmp_path / "out"
    previous = os.umask(umask)
    try:
        assert main(["bench", "--learners", "cq", "--games", "TTG", "--runs", "1", "--episodes", "20",
                     "--eval-episodes", "2", "--workers", "1", "--progress", "0", "--keep-policies",
                     "--out", str(out)]) == 0
    finally:
        os.umask(previous)
    files = folder_files(out)
    names = {str(p.relative_to(out)).split(os.sep)[0] for p in files}
    assert {"manifest.json", "runs.jsonl", "curves", "policies"} <= names, names
    modes = {str(p.relative_to(out)): oct(stat.S_IMODE(p.stat().st_mode)) for p in files}
    assert set(modes.values()) == {oct(0o666 & ~umask)}, modes
    directories = [out, out / "curves", out / "policies"]
    assert {oct(stat.S_IMODE(d.stat().st_mode)) for d in directories} == {oct(0o777 & ~umask)}
    assert not [p for p in out.rglob(".*")], "a lock or temporary file is left"


def test_the_lock_is_removed_however_the_sweep_ends(tmp_path):
    store = ResultsStore(tmp_path)
    with store.writing():
        assert (tmp_path / ".lock").is_file()
        with pytest.raises(ValueError, match="another sweep is writing to"):
            with ResultsStore(tmp_path).writing():
                pass
    assert not (tmp_path / ".lock").exists()
    with pytest.raises(KeyboardInterrupt):
        with store.writing():
            raise KeyboardInterrupt
    assert not (tmp_path / ".lock").exists()
    (tmp_path / ".lock").write_text("")  # left by a sweep that was killed: taken over, then removed
    with store.writing():
        pass
    assert not (tmp_path / ".lock").exists()


def test_a_sweep_that_opened_the_lock_before_its_removal_does_not_share_the_directory(tmp_path):
    import fcntl

    store = ResultsStore(tmp_path)
    with store.writing():
        late = open(tmp_path / ".lock", "a")  # a second sweep's open, before the first one ends
    # the first sweep has removed the file: the late one's flock succeeds on the removed file ...
    fcntl.flock(late.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
    late.close()
    # ... so a sweep checks that it locked the file the directory holds; here a third one does
    with store.writing():
        with pytest.raises(ValueError, match="another sweep is writing to"):
            with ResultsStore(tmp_path).writing():
                pass


def test_another_process_holding_the_directory_is_refused_until_it_ends(tmp_path):
    holder = subprocess.Popen(
        [sys.executable, "-c", textwrap.dedent(f"""
            import sys
            from sparsecoord.experiments.store import ResultsStore
            with ResultsStore({str(tmp_path)!r}).writing():
                print("held", flush=True)
                sys.stdin.readline()
        """)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
        env={**os.environ, "SKBUILD_EDITABLE_VERBOSE": "0"})
    try:
        assert holder.stdout.readline().strip().endswith("held")
        with pytest.raises(ValueError, match="another sweep is writing to"):
            with ResultsStore(tmp_path).writing():
                pass
    finally:
        holder.communicate("\n", timeout=120)
    assert holder.returncode == 0 and not (tmp_path / ".lock").exists()
    with ResultsStore(tmp_path).writing():
        pass
    assert not (tmp_path / ".lock").exists()


arrays = st.dictionaries(st.sampled_from(["arps", "collisions", "steps", "meta", "a.b"]),
                         st.one_of(st.integers(0, 6).map(lambda n: np.arange(n, dtype=np.float64).reshape(-1, 1)),
                                   st.integers(1, 5).map(lambda n: np.ones((n, 3), dtype=np.int32)),
                                   st.text(max_size=8).map(np.array)), max_size=4)


@given(arrays, st.booleans(), st.booleans())
@settings(max_examples=60, deadline=None)
def test_read_arrays_reads_what_numpy_load_reads(tmp_path_factory, stored, compressed, some):
    path = tmp_path_factory.mktemp("arrays") / "curves.npz"
    (np.savez_compressed if compressed else np.savez)(path, **stored)
    names = ["arps", "missing", "a.b"] if some else None
    got = archive.read_arrays(path, "curves file", names=names)
    with np.load(path, allow_pickle=False) as data:
        expected = {k: data[k] for k in (data.files if names is None else [n for n in names if n in data.files])}
    assert list(got) == list(expected)
    for key, value in expected.items():
        assert got[key].dtype == value.dtype and np.array_equal(got[key], value)


def test_an_archive_member_that_is_no_array_or_a_pickle_is_damaged(tmp_path):
    path = tmp_path / "curves.npz"
    path.write_bytes(zipped({"arps.npy": b"not an array"}))
    with pytest.raises(ValueError, match=r"curves.npz: damaged curves file \(ValueError"):
        archive.read_arrays(path, "curves file")
    np.savez(path, objects=np.array([{"a": 1}], dtype=object))
    with pytest.raises(ValueError, match=r"curves.npz: damaged curves file \(ValueError: .*pickle"):
        archive.read_arrays(path, "curves file")


@given(arrays)
@settings(max_examples=40, deadline=None)
def test_written_arrays_are_what_savez_compressed_stores(tmp_path_factory, stored):
    folder = tmp_path_factory.mktemp("written")
    with open(folder / "ours.npz", "wb") as handle:
        archive.write_arrays(handle, stored)
    np.savez_compressed(folder / "numpy.npz", **stored)
    with np.load(folder / "ours.npz", allow_pickle=False) as ours, np.load(folder / "numpy.npz") as theirs:
        assert ours.files == theirs.files
        for key in theirs.files:
            assert ours[key].dtype == theirs[key].dtype and np.array_equal(ours[key], theirs[key])
    assert archive.read_arrays(folder / "ours.npz", "curves file").keys() == stored.keys()
