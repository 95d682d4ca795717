"""Writing files so that a failure never leaves half a file nor loses the old one: the data
goes to a new file beside the destination (created with the usual permissions), which is
synced and renamed over it."""

from __future__ import annotations

import contextlib
import os
import secrets
from typing import Callable

from ._core import BixelsFileError


def atomic_write(path: str, write: Callable[[str], object], what: str = "file") -> None:
    """Calls write(tmp) on a new file beside path, then renames it over path. Any failure
    raises BixelsFileError("cannot write <what> '<path>': <reason>") and removes tmp."""
    folder, base = os.path.split(path)
    tmp = os.path.join(folder, f".{base}.tmp-{secrets.token_hex(4)}")
    try:
        os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except OSError as e:
        raise BixelsFileError(f"cannot write {what} '{path}': {e.strerror or e}") from None
    try:
        write(tmp)
        with open(tmp, "rb+") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except Exception as e:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        reason = e.strerror if isinstance(e, OSError) and e.strerror else str(e)
        raise BixelsFileError(f"cannot write {what} '{path}': {reason}") from None
