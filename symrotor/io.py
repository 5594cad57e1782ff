"""Atomic file output and terminal progress.

Results are written to a temporary file in the target's directory and then renamed over
the target, so a reader never sees a half-written file and an interrupted run leaves the
previous result intact.
"""

from __future__ import annotations

import os
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator


@contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it onto ``target`` on success.

    Parameters
    ----------
    target : str or Path
        Final file name. Its directory is created if needed.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text(target: str | Path, text: str) -> None:
    """Write ``text`` to ``target`` atomically."""
    with atomic_path(target) as tmp:
        tmp.write_text(text)


def save_figure(fig, target: str | Path, **kwargs) -> None:
    """Save a matplotlib figure atomically (format from the target's suffix)."""
    fmt = Path(target).suffix.lstrip(".") or "png"
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format=fmt, **kwargs)


class Progress:
    """One line per stage on stderr when it is a terminal and output is not JSON.

    Parameters
    ----------
    enabled : bool
        Whether to print at all.
    """

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled and sys.stderr.isatty()

    def stage(self, text: str) -> None:
        """Announce a stage of the work."""
        if self.enabled:
            print(f"  .. {text}", file=sys.stderr, flush=True)
