"""The archive's layout as Python objects (the C++ side: io/archive/archive_layout.hpp).

Everything is read when first asked for and kept; the file is opened read-only for the
lifetime of the Archive (use it as a context manager, or call close()).
"""

import json

import h5py
import numpy as np

CHANNEL_TYPES = ("Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation")


class Labelled(np.ndarray):
    """A numpy array with the names of its axes, as the archive gives them (`.axes`).

    The names describe the array as read: numpy operations keep the attribute but do not
    update it (a transpose still says the old order).
    """

    def __new__(cls, values, axes):
        out = np.asarray(values).view(cls)
        out.axes = tuple(axes)
        return out

    def __array_finalize__(self, obj):
        self.axes = getattr(obj, "axes", ())


def text(value):
    """An HDF5 string (bytes or str, scalar or array) as str."""
    if isinstance(value, bytes):
        return value.decode("utf-8")
    if isinstance(value, np.ndarray) and value.dtype.kind in "SO":
        return [text(v) for v in value.tolist()]
    if isinstance(value, np.bytes_):
        return bytes(value).decode("utf-8")
    return value


def attributes(obj):
    """An HDF5 object's attributes with strings as str and scalars as Python numbers."""
    out = {}
    for key, value in obj.attrs.items():
        value = text(value)
        if isinstance(value, np.generic):
            value = value.item()
        out[key] = value
    return out


def labelled(dataset, axes=None):
    """A dataset as a Labelled array; axes from its `axes` attribute unless given."""
    if axes is None:
        given = text(dataset.attrs.get("axes", ""))
        axes = [a for a in given.split(",")] if given else [f"axis{i}" for i in range(dataset.ndim)]
    values = dataset[()]
    if values.dtype.kind == "S":
        return text(values)
    return Labelled(values, axes)


class Skeleton:
    """Joints (names, parents, offsets, end sites, axes) and the channel layout of a stream."""

    def __init__(self, group):
        self.names = text(group["names"][()])
        self.parents = labelled(group["parents"])
        self.offsets = labelled(group["offsets"])
        self.axis = labelled(group["axis"])
        self.end_sites = labelled(group["end_site"])
        self.has_end_site = labelled(group["has_end_site"]).astype(bool)
        self.first_channel = labelled(group["first_channel"])
        self.channel_count = labelled(group["channel_count"])
        self.channel_types = [CHANNEL_TYPES[int(c)] for c in group["channel_types"][()]]
        info = attributes(group)
        #: Metres per skeleton unit, and where the number comes from: the file (ASF), or an
        #: estimate from the rest pose's height (BVH carries no unit).
        self.metres_per_unit = info.get("metres_per_unit")
        self.metres_per_unit_source = info.get("metres_per_unit_source", "")
        self.rotation_convention = info.get("rotation_convention", "")

    def __repr__(self):
        return f"Skeleton({len(self.names)} joints, {len(self.channel_types)} channels)"


class Stream:
    """One capture file: frames (frame x channel), channel names, frame time, skeleton and,
    once segmented, the segments (half-open frame ranges) and their normalised vectors."""

    def __init__(self, session, name, group):
        self.session = session
        self.name = name
        self.group = group
        info = attributes(group)
        self.frame_time_s = float(info["frame_time_s"])
        self.source_path = info.get("source_path", "")
        self.source_sha256 = info.get("source_sha256", "")
        self.order = int(info.get("order", 0))
        self.info = info
        self._cache = {}

    def _get(self, key, make):
        if key not in self._cache:
            self._cache[key] = make()
        return self._cache[key]

    @property
    def fps(self):
        return 1.0 / self.frame_time_s

    @property
    def frames(self):
        """frame x channel: degrees for rotation channels, skeleton units for positions."""
        return self._get("frames", lambda: labelled(self.group["frames"]))

    @property
    def channels(self):
        return self._get("channels", lambda: text(self.group["channels"][()]))

    @property
    def skeleton(self):
        return self._get("skeleton", lambda: Skeleton(self.group["skeleton"]))

    @property
    def segmented(self):
        return "segments" in self.group

    @property
    def segments(self):
        """segment x bound: [start, end) in frames of this stream."""
        return self._get("segments", lambda: labelled(self.group["segments"]) if self.segmented else None)

    @property
    def normalized(self):
        """segment x frame x dof: each segment resampled to the same number of frames."""
        return self._get("normalized", lambda: labelled(self.group["normalized"]) if self.segmented else None)

    @property
    def dof_names(self):
        return self._get("dof_names", lambda: text(self.group["dof_names"][()]) if "dof_names" in self.group else [])

    @property
    def segmentation(self):
        """How the stream was segmented: profile, substructures, parameters, threshold."""
        return attributes(self.group["segments"]) if self.segmented else {}

    def __repr__(self):
        n = self.info.get("n_frames", "?")
        return f"Stream({self.session}/{self.name}: {n} frames at {self.fps:.1f} fps)"


