"""The Python package on archives the real binary makes (MV_BINARY, default build/motionvocab).

Expected values come from the files themselves (the stream's own attributes, the CMU take's
frame count) or from invariants the C++ side guarantees (samples mix their exemplars with
weights that sum to 1; transition rows are normalised counts), not from this package.
"""

import os
import shutil
import subprocess

import h5py
import numpy as np
import pytest

import motionvocab as mv

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("MV_BINARY", os.path.join(REPO, "build", "motionvocab"))
SAMPLE = os.path.join(REPO, "data", "sample")


def motionvocab(*args):
    done = subprocess.run([BINARY, "--quiet", *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return done


@pytest.fixture(scope="module")
def workdir():
    base = os.environ.get("MV_TEST_TMP_DIR") or os.path.join(REPO, "build", "tests", "tmp", "python")
    path = os.path.join(base, "archive_package")
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


@pytest.fixture(scope="module")
def archive_path(workdir):
    """86_01 (ASF/AMC) and 05_01 (BVH), run end to end (provenance under /runs)."""
    inputs = os.path.join(workdir, "inputs")
    os.makedirs(inputs)
    for name in ("86.asf", "86_01.amc", "05_01.bvh"):
        shutil.copy(os.path.join(SAMPLE, name), inputs)
    out = os.path.join(workdir, "out")
    motionvocab("run", os.path.join(REPO, "configs", "demo.yaml"), "--input", inputs, "--output", out,
                "--set", "synth.frames=30")
    return os.path.join(out, "archive.h5")


@pytest.fixture(scope="module")
def archive(archive_path):
    with mv.open_archive(archive_path) as a:
        yield a


def test_sessions_streams_and_strings(archive):
    assert sorted(archive.sessions) == ["05_01", "86_01"]
    stream = archive.sessions["86_01"].streams["86_01"]
    assert stream.frames.shape == (4579, 62)  # the take's own length and its ASF's 62 channels
    assert stream.frames.axes == ("frame", "channel")
    assert stream.frames.shape == (stream.info["n_frames"], stream.info["n_channels"])
    assert all(isinstance(c, str) for c in stream.channels)
    assert stream.channels[0] == "root.Xposition"
    assert abs(stream.fps - 120.0) < 1e-9
    skeleton = stream.skeleton
    assert skeleton.names[0] == "root" and all(isinstance(n, str) for n in skeleton.names)
    assert len(skeleton.channel_types) == len(stream.channels)
    for name, kind in zip(stream.channels, skeleton.channel_types):
        assert name.endswith("." + kind)
    assert skeleton.metres_per_unit == pytest.approx(0.0254 / 0.45)
    assert skeleton.metres_per_unit_source.startswith("the file")
    bvh = archive.sessions["05_01"].streams["05_01"].skeleton
    assert bvh.metres_per_unit > 0 and bvh.metres_per_unit_source.startswith("estimated")
    assert isinstance(stream.source_path, str) and stream.source_path.endswith("86_01.amc")
    assert "86_01" in repr(archive) and "primitives" in repr(archive)


def test_segments_tile_each_stream_and_agree_with_the_vocabulary(archive):
    for name, session in archive.sessions.items():
        stream = next(iter(session.streams.values()))
        bounds = np.asarray(stream.segments)
        assert stream.segments.axes == ("segment", "bound")
        assert (bounds[1:, 0] == bounds[:-1, 1]).all()  # consecutive segments share boundaries
        table = archive.vocabularies[name].segments()
        assert list(table["start"]) == list(bounds[:, 0]) and list(table["end"]) == list(bounds[:, 1])
        seconds = (bounds[:, 1] - bounds[:, 0]) * stream.frame_time_s
        assert np.allclose(table["seconds"], seconds)
        assert list(table["primitive"]) == list(archive.vocabularies[name].primitive_of)
        assert stream.normalized.shape[0] == len(bounds)


def test_samples_are_their_exemplars_mixed(archive):
    vocab = archive.vocabularies["86_01"]
    vectors = np.asarray(vocab.segment_vectors(), dtype=np.float64)
    for primitive in vocab.primitives:
        weights = np.asarray(primitive.weights)
        assert np.allclose(weights.sum(axis=0), 1.0)  # every sample mixes its exemplars
        assert (weights >= 0).all()
        s = primitive.sample_count // 2
        expected = sum(weights[k, s] * vectors[e] for k, e in enumerate(primitive.exemplars))
        assert np.allclose(primitive.sample(s), expected, atol=1e-9)
        if len(primitive.exemplars) == 1:
            assert np.array_equal(np.asarray(primitive.sample(s)), vectors[primitive.exemplars[0]])
    assert vocab.primitives[0].sample(0).axes == ("frame", "dof")
    assert vocab.primitives[0].sample(0).shape == (vocab.info["normalized_frames"], len(vocab.dof_names))


def test_behaviors_and_transitions(archive):
    vocab = archive.vocabularies["86_01"]
    counts = np.asarray(vocab.transition_counts)
    probabilities = np.asarray(vocab.transitions)
    rows = counts.sum(axis=1)
    for a in range(len(rows)):
        if rows[a] > 0:
            assert np.allclose(probabilities[a], counts[a] / rows[a])
    assert sum(len(b.segments) for b in vocab.behaviors) == len(vocab.primitive_of)
    for behavior in vocab.behaviors:
        used = {int(vocab.primitive_of[s]) for s in behavior.segments}
        assert used <= set(behavior.components)
        for a, b, p, n in behavior.transitions():
            assert n == counts[a, b] > 0 and p == probabilities[a, b]


def test_runs_record_every_stage(archive):
    assert len(archive.runs) == 1
    run = next(iter(archive.runs.values()))
    assert run.status == "complete"
    assert sorted(run.sessions) == ["05_01", "86_01"]
    assert len(run.stage_status) == len(run.sessions)
    assert all(len(row) == len(run.stages) for row in run.stage_status)
    assert run.stage_seconds.shape == (len(run.sessions), len(run.stages))
    assert "ingest:" in run.config


def test_other_files_are_refused(workdir):
    plain = os.path.join(workdir, "plain.h5")
    with h5py.File(plain, "w") as f:
        f["x"] = np.zeros(3)
    with pytest.raises(ValueError, match="not a motionvocab archive"):
        mv.open_archive(plain)
