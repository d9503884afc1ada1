"""Reading a YAML file's text: only a regular file, at most :data:`MAX_FILE_BYTES`, in
UTF-8; a file another names must be a ``.yaml``/``.yml`` file."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from ...errors import ConfigError

__all__ = ["MAX_FILE_BYTES", "YAML_SUFFIXES", "read_yaml_text"]

#: Largest YAML file read [bytes]: 10,000 obstacles (as many as a world may have) take about
#: 0.75 MB, a thousand robots with inline models less; a bigger file would take tens of seconds
#: to read before the list bounds could refuse it.
MAX_FILE_BYTES = 2 * 2 ** 20
#: Suffixes of the files a YAML file may include.
YAML_SUFFIXES = (".yaml", ".yml")

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
          (stat.S_ISFIFO, "a named pipe (FIFO)"), (stat.S_ISSOCK, "a socket"))


def _kind(mode: int) -> str:
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def read_yaml_text(path: str | Path, *, named_by: tuple[str | None, str | None, int | None] = (None, None, None),
                   max_bytes: int = MAX_FILE_BYTES) -> str:
    """The text of a YAML file: a regular file of at most ``max_bytes``, in UTF-8.

    ``named_by`` is ``(file, key, line)`` of the reference to this file; when given (an
    include), the file must end in ``.yaml`` or ``.yml``. Errors name the referring file
    and key, or the file itself.
    """
    include = named_by[0] is not None or named_by[1] is not None
    text_path = os.fspath(path)
    shown = text_path.replace("\0", "\\0")
    # an include's error names the file and key that name it, and the included path; a
    # file's own error names the file
    where = {"file": named_by[0], "key": named_by[1], "line": named_by[2]} if include else {"file": shown}
    subject = f"cannot read {shown}: " if include else ""
    if "\0" in text_path:
        raise ConfigError("a file path must not contain a null byte", **where)
    path = Path(text_path)
    if include and path.suffix.lower() not in YAML_SUFFIXES:
        raise ConfigError(f"not a YAML file: {path} (a file named here must end in .yaml or .yml)", **where)
    try:
        info = os.stat(path)           # before opening: opening a FIFO or a device may block
    except FileNotFoundError:
        raise ConfigError(f"file not found: {path}" if include else "file not found", **where) from None
    except OSError as exc:
        raise ConfigError(f"{subject}{exc.strerror or exc}", **where) from None
    if not stat.S_ISREG(info.st_mode):
        raise ConfigError(f"{subject}{_kind(info.st_mode)}, not a regular file", **where)
    limit = f"{subject}larger than {max_bytes / 2 ** 20:g} MiB (the limit for a YAML file)"
    if info.st_size > max_bytes:   # the whole file is too big: its first line is the place
        raise ConfigError(limit, **(where if include else {**where, "line": 1}))
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise ConfigError(f"{subject}{exc.strerror or exc}", **where) from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):     # replaced since the stat above
            raise ConfigError(f"{subject}not a regular file", **where)
        chunks = []
        left = max_bytes + 1
        while left > 0:
            chunk = os.read(fd, min(left, 1 << 20))
            if not chunk:
                break
            chunks.append(chunk)
            left -= len(chunk)
    except OSError as exc:
        raise ConfigError(f"{subject}{exc.strerror or exc}", **where) from None
    finally:
        os.close(fd)
    data = b"".join(chunks)
    if len(data) > max_bytes:
        raise ConfigError(limit, **where)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ConfigError(f"not UTF-8 text: byte 0x{data[exc.start]:02x} cannot be decoded",
                          file=str(path), line=line) from None