class Session:
    def __init__(self, name, group):
        self.name = name
        self.info = attributes(group)
        streams = group["streams"]
        ordered = sorted(streams, key=lambda s: int(streams[s].attrs.get("order", 0)))
        #: Streams by name, in stream order.
        self.streams = {s: Stream(name, s, streams[s]) for s in ordered}

    def __repr__(self):
        return f"Session({self.name}: {len(self.streams)} streams)"


class Primitive:
    """A primitive motion module: its exemplar segments and interpolated samples."""

    def __init__(self, vocabulary, index):
        self.vocabulary = vocabulary
        self.index = index
        #: Segment indices (session order) of the exemplars.
        self.exemplars = [int(s) for s in np.flatnonzero(vocabulary.primitive_of == index)]

    @property
    def sample_count(self):
        return int(self.vocabulary.group["sample_weights"].shape[1])

    @property
    def sample_coordinates(self):
        """sample x dimension: where in the primitive embedding each sample was taken."""
        return Labelled(self.vocabulary._dataset("sample_coordinates")[self.index], ("sample", "dimension"))

    @property
    def sample_durations_s(self):
        return Labelled(self.vocabulary._dataset("sample_durations")[self.index], ("sample",))

    @property
    def weights(self):
        """exemplar x sample: each exemplar's Shepard weight in each sample (columns sum to 1)."""
        w = self.vocabulary._dataset("sample_weights")[self.exemplars, :]
        return Labelled(w, ("exemplar", "sample"))

    def sample(self, s):
        """Sample `s` as frame x dof: the exemplars' normalised vectors mixed by its weights
        (what the C++ sample_trajectory computes)."""
        vectors = self.vocabulary.segment_vectors()[self.exemplars]
        mixed = np.tensordot(self.weights[:, s].astype(np.float64), vectors.astype(np.float64), axes=1)
        return Labelled(mixed, ("frame", "dof"))

    def __repr__(self):
        return f"Primitive({self.index}: {len(self.exemplars)} exemplars, {self.sample_count} samples)"


class Behavior:
    """A meta-level behavior: its component primitives and the transitions among them."""

    def __init__(self, vocabulary, index, components):
        self.vocabulary = vocabulary
        self.index = index
        self.components = [int(c) for c in components]

    @property
    def segments(self):
        return [int(s) for s in np.flatnonzero(self.vocabulary.behavior_of == self.index)]

    def transitions(self):
        """(from, to, probability, count) for every observed transition between components."""
        p = self.vocabulary.transitions
        n = self.vocabulary.transition_counts
        return [(a, b, float(p[a, b]), int(n[a, b])) for a in self.components for b in self.components if n[a, b] > 0]

    def __repr__(self):
        return f"Behavior({self.index}: primitives {self.components})"


class Vocabulary:
    """A derived vocabulary (/vocab/<session>, or /vocab/_global over every session)."""

    def __init__(self, archive, name, group):
        self.archive = archive
        self.name = name
        self.group = group
        self.info = attributes(group)
        self.summary = json.loads(self.info["summary"]) if "summary" in self.info else {}
        self._cache = {}

    def _dataset(self, name):
        if name not in self._cache:
            self._cache[name] = self.group[name][()]
        return self._cache[name]

    def _labelled(self, name):
        key = "labelled:" + name
        if key not in self._cache:
            self._cache[key] = labelled(self.group[name])
        return self._cache[key]

    @property
    def primitive_of(self):
        return self._labelled("primitive_of")

    @property
    def behavior_of(self):
        return self._labelled("behavior_of")

    @property
    def embedding1(self):
        """segment x dimension: the primitive embedding (the first pass)."""
        return self._labelled("embedding1")

    @property
    def embedding2(self):
        """segment x dimension: the behavior embedding (second pass or regimes)."""
        return self._labelled("embedding2")

    @property
    def transitions(self):
        """from x to: transition probabilities between primitives (rows sum to 1 or 0)."""
        return self._labelled("transitions")

    @property
    def transition_counts(self):
        return self._labelled("transition_counts")

    @property
    def segment_range(self):
        return self._labelled("segment_range") if "segment_range" in self.group else None

    @property
    def segment_stream(self):
        return self._labelled("segment_stream") if "segment_stream" in self.group else None

    @property
    def dof_names(self):
        return text(self.group["dof_names"][()])

    @property
    def primitives(self):
        if "primitives" not in self._cache:
            count = int(self.info.get("primitive_count", int(self.primitive_of.max()) + 1))
            self._cache["primitives"] = [Primitive(self, p) for p in range(count)]
        return self._cache["primitives"]

    @property
    def behaviors(self):
        if "behaviors" not in self._cache:
            groups = self.group["behaviors"]
            self._cache["behaviors"] = [Behavior(self, int(b), groups[b]["components"][()])
                                        for b in sorted(groups, key=int)]
        return self._cache["behaviors"]

    def segment_vectors(self):
        """segment x frame x dof: every segment's normalised vector, in the vocabulary's
        segment order (the session's streams in order). Only a session's vocabulary."""
        if "vectors" not in self._cache:
            if self.name not in self.archive.sessions:
                raise ValueError(f"{self.name}: samples are rebuilt from a session's streams; "
                                 "the global vocabulary's segments span sessions")
            session = self.archive.sessions[self.name]
            parts = [s.normalized for s in session.streams.values() if s.segmented]
            self._cache["vectors"] = Labelled(np.concatenate(parts, axis=0), ("segment", "frame", "dof"))
        return self._cache["vectors"]

    def segments(self):
        """One row per segment: stream, start, end, seconds, primitive, behavior; a pandas
        DataFrame where pandas is installed, else a dict of lists."""
        streams = list(self.archive.sessions[self.name].streams.values()) if self.name in self.archive.sessions else []
        rows = {"stream": [], "start": [], "end": [], "seconds": [], "primitive": [], "behavior": []}
        ranges = self.segment_range
        which = self.segment_stream
        for i in range(len(self.primitive_of)):
            start, end = (int(ranges[i, 0]), int(ranges[i, 1])) if ranges is not None else (-1, -1)
            stream = streams[int(which[i])] if which is not None and streams else None
            rows["stream"].append(stream.name if stream else "")
            rows["start"].append(start)
            rows["end"].append(end)
            rows["seconds"].append((end - start) * stream.frame_time_s if stream else float("nan"))
            rows["primitive"].append(int(self.primitive_of[i]))
            rows["behavior"].append(int(self.behavior_of[i]))
        try:
            import pandas
        except ImportError:
            return rows
        return pandas.DataFrame(rows)

    def __repr__(self):
        return (f"Vocabulary({self.name}: {len(self.primitive_of)} segments, {len(self.primitives)} primitives, "
                f"{len(self.behaviors)} behaviors)")


