"""Read motionvocab archives from Python.

    import motionvocab as mv
    archive = mv.open_archive("out/demo/archive.h5")
    stream = archive.sessions["86_01"].streams["86_01"]
    stream.frames            # numpy (frame x channel), stream.frames.axes == ("frame", "channel")
    vocab = archive.vocabularies["86_01"]
    vocab.primitives[0].sample(3)   # a sample's trajectory, rebuilt from its exemplars

docs/python.md has a worked example. Every string is a str; every array read from the
archive carries the axis names the archive gives it (`.axes`).
"""

from .archive import (Archive, Behavior, Labelled, Primitive, Run, Session, Skeleton, Stream,
                      Vocabulary, open_archive)

__all__ = ["open_archive", "Archive", "Session", "Stream", "Skeleton", "Vocabulary", "Primitive",
           "Behavior", "Run", "Labelled"]
