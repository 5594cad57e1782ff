"""Safe file output (checked paths, atomic files and file sets) and terminal progress.

Output paths are checked before any work starts (:func:`check_output`): the parent exists
or can be created and is writable, a file is not a directory nor a directory a file, the
suffix is one that is written, special files (devices, FIFOs, sockets) are refused. A
symbolic link is written through: the file it points to is replaced, the link stays.

A file is written to a temporary file in the target's directory and renamed over the
target (:func:`atomic_path`), so a reader never sees a half-written file and an
interrupted run leaves the previous result intact. A result made of several files is
written into a temporary sibling directory, with a manifest (``manifest.json``: every
file's size and SHA-256) written last, and then exchanged with the target directory in
one atomic rename (:func:`write_file_set`); :func:`read_manifest` checks a set against its
manifest. New files and directories get the permissions of the user's umask (0644 and 0755
under the usual 022); a file that is replaced keeps its permissions.
"""

from __future__ import annotations

import ctypes
import hashlib
import json
import os
import shutil
import stat
import sys
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterator

from . import interrupts
from .errors import InputError, OutputError

__all__ = ["FIGURE_SUFFIXES", "MANIFEST", "Output", "Progress", "atomic_path", "check_output", "read_manifest",
           "save_figure", "write_file_set", "write_text"]

#: Figure formats written by :func:`save_figure` (matplotlib's Agg canvas).
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
#: The manifest of a file set, written last.
MANIFEST = "manifest.json"
MANIFEST_FORMAT = "symrotor-file-set-1"


@dataclass(frozen=True)
class Output:
    """What an output path must be.

    Attributes
    ----------
    kind : str
        ``"file"`` or ``"directory"``.
    suffixes : tuple
        Allowed suffixes of a file (lower case, with the dot); empty: any.
    members : tuple or None
        For a directory replaced as a whole (:func:`write_file_set`): the only names it may
        already hold (a previous set's files and manifest), so that nothing else in it is
        lost; None: a directory written into, whatever it holds.
    """

    kind: str = "file"
    suffixes: tuple = ()
    members: tuple | None = None


def _mode(path: Path, directory: bool = False) -> int:
    """Permissions for a new file (or directory) at ``path``: those of the file it replaces, else the umask's."""
    try:
        st = os.stat(path)
        if stat.S_ISREG(st.st_mode) or (directory and stat.S_ISDIR(st.st_mode)):
            return stat.S_IMODE(st.st_mode)
    except OSError:
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return (0o777 if directory else 0o666) & ~mask


def resolved(path: str | Path) -> Path:
    """``path`` with a symbolic link followed to its target (written through, never replaced)."""
    path = Path(path)
    return Path(os.path.realpath(path)) if path.is_symlink() else path


def _existing_ancestor(path: Path) -> Path:
    """The nearest ancestor of ``path`` (itself excluded) that exists."""
    parent = path.absolute().parent
    while not os.path.lexists(parent):
        parent = parent.parent
    return parent


def _problem(path: Path, spec: Output) -> str | None:
    """What is wrong with writing ``spec`` at ``path`` (already resolved), or None."""
    if os.path.lexists(path):
        mode = os.stat(path).st_mode
        if spec.kind == "file" and stat.S_ISDIR(mode):
            return "is a directory; give a file name"
        if spec.kind == "directory" and not stat.S_ISDIR(mode):
            return "is not a directory" if stat.S_ISREG(mode) else "is a special file (device, FIFO or socket); refused"
        if not (stat.S_ISDIR(mode) or stat.S_ISREG(mode)):
            return "is a special file (device, FIFO or socket); refused"
        if spec.kind == "directory" and spec.members is not None:
            foreign = sorted(set(os.listdir(path)) - set(spec.members))
            if foreign:
                return (f"holds other files ({', '.join(foreign[:3])}{', ...' if len(foreign) > 3 else ''}), which "
                        "replacing it would lose; give a new or empty directory, or one a previous run wrote")
    if spec.kind == "file" and spec.suffixes and path.suffix.lower() not in spec.suffixes:
        allowed = spec.suffixes if len(spec.suffixes) == 1 else (", ".join(spec.suffixes[:-1]) + " or " + spec.suffixes[-1],)
        return f"must end in {allowed[0]}"
    ancestor = _existing_ancestor(path)
    if not ancestor.is_dir():
        return f"cannot be created: {ancestor} is not a directory"
    if not os.access(ancestor, os.W_OK | os.X_OK):
        return f"cannot be written: no permission to write in {ancestor}"
    return _probe(ancestor)