class Run:
    """One `motionvocab run` (provenance): config, inputs, per-session stage status and times."""

    def __init__(self, name, group):
        self.name = name
        self.info = attributes(group)
        self.config = self.info.get("config", "")
        self.status = self.info.get("status", "")
        self.sessions = text(group["sessions"][()]) if "sessions" in group else []
        self.stages = text(group["stages"][()]) if "stages" in group else []
        self.inputs = text(group["input_files"][()]) if "input_files" in group else []
        shape = (len(self.sessions), len(self.stages))
        self.stage_seconds = (Labelled(group["stage_seconds"][()], ("session", "stage"))
                              if "stage_seconds" in group else None)

        def table(name):
            values = text(group[name][()]) if name in group else []
            return [values[r * shape[1]:(r + 1) * shape[1]] for r in range(shape[0])] if values else []

        #: session x stage: "ok", "skipped", "failed", ... and their messages.
        self.stage_status = table("stage_status")
        self.stage_messages = table("stage_messages")

    def __repr__(self):
        return f"Run({self.name}: {self.status}, {len(self.sessions)} sessions)"


class Archive:
    def __init__(self, path):
        self.path = str(path)
        self.file = h5py.File(self.path, "r")
        self.info = attributes(self.file)
        if self.info.get("format") != "motionvocab-archive":
            self.file.close()
            raise ValueError(f"{self.path}: not a motionvocab archive (format attribute: {self.info.get('format')!r})")
        self.format_version = int(self.info.get("format_version", 0))
        root = self.file
        #: Sessions by name.
        self.sessions = {s: Session(s, root["sessions"][s]) for s in root["sessions"]} if "sessions" in root else {}
        #: Vocabularies by session name ("_global" for the global vocabulary).
        self.vocabularies = ({v: Vocabulary(self, v, root["vocab"][v]) for v in root["vocab"]}
                             if "vocab" in root else {})
        #: Runs by id, oldest first.
        self.runs = {r: Run(r, root["runs"][r]) for r in sorted(root["runs"])} if "runs" in root else {}

    def close(self):
        self.file.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        lines = [f"Archive({self.path}, format {self.format_version})"]
        for name, session in self.sessions.items():
            frames = sum(int(s.info.get("n_frames", 0)) for s in session.streams.values())
            vocab = self.vocabularies.get(name)
            counts = (f", {len(vocab.primitive_of)} segments, {len(vocab.primitives)} primitives, "
                      f"{len(vocab.behaviors)} behaviors") if vocab else ""
            lines.append(f"  {name}: {len(session.streams)} streams, {frames} frames{counts}")
        if "_global" in self.vocabularies:
            lines.append(f"  {self.vocabularies['_global']!r}")
        return "\n".join(lines)


def open_archive(path):
    """Opens a motionvocab archive (HDF5) read-only."""
    return Archive(path)
