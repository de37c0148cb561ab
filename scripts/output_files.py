"""Writing result files into a folder the user named, which may hold anything: the Python side of
src/run/output_files.hpp, for the figures and the studies.

Every file is made as a private temporary file beside its final name (created exclusively, so
never through a symlink planted in the folder, and never by truncating a file another process
has open), synced and renamed into place: a file with its final name is whole. A folder that is
being written is held by an exclusive lock on DIR/.tethys.lock, the lock `tethys run` takes.
"""
import contextlib
import errno
import fcntl
import os
import stat
import tempfile

LOCK_NAME = ".tethys.lock"

# The process's umask, for the permissions of the files made (mkstemp makes them 0600).
_UMASK = os.umask(0)
os.umask(_UMASK)


class OutputBusy(OSError):
    """The output folder is in use: another process holds its lock (a run writing into it)."""


@contextlib.contextmanager
def folder_lock(folder):
    """Holds the exclusive lock of folder (made if missing) for the block. OutputBusy when
    another process holds it; OSError when the lock file is not a regular file."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, LOCK_NAME)
    # (O_NONBLOCK: a FIFO planted under the name must not hang the open)
    fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC | os.O_NONBLOCK,
                 0o666)
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise OSError(errno.EINVAL, f"cannot lock {folder}: {path} is not a regular file")
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise OutputBusy(errno.EBUSY, f"{folder} is in use: another process is writing into "
                             f"it (it holds {path}); wait for it to end or write elsewhere")
        yield
    finally:
        os.close(fd)


@contextlib.contextmanager
def new_file(folder, name):
    """Yields the path of a new private file beside folder/name (name.partial- and random
    letters) for the block to write; when the block ends the file is synced and renamed to
    folder/name, or removed if the block raised."""
    fd, tmp = tempfile.mkstemp(prefix=name + ".partial-", dir=folder)
    os.close(fd)
    try:
        yield tmp
        fd = os.open(tmp, os.O_RDONLY | os.O_NOFOLLOW | os.O_CLOEXEC)
        try:
            os.fsync(fd)
            os.fchmod(fd, 0o666 & ~_UMASK)
        finally:
            os.close(fd)
        os.replace(tmp, os.path.join(folder, name))
    except BaseException:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        raise


def write_text(folder, name, text):
    """folder/name with the text, by way of new_file."""
    with new_file(folder, name) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)


def open_for_append(path):
    """path opened to append text (made if missing), never through a symlink."""
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC,
                 0o666)
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise OSError(errno.EINVAL, f"{path} is not a regular file")
    return os.fdopen(fd, "a", encoding="utf-8")


def read_regular(path, limit):
    """The bytes of path, refused (ValueError, naming it) unless it is a regular file of at most
    limit bytes: a FIFO, a device or a huge file must not hang or exhaust the reader."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
    with os.fdopen(fd, "rb") as f:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise ValueError(f"{path} is not a regular file")
        if st.st_size > limit:
            raise ValueError(f"{path} is {st.st_size} bytes, more than the {limit} allowed")
        data = f.read(limit + 1)
        if len(data) > limit:
            raise ValueError(f"{path} is more than the {limit} bytes allowed")
        return data
