"""Protobuf message types of rskills logs, built at import time (no ``protoc``).

One message type, ``rskills.NamedArrays``, carries every rskills record::

    message Tensor      { string name = 1; string dtype = 2; repeated uint64 shape = 3; bytes data = 4; }
    message NamedArrays { string type = 1; double time = 2; map<string, string> attrs = 3;
                          repeated Tensor arrays = 4; }

``type`` names the record (see :data:`MESSAGE_TYPES`), ``time`` is simulated time in s, ``attrs`` holds
JSON-encoded small scalars/strings, and every numeric value is a :class:`Tensor` holding the raw
little-endian bytes of a numpy array, so any dtype and shape round-trips exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory

PACKAGE = "rskills"
SCHEMA_NAME = f"{PACKAGE}.NamedArrays"
MESSAGE_TYPES = (
    "trajectory",
    "arrays",
    "metrics",
    "ball_truth",
    "measurement",
    "estimate",
    "learner_sample",
    "learner_query",
    "trial",
)

_F = descriptor_pb2.FieldDescriptorProto


def _field(msg: descriptor_pb2.DescriptorProto, name: str, number: int, ftype: int,
           label: int = _F.LABEL_OPTIONAL, type_name: str = "") -> None:
    f = msg.field.add(name=name, number=number, type=ftype, label=label)
    if type_name:
        f.type_name = type_name


def _file_descriptor() -> descriptor_pb2.FileDescriptorProto:
    fd = descriptor_pb2.FileDescriptorProto(name="rskills/logs.proto", package=PACKAGE, syntax="proto3")
    tensor = fd.message_type.add(name="Tensor")
    _field(tensor, "name", 1, _F.TYPE_STRING)
    _field(tensor, "dtype", 2, _F.TYPE_STRING)
    _field(tensor, "shape", 3, _F.TYPE_UINT64, _F.LABEL_REPEATED)
    _field(tensor, "data", 4, _F.TYPE_BYTES)
    named = fd.message_type.add(name="NamedArrays")
    _field(named, "type", 1, _F.TYPE_STRING)
    _field(named, "time", 2, _F.TYPE_DOUBLE)
    _field(named, "attrs", 3, _F.TYPE_MESSAGE, _F.LABEL_REPEATED, f".{PACKAGE}.NamedArrays.AttrsEntry")
    _field(named, "arrays", 4, _F.TYPE_MESSAGE, _F.LABEL_REPEATED, f".{PACKAGE}.Tensor")
    entry = named.nested_type.add(name="AttrsEntry")
    entry.options.map_entry = True
    _field(entry, "key", 1, _F.TYPE_STRING)
    _field(entry, "value", 2, _F.TYPE_STRING)
    return fd


_POOL = descriptor_pool.DescriptorPool()
FILE_DESCRIPTOR = _POOL.Add(_file_descriptor())
Tensor = message_factory.GetMessageClass(_POOL.FindMessageTypeByName(f"{PACKAGE}.Tensor"))
NamedArrays = message_factory.GetMessageClass(_POOL.FindMessageTypeByName(SCHEMA_NAME))


def schema_bytes() -> bytes:
    """Serialised ``FileDescriptorSet`` of ``rskills.NamedArrays`` (the MCAP schema data)."""
    fds = descriptor_pb2.FileDescriptorSet()
    fds.file.add().CopyFrom(_file_descriptor())
    return fds.SerializeToString()


def fill_tensor(tensor: Any, name: str, array: Any) -> None:
    """Pack a numpy array into the ``rskills.Tensor`` message ``tensor`` (raw little-endian bytes, dtype string,
    shape), e.g. ``message.arrays.add()``: filling the message in place saves the copy that building a Tensor and
    appending it makes (a quarter of a small record's packing)."""
    a = np.asarray(array)
    if a.dtype.hasobject:
        raise ValueError(f"array '{name}' has object dtype; only numeric, bool or fixed-width string arrays")
    le = a.astype(a.dtype.newbyteorder("<"), copy=False) if a.dtype.byteorder == ">" else a
    tensor.name = name
    tensor.dtype = le.dtype.str
    tensor.shape.extend(a.shape)
    tensor.data = np.ascontiguousarray(le).tobytes()


def decode_tensor(t: Any) -> np.ndarray:
    """Unpack a ``rskills.Tensor`` into a (writable) numpy array of the stored dtype and shape."""
    dtype = np.dtype(t.dtype)
    return np.frombuffer(t.data, dtype=dtype).reshape(tuple(t.shape)).copy()
