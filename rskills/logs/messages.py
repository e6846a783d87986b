"""Typed log records: validation on the way in, packing to and from ``rskills.NamedArrays``.

Every record has ``topic`` (MCAP topic), ``time`` (simulated s, also the MCAP log time) and ``attrs``
(small JSON-able strings/numbers). Arrays keep their dtype and shape exactly; 0-d values of
:class:`Metrics` and :class:`Trial` come back as Python scalars.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from .schema import NamedArrays, decode_tensor, fill_tensor

TRAJECTORY_KINDS = ("demo", "planned", "executed", "reference")
Scalar = bool | int | float


def check_array(topic: str, name: str, value: Any, shape: tuple[int | None, ...] | None = None,
                finite: bool = True, dtype: Any = np.float64) -> np.ndarray:
    """Return ``value`` as an array of ``dtype``, checking its shape and finiteness.

    Parameters
    ----------
    topic, name : str
        Where the value goes; named in every error.
    value : array_like
    shape : tuple of (int or None), optional
        Expected shape; ``None`` entries match any length.
    finite : bool
        Reject NaN and inf.
    dtype : numpy dtype or None
        Cast to this dtype (``None`` keeps the input's).

    Raises
    ------
    ValueError
        On a shape mismatch, a non-numeric value or a non-finite entry.
    """
    try:
        a = np.asarray(value) if dtype is None else np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{topic}: field '{name}' is not a numeric array ({e})") from None
    if shape is not None and (a.ndim != len(shape) or any(s is not None and s != n
                                                           for s, n in zip(shape, a.shape))):
        want = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
        raise ValueError(f"{topic}: field '{name}' has shape {a.shape}, expected {want}")
    if finite and a.dtype.kind in "fc" and not np.all(np.isfinite(a)):
        raise ValueError(f"{topic}: field '{name}' contains NaN or inf")
    return a


def check_attrs(topic: str, attrs: dict[str, Any] | None, reserved: tuple[str, ...] = ()) -> dict[str, Any]:
    """Validate ``attrs``: str keys, JSON scalar values (str, int, float, bool, None), no reserved key."""
    out: dict[str, Any] = {}
    for key, value in (attrs or {}).items():
        if not isinstance(key, str):
            raise TypeError(f"{topic}: attrs key {key!r} is not a string")
        if key in reserved:
            raise ValueError(f"{topic}: attrs key '{key}' is reserved")
        if isinstance(value, np.generic):
            value = value.item()
        if value is not None and not isinstance(value, str | bool | int | float):
            raise TypeError(f"{topic}: attrs['{key}'] is a {type(value).__name__}; attrs hold str, int,"
                             " float, bool or None (log arrays with Recorder.arrays)")
        out[key] = value
    return out


def check_scalar(topic: str, name: str, value: Any) -> Scalar:
    """Return ``value`` as a Python bool, int or float.

    Raises
    ------
    TypeError
        If it is not a number; ``ValueError`` if it is NaN or inf. Both name the topic and field.
    """
    if isinstance(value, np.generic | np.ndarray) and np.ndim(value) == 0:
        value = value.item()
    if not isinstance(value, bool | int | float):
        raise TypeError(f"{topic}: '{name}' is a {type(value).__name__}, expected a float, int or bool")
    if isinstance(value, float) and not math.isfinite(value):
        raise ValueError(f"{topic}: '{name}' is {value}, expected a finite number")
    return value


def _pack(rtype: str, time: float, attrs: dict[str, Any], arrays: dict[str, Any]) -> bytes:
    msg = NamedArrays(type=rtype, time=time, attrs={k: json.dumps(v) for k, v in attrs.items()})
    add = msg.arrays.add
    for k, v in arrays.items():
        if v is not None:
            fill_tensor(add(), k, v)
    return msg.SerializeToString(deterministic=True)


def _scalar_or_array(a: np.ndarray) -> Any:
    return a.item() if a.ndim == 0 else a


@dataclass(frozen=True)
class Record:
    """Base of all records: ``topic``, ``time`` [s], ``attrs``."""

    TYPE: ClassVar[str] = ""
    topic: str
    time: float

    def arrays_dict(self) -> dict[str, Any]:
        """Named arrays to store (``None`` entries are skipped)."""
        raise NotImplementedError

    def attrs_dict(self) -> dict[str, Any]:
        """Attributes to store (JSON scalars)."""
        return {}

    def to_bytes(self) -> bytes:
        """Serialised ``rskills.NamedArrays`` payload (deterministic)."""
        return _pack(self.TYPE, self.time, self.attrs_dict(), self.arrays_dict())

    @classmethod
    def from_parts(cls, topic: str, time: float, attrs: dict[str, Any], arrays: dict[str, np.ndarray]):
        """Build the record from decoded parts."""
        raise NotImplementedError


@dataclass(frozen=True)
class Trajectory(Record):
    """A joint trajectory: ``t`` (T,) s; ``q``, ``qd``, ``qdd`` (T, D) rad, rad/s, rad/s²."""

    TYPE: ClassVar[str] = "trajectory"
    kind: str
    label: str
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray | None = None
    qdd: np.ndarray | None = None
    attrs: dict[str, Any] = field(default_factory=dict)

    @property
    def dof(self) -> int:
        """Number of joints D."""
        return int(self.q.shape[1])

    def arrays_dict(self) -> dict[str, Any]:
        return {"t": self.t, "q": self.q, "qd": self.qd, "qdd": self.qdd}

    def attrs_dict(self) -> dict[str, Any]:
        return {"kind": self.kind, "label": self.label, **self.attrs}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        attrs = dict(attrs)
        kind, label = attrs.pop("kind"), attrs.pop("label")
        return cls(topic, time, kind, label, arrays["t"], arrays["q"], arrays.get("qd"), arrays.get("qdd"),
                   attrs)


@dataclass(frozen=True)
class Arrays(Record):
    """Generic named arrays of any dtype and shape (e.g. basis weights)."""

    TYPE: ClassVar[str] = "arrays"
    arrays: dict[str, np.ndarray]
    attrs: dict[str, Any] = field(default_factory=dict)

    def arrays_dict(self):
        return self.arrays

    def attrs_dict(self):
        return self.attrs

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, arrays, attrs)


@dataclass(frozen=True)
class Metrics(Record):
    """Named scalars (claim numbers, per-epoch evaluation metrics)."""

    TYPE: ClassVar[str] = "metrics"
    values: dict[str, Scalar]

    def arrays_dict(self):
        return {k: np.asarray(v) for k, v in self.values.items()}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, {k: _scalar_or_array(v) for k, v in arrays.items()})


@dataclass(frozen=True)
class BallTruth(Record):
    """Simulated ball state: ``position`` (3,) m, ``velocity`` (3,) m/s."""

    TYPE: ClassVar[str] = "ball_truth"
    position: np.ndarray
    velocity: np.ndarray

    def arrays_dict(self):
        return {"position": self.position, "velocity": self.velocity}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, arrays["position"], arrays["velocity"])


@dataclass(frozen=True)
class Measurement(Record):
    """Motion-capture ball measurement: ``position`` (3,) m."""

    TYPE: ClassVar[str] = "measurement"
    position: np.ndarray

    def arrays_dict(self):
        return {"position": self.position}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, arrays["position"])


@dataclass(frozen=True)
class Estimate(Record):
    """EKF ball estimate: ``mean`` (9,), ``covariance`` (9, 9); optional ``prediction_times`` (K,) s and
    ``predictions`` (K, 3) m."""

    TYPE: ClassVar[str] = "estimate"
    mean: np.ndarray
    covariance: np.ndarray
    prediction_times: np.ndarray | None = None
    predictions: np.ndarray | None = None

    def arrays_dict(self):
        return {"mean": self.mean, "covariance": self.covariance,
                "prediction_times": self.prediction_times, "predictions": self.predictions}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, arrays["mean"], arrays["covariance"], arrays.get("prediction_times"),
                   arrays.get("predictions"))


@dataclass(frozen=True)
class LearnerSample(Record):
    """A sample given to the learner: ``state`` (S,), ``goal`` (G,), ``cost``."""

    TYPE: ClassVar[str] = "learner_sample"
    state: np.ndarray
    goal: np.ndarray
    cost: float

    def arrays_dict(self):
        return {"state": self.state, "goal": self.goal, "cost": np.float64(self.cost)}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, arrays["state"], arrays["goal"], float(arrays["cost"]))


@dataclass(frozen=True)
class LearnerQuery(Record):
    """A learner prediction: ``state`` (S,), ``mean`` (G,), ``variance`` (G,)."""

    TYPE: ClassVar[str] = "learner_query"
    state: np.ndarray
    mean: np.ndarray
    variance: np.ndarray

    def arrays_dict(self):
        return {"state": self.state, "mean": self.mean, "variance": self.variance}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, arrays["state"], arrays["mean"], arrays["variance"])


@dataclass(frozen=True)
class Trial(Record):
    """Outcome of trial ``index``: named scalars or small arrays (hit, success, cost, ...)."""

    TYPE: ClassVar[str] = "trial"
    index: int
    outcome: dict[str, Any]

    def arrays_dict(self):
        return {k: np.asarray(v) for k, v in self.outcome.items()}

    def attrs_dict(self):
        return {"index": self.index}

    @classmethod
    def from_parts(cls, topic, time, attrs, arrays):
        return cls(topic, time, int(attrs["index"]), {k: _scalar_or_array(v) for k, v in arrays.items()})


RECORD_CLASSES: dict[str, type[Record]] = {c.TYPE: c for c in (
    Trajectory, Arrays, Metrics, BallTruth, Measurement, Estimate, LearnerSample, LearnerQuery, Trial)}


def decode(topic: str, data: bytes) -> Record:
    """Decode a ``rskills.NamedArrays`` payload into its typed record.

    Raises
    ------
    KeyError
        If the payload names an unknown record type.
    """
    msg = NamedArrays.FromString(data)
    cls = RECORD_CLASSES[msg.type]
    attrs = {k: json.loads(v) for k, v in msg.attrs.items()}
    arrays = {t.name: decode_tensor(t) for t in msg.arrays}
    return cls.from_parts(topic, msg.time, attrs, arrays)
