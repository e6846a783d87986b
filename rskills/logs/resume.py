"""Resuming an interrupted run from its last completed epoch, with the log an uninterrupted run would have written.

Files in a run directory, beside ``log.mcap``:

- ``checkpoint.npz`` — written atomically (temp file + ``os.replace``) at the end of every epoch: the run's
  config identity and one entry per completed epoch (the runner's loop state as JSON, and the number of records
  written per topic so far), plus the runner's arrays, which may only grow by appended rows (each entry keeps
  their row counts, so an earlier entry restores a prefix);
- ``log.previous.mcap`` — the interrupted log, while a resumed run copies its records; deleted at the end;
- ``done`` — the run finished (JSON: its config identity); a rerun with the same config is skipped.

Why an entry per epoch: a killed process loses the MCAP chunk it was filling (up to ``logging.chunk_size``
bytes), so its log on disk can end epochs before its last checkpoint. A resume continues from the latest entry
whose records are all in the old log (read with the truncation-tolerant :class:`~rskills.logs.LogReader`), after
copying exactly those records into the fresh log.

The config identity is the run's resolved config (a plain mapping) without the keys that change no result
(by default :data:`IGNORED`: ``logging`` — rerun, progress bar and chunk size — and ``experiment.resume``); a
checkpoint or marker of another identity is refused (:class:`CheckpointError`) rather than mixed into this run.
The loop that checkpoints calls :meth:`RunDirectory.save` at the end of every epoch and reads
:attr:`RunDirectory.resumed` (:class:`rskills.skill.LearningLoop`).
"""

from __future__ import annotations

import json
import logging
import os
import warnings
import zipfile
from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rskills.logs.errors import LogError
from rskills.logs.messages import Record
from rskills.logs.provenance import git_state
from rskills.logs.reader import LogReader
from rskills.logs.recorder import Recorder

log = logging.getLogger(__name__)

FORMAT = 1
"""Version of the checkpoint file's layout."""
IGNORED = ("logging", "experiment.resume", "experiment.backend")
"""Config keys that do not enter a run's identity (the backends give the same records)."""


class CheckpointError(RuntimeError):
    """A checkpoint or ``done`` marker that cannot be used for this run (unreadable, or another config)."""


class CountingRecorder(Recorder):
    """A :class:`~rskills.logs.Recorder` that counts the records it writes per topic (``counts``).

    A checkpoint cuts each topic after its first ``counts[topic]`` records in time order, which are the first
    written only if a topic's times never decrease: a record going back in time is refused (ValueError).
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.counts: Counter[str] = Counter()
        self._last: dict[str, float] = {}
        super().__init__(*args, **kwargs)

    def write(self, record: Record) -> None:
        last = self._last.get(record.topic, -np.inf)
        if record.time < last:
            raise ValueError(f"{record.topic}: a resumable run's records must come in time order, got t = "
                             f"{record.time} s after t = {last} s")
        super().write(record)
        self._last[record.topic] = record.time
        self.counts[record.topic] += 1


def identity(config: Mapping[str, Any], ignored: tuple[str, ...] = IGNORED) -> dict[str, Any]:
    """The resolved ``config`` that defines a run's results (``ignored`` dotted keys removed), as plain JSON values."""
    config = json.loads(json.dumps(config, sort_keys=True, default=str))
    for dotted in ignored:
        *parents, leaf = dotted.split(".")
        node = config
        for key in parents:
            node = node.get(key, {}) if isinstance(node, dict) else {}
        if isinstance(node, dict):
            node.pop(leaf, None)
    return config


def differences(old: Any, new: Any, prefix: str = "") -> list[str]:
    """Dotted keys where two configs differ, with both values (for error messages)."""
    if isinstance(old, dict) and isinstance(new, dict):
        out = []
        for key in sorted(set(old) | set(new), key=str):
            name = f"{prefix}.{key}" if prefix else str(key)
            if key not in old or key not in new:
                out.append(f"{name} ({'missing' if key not in old else old[key]!r} → "
                           f"{'missing' if key not in new else new[key]!r})")
            else:
                out.extend(differences(old[key], new[key], name))
        return out
    return [] if old == new else [f"{prefix or 'config'} ({old!r} → {new!r})"]