def _probe(directory: Path) -> str | None:
    """Create and remove a file in ``directory``: what cannot be seen from permissions alone
    (a read-only or pseudo file system, or root, whom every permission check passes)."""
    try:
        fd, tmp = tempfile.mkstemp(prefix=".symrotor-probe-", dir=directory)
    except OSError as exc:
        return f"cannot be written: {exc.strerror or exc} (in {directory})"
    os.close(fd)
    os.unlink(tmp)
    return None


def check_output(path: str | Path, spec: Output, name: str) -> Path:
    """Check an output path before any work starts; return it resolved.

    Parameters
    ----------
    path : str or Path
        The path given.
    spec : Output
        What it must be.
    name : str
        The option it came from, for the message (e.g. ``"--save"``).

    Raises
    ------
    InputError
        Naming the option, the path and what is wrong.
    """
    if not str(path).strip():
        raise InputError("argument", name, "must be a path (got an empty string)")
    target = resolved(path)
    try:
        dangling = Path(path).is_symlink() and not os.path.isdir(target.parent)
        problem = (f"is a symbolic link to {target}, whose directory does not exist; refused (a link is written "
                   "through, and its target's directories are not made)") if dangling else _problem(target, spec)
    except OSError as exc:
        problem = f"cannot be checked: {exc.strerror or exc}"
    if problem:
        raise InputError("argument", name, f"{path} {problem}")
    return target


def _refuse_special(target: Path) -> None:
    """Raise if ``target`` exists and is neither a regular file nor a directory."""
    if os.path.lexists(target) and not (target.is_file() or target.is_dir()):
        raise OutputError(str(target), "is a special file (device, FIFO or socket); refused")


