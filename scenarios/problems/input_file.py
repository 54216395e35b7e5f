"""Read a file a user names, bounded: only regular files, at most ``MAX_INPUT_BYTES``, UTF-8 text.

Every loader of a user-given file (scenario and room TOML, gripper ``.env``,
bug ``.world``) and the benchmark's result store reads through
``read_input_text``. The file is opened without blocking (a FIFO with no
writer does not hang), checked with ``fstat`` on the open descriptor (so the
check and the read see the same file), refused by name if it is a directory,
a device such as ``/dev/zero``, a FIFO or a socket, or larger than the limit,
and read with at most ``limit + 1`` bytes requested, so a file that grows
while it is read is refused too.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

from motionlab.geometry.errors import InputError
from motionlab.geometry.validation import described

MAX_INPUT_BYTES = 16 * 2**20
"""Largest input file read (16 MiB): far beyond any scenario, environment or world file written by hand."""


def file_kind(mode: int) -> str:
    """What a file of ``st_mode`` ``mode`` is, in words (``"a directory"``, ``"a FIFO"``, ...)."""
    kinds = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISSOCK, "a socket"),
             (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"))
    return next((word for test, word in kinds if test(mode)), "a special file")


def _a(what: str) -> str:
    """``what`` with its indefinite article."""
    return f"{'an' if what[:1] in 'aeiou' else 'a'} {what}"


def input_path(path: object, what: str, error: type[InputError] = InputError, field: str = "path") -> Path:
    """``path``, a string or an ``os.PathLike``, as a ``Path``; an ``error`` naming ``field`` for anything else.

    An empty string (which pathlib reads as ``.``, the current directory) is refused too. ``what`` is what the
    file should be, for the message: ``"path: expected the path of a scenario file, got None"``.
    """
    if not isinstance(path, (str, os.PathLike)) or not os.fspath(path):
        raise error(f"{field}: expected the path of {_a(what)}, got {described(path)}")
    return Path(path)


def input_text(text: object, what: str, error: type[InputError] = InputError) -> str:
    """``text`` if it is a string (the contents of a file, already read); an ``error`` naming ``text`` otherwise."""
    if not isinstance(text, str):
        raise error(f"text: expected the text of {_a(what)} (a string), got {described(text)}")
    return text


def _mebibytes(size: int) -> str:
    return f"{size / 2**20:.1f} MiB"


def read_input_bytes(
    path: str | Path, what: str, error: type[InputError] = InputError, limit: int = MAX_INPUT_BYTES
) -> bytes:
    """The bytes of the regular file ``path``, at most ``limit`` of them.

    Parameters
    ----------
    path
        The file the user named.
    what
        What the file should be, for messages: ``"scenario file"``.
    error
        The ``InputError`` subclass raised for a file that is there but unusable.
    limit
        Largest size accepted, bytes.

    Raises
    ------
    FileNotFoundError
        ``"<path>: no such <what>"``.
    InputError
        Of class ``error``, naming the file: a directory, device, FIFO or
        socket; larger than ``limit``; or unreadable (permissions).
    """
    file = Path(path)
    try:
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    except FileNotFoundError:
        raise FileNotFoundError(f"{file}: no such {what}") from None
    except OSError as failure:
        raise error(f"cannot open the {what} ({failure.strerror or type(failure).__name__})", file=file) from None
    try:
        status = os.fstat(fd)
        if not stat.S_ISREG(status.st_mode):
            raise error(f"is {file_kind(status.st_mode)}, expected {_a(what)}", file=file)
        if status.st_size > limit:
            raise error(f"{_mebibytes(status.st_size)} is larger than the {_mebibytes(limit)} limit of {_a(what)}", file=file)
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, limit + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as failure:
        raise error(f"cannot read the {what} ({failure.strerror or type(failure).__name__})", file=file) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > limit:
        raise error(f"grew beyond the {_mebibytes(limit)} limit of {_a(what)} while it was read", file=file)
    return data


def read_input_text(
    path: str | Path, what: str, error: type[InputError] = InputError, limit: int = MAX_INPUT_BYTES
) -> str:
    """``read_input_bytes`` decoded as UTF-8 without a leading byte-order mark; undecodable bytes are an ``error`` naming the file and the byte offset."""
    data = read_input_bytes(path, what, error, limit)
    try:
        return data.decode("utf-8").removeprefix("\ufeff")
    except UnicodeDecodeError as failure:
        raise error(
            f"not UTF-8 text (byte {failure.start} is {data[failure.start]:#04x}), expected {_a(what)}", file=path
        ) from None