@dataclass(frozen=True)
class Resumed:
    """Where a resumed run continues.

    Attributes
    ----------
    state : dict
        The runner's loop state saved at the end of the epoch resumed from (JSON values).
    arrays : dict of str to ndarray
        The runner's arrays as they were then (rows beyond that epoch's counts dropped).
    records : list of Record
        The old log's records up to that epoch, to copy into the new log.
    source : Path
        The old log they were read from.
    """

    state: dict[str, Any]
    arrays: dict[str, np.ndarray]
    records: list[Record]
    source: Path


def _write_atomic(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class RunDirectory:
    """The resume bookkeeping of one run directory (module docstring).

    Parameters
    ----------
    out_dir : Path
        The run directory (holding ``log.mcap``).
    config : mapping
        The run's resolved config (its :func:`identity` is compared with what the directory holds).
    ignored : tuple of str
        Dotted keys of ``config`` that change no result.
    """

    def __init__(self, out_dir: Path, config: Mapping[str, Any], ignored: tuple[str, ...] = IGNORED) -> None:
        self.dir = Path(out_dir)
        self.identity = identity(config, ignored)
        self.log = self.dir / "log.mcap"
        self.previous = self.dir / "log.previous.mcap"
        self.checkpoint = self.dir / "checkpoint.npz"
        self.done = self.dir / "done"
        self.resumed: Resumed | None = None
        self._entries: list[dict[str, Any]] = []
        self._arrays: dict[str, np.ndarray] = {}
        self._recorder: CountingRecorder | None = None

    # ---------------------------------------------------------------------------------------- before the run
    def _check_identity(self, found: Any, what: Path) -> None:
        if found != self.identity:
            changed = differences(found, self.identity)
            raise CheckpointError(
                f"{what} belongs to a run with another config (changed: {'; '.join(changed[:5])}); refusing to "
                f"mix two runs: delete {self.dir}, choose another run_name, or set experiment.resume=false to "
                f"start this run over")

    def finished(self) -> bool:
        """True if the run finished with this config; raises :class:`CheckpointError` if with another."""
        if not self.done.exists():
            return False
        try:
            found = json.loads(self.done.read_text())["config"]
        except (OSError, ValueError, KeyError, TypeError) as error:
            raise CheckpointError(f"{self.done} is not a run's done marker ({error}); delete it to rerun the "
                                  f"run, or set experiment.resume=false") from error
        self._check_identity(found, self.done)
        return True

    def _load(self) -> tuple[list[dict[str, Any]], dict[str, np.ndarray]]:
        try:
            with np.load(self.checkpoint, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                arrays = {k: z[k] for k in z.files if k != "meta"}
            if meta.get("format") != FORMAT:
                raise ValueError(f"format {meta.get('format')!r}, expected {FORMAT}")
            entries = meta["entries"]
            config = meta["config"]
            if not entries or any({"state", "counts", "rows"} - set(e) for e in entries):
                raise ValueError("no complete entries")
        except (OSError, ValueError, KeyError, TypeError, zipfile.BadZipFile) as error:
            raise CheckpointError(f"{self.checkpoint} is unreadable ({type(error).__name__}: {error}); delete it "
                                  f"(the run then starts over) or set experiment.resume=false") from error
        self._check_identity(config, self.checkpoint)
        return entries, arrays

    @staticmethod
    def _available(path: Path) -> dict[str, int] | None:
        """Records per topic in the log at ``path`` (None if there is no readable log)."""
        if not path.is_file():
            return None
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # a truncated log is expected here
                reader = LogReader(path)
                return {topic: len(reader.read(topic)) for topic in reader.topics()}
        except (LogError, OSError) as error:
            log.warning("%s: cannot read the old log (%s)", path, error)
            return None

    def prepare(self) -> Resumed | None:
        """Find where to resume: the latest checkpoint entry whose records are all in the old log.

        Moves that log to ``log.previous.mcap`` and reads the records to copy. Returns None (and clears the
        directory's bookkeeping) when there is nothing to resume: no checkpoint, or no entry covered by a log.
        """
        if not self.checkpoint.exists():
            self.clear()
            return None
        entries, arrays = self._load()
        best: tuple[int, Path] | None = None
        for path in (self.log, self.previous):  # previous: a resume that was itself interrupted
            available = self._available(path)
            if available is None:
                continue
            covered = [k for k, e in enumerate(entries)
                       if all(available.get(topic, 0) >= n for topic, n in e["counts"].items())]
            if covered and (best is None or covered[-1] > best[0]):
                best = (covered[-1], path)
        if best is None:
            log.warning("%s: no epoch of the checkpoint is complete in the old log; starting over", self.dir)
            self.clear()
            return None
        k, source = best
        entry = entries[k]
        if source != self.previous:
            os.replace(source, self.previous)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            reader = LogReader(self.previous)
            records = [r for topic, n in entry["counts"].items() for r in reader.read(topic)[:n]]
            old_commit = reader.metadata().get("git", {}).get("git_commit")
        commit = git_state().get("git_commit")
        if old_commit != commit:
            log.warning("%s: the interrupted run was made at commit %s, this one at %s: the results are those of "
                        "an uninterrupted run only if the code did not change", self.dir, old_commit, commit)
        records.sort(key=lambda r: r.time)  # stable: a topic's ties keep their order
        self._entries = entries[: k + 1]
        self._arrays = {name: a[: entry["rows"][name]] for name, a in arrays.items()}
        self.resumed = Resumed(entry["state"], dict(self._arrays), records, self.previous)
        return self.resumed

    def clear(self) -> None:
        """Forget any earlier run in the directory (a fresh start): its checkpoint, marker and old log."""
        for path in (self.checkpoint, self.done, self.previous):
            path.unlink(missing_ok=True)
        self._entries, self._arrays, self.resumed = [], {}, None

    # ------------------------------------------------------------------------------------------ during the run
    def start(self, rec: CountingRecorder) -> None:
        """Use ``rec`` for the run's log; on a resume, first copy the old log's records into it."""
        self._recorder = rec
        if self.resumed is not None:
            for record in self.resumed.records:
                rec.write(record)
            log.info("%s: resumed after epoch %s (%d records copied from %s)", self.dir,
                     self.resumed.state.get("epoch"), len(self.resumed.records), self.resumed.source.name)

    def save(self, state: Mapping[str, Any], arrays: Mapping[str, np.ndarray]) -> None:
        """Checkpoint the end of an epoch: the loop ``state`` (JSON values) and ``arrays`` (append-only).

        Raises
        ------
        ValueError
            If an array lost rows or changed its earlier rows since the last save (earlier entries could
            then not be restored).
        """
        if self._recorder is None:
            raise RuntimeError("RunDirectory.save before start(): no recorder to count the log's records")
        arrays = {name: np.asarray(a) for name, a in arrays.items()}
        for name, old in self._arrays.items():
            new = arrays.get(name)
            if new is None or len(new) < len(old) or not np.array_equal(new[: len(old)], old):
                raise ValueError(f"checkpoint array {name!r} must only grow by appended rows")
        self._arrays = {name: a.copy() for name, a in arrays.items()}
        self._entries.append({"state": json.loads(json.dumps(dict(state))), "counts": dict(self._recorder.counts),
                              "rows": {name: len(a) for name, a in arrays.items()}})
        meta = json.dumps({"format": FORMAT, "config": self.identity, "entries": self._entries})
        _write_atomic(self.checkpoint, lambda f: np.savez(f, meta=np.array(meta), **self._arrays))

    def finish(self) -> None:
        """Mark the run done and remove what only a resume needs."""
        _write_atomic(self.done, lambda f: f.write(json.dumps({"config": self.identity}).encode()))
        self.checkpoint.unlink(missing_ok=True)
        self.previous.unlink(missing_ok=True)