@contextmanager
def atomic_path(target: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it onto ``target`` on success.

    Parameters
    ----------
    target : str or Path
        Final file name (a symbolic link is written through). Its directory is created if
        needed.

    Raises
    ------
    OutputError
        If the file cannot be written (no space, no permission, a special file).
    """
    target = resolved(target)
    _refuse_special(target)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
        os.close(fd)
    except OSError as exc:
        raise OutputError(str(target), f"cannot be written: {exc.strerror or exc}") from None
    try:
        yield Path(tmp)
        os.chmod(tmp, _mode(target))
        os.replace(tmp, target)
    except OSError as exc:
        raise OutputError(str(target), f"cannot be written: {exc.strerror or exc}") from None
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_text(target: str | Path, text: str) -> None:
    """Write ``text`` to ``target`` atomically (UTF-8)."""
    with atomic_path(target) as tmp:
        tmp.write_text(text, encoding="utf-8")


def save_figure(fig, target: str | Path, **kwargs) -> None:
    """Save a matplotlib figure atomically (format from the target's suffix, :data:`FIGURE_SUFFIXES`)."""
    fmt = Path(target).suffix.lstrip(".").lower() or "png"
    with atomic_path(target) as tmp:
        fig.savefig(tmp, format=fmt, **kwargs)


def sha256_file(path: Path) -> str:
    """SHA-256 of a file's bytes, read in blocks (hex)."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


def _exchange(a: Path, b: Path) -> bool:
    """Swap two directories in one atomic rename (Linux ``renameat2``); False where unsupported."""
    try:
        fun = ctypes.CDLL(None, use_errno=True).renameat2
    except (AttributeError, OSError):
        return False
    fun.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    if fun(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) == 0:
        return True
    err = ctypes.get_errno()
    if err in (38, 22, 95):  # ENOSYS, EINVAL, EOPNOTSUPP: the system or file system cannot
        return False
    raise OSError(err, os.strerror(err), str(b))


def _swap_into_place(tmp: Path, target: Path) -> None:
    """Put the complete directory ``tmp`` at ``target``; the old set (if any) is removed after."""
    if not os.path.lexists(target):
        os.rename(tmp, target)
        return
    if not _exchange(tmp, target):
        # Without an atomic exchange: two renames, with a moment between them in which the
        # old set has moved aside (readers find no manifest and wait or retry).
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old.", dir=target.parent))
        os.rename(target, old / target.name)
        os.rename(tmp, target)
        tmp = old
    shutil.rmtree(tmp, ignore_errors=True)


def write_file_set(target: str | Path, writers: dict[str, Callable[[Path], None]], info: dict) -> dict[str, str]:
    """Write several files as one set: a kill at any instant leaves the old set or the new one.

    Parameters
    ----------
    target : str or Path
        The directory of the set; created, or replaced as a whole (a symbolic link is
        followed). It must hold nothing but a previous set (checked).
    writers : dict
        ``name -> write(path)``: each writes one file.
    info : dict
        Written into the manifest beside the files (JSON).

    Returns
    -------
    dict
        The final path of each file by name.

    Raises
    ------
    OutputError
        If the set cannot be written.
    """
    target = resolved(target)
    spec = Output("directory", members=(*writers, MANIFEST))
    problem = _problem(target, spec)
    if problem:
        raise OutputError(str(target), problem)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    except OSError as exc:
        raise OutputError(str(target), f"cannot be written: {exc.strerror or exc}") from None
    try:
        files = {}
        for name, write in writers.items():
            write(tmp / name)
            os.chmod(tmp / name, _mode(target / name))
            files[name] = {"bytes": (tmp / name).stat().st_size, "sha256": sha256_file(tmp / name)}
        manifest = {"format": MANIFEST_FORMAT, "files": files, **info}
        (tmp / MANIFEST).write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
        os.chmod(tmp / MANIFEST, _mode(target / MANIFEST))
        os.chmod(tmp, _mode(target, directory=True))
        _swap_into_place(tmp, target)
    except OSError as exc:
        raise OutputError(str(target), f"cannot be written: {exc.strerror or exc}") from None
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return {name: str(target / name) for name in writers}


def read_manifest(directory: str | Path) -> dict:
    """The manifest of a file set, after checking every file it lists against it.

    Raises
    ------
    InputError
        If the manifest is missing or unreadable, or a file is missing or differs from it.
    """
    directory = Path(directory)
    try:
        manifest = json.loads((directory / MANIFEST).read_text(encoding="utf-8"))
        files = manifest["files"]
    except (OSError, ValueError, KeyError, TypeError):
        raise InputError(str(directory), MANIFEST, "missing or unreadable: not a complete set of files") from None
    for name, entry in files.items():
        path = directory / name
        if not path.is_file() or path.stat().st_size != entry["bytes"] or sha256_file(path) != entry["sha256"]:
            raise InputError(str(directory), name, "missing or not the file the manifest lists")
    return manifest


class Progress:
    """One line per stage on stderr when it is a terminal and output is not JSON.

    ``$SYMROTOR_PROGRESS=1`` prints the stage lines in any case (for scripts watching a
    run); the march's progress bar is drawn only on a terminal, and there its first update
    is a stage line of its own (``march: first steps done``), so that a script knows the
    march has begun stepping.

    Parameters
    ----------
    enabled : bool
        Whether to print at all (False with ``--json``).

    Attributes
    ----------
    last : str or None
        The last stage announced (printed or not): where an interrupted run was.
    """

    def __init__(self, enabled: bool) -> None:
        tty = sys.stderr.isatty()
        forced = os.environ.get("SYMROTOR_PROGRESS", "").strip() not in ("", "0")
        self.enabled = (enabled and tty) or forced
        self.bars = enabled and tty
        self.last: str | None = None
        self._bar_open = False
        self._stepping = False

    def stage(self, text: str) -> None:
        """Announce a stage of the work; first raise an interrupt that arrived in the last
        stage and that CasADi swallowed (a checkpoint, :mod:`symrotor.interrupts`)."""
        interrupts.check()
        self.last = text
        if self.enabled:
            self.close()
            print(f"  .. {text}", file=sys.stderr, flush=True)

    def bar(self, done: int, total: int) -> None:
        """Draw a progress bar of ``done`` out of ``total`` steps (a march's ``progress`` callback)."""
        if not self.bars:
            if self.enabled and not self._stepping:
                self._stepping = True
                print("  .. march: first steps done", file=sys.stderr, flush=True)
            return
        width = 40
        fill = int(width * done / max(total, 1))
        sys.stderr.write(f"\r  march [{'#' * fill}{'.' * (width - fill)}] {done}/{total} steps")
        sys.stderr.flush()
        self._bar_open = True

    def status(self, text: str) -> None:
        """A status line (a sweep's cases done): redrawn in place on a terminal, else a stage line
        of its own when stage lines are printed."""
        if self.bars:
            sys.stderr.write(f"\r  {text}\033[K")
            sys.stderr.flush()
            self._bar_open = True
        elif self.enabled:
            print(f"  .. {text}", file=sys.stderr, flush=True)

    def close(self) -> None:
        """End a progress bar's line."""
        if self._bar_open:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self._bar_open = False
