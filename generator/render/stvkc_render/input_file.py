"""Bounded reads, as generator/common/input_file.cpp: only a regular file is read (a FIFO would
block open() forever, a symlink to /dev/zero would be read until memory runs out), and only up to
a limit checked before the first byte. STVKC_MAX_INPUT_BYTES replaces every default limit."""
import errno
import os
import stat

SETTING = "STVKC_MAX_INPUT_BYTES"
MAX_MODEL_HEADER_BYTES = 64 << 20  # as kMaxModelHeaderBytes
MAX_MODEL_PAYLOAD_BYTES = 8 << 30  # as kMaxModelPayloadBytes
MAX_SCENE_BYTES = 16 << 20  # as kMaxSceneBytes
_CHUNK_BYTES = 1 << 20


class InputFileError(Exception):
    """A file that cannot be read; the message starts with its path."""


def limit(default):
    text = os.environ.get(SETTING, "")
    if not text:
        return default
    if not text.isdigit() or int(text) == 0:
        raise InputFileError(f"{SETTING}={text}: expected a positive number of bytes")
    return int(text)


def _kind(mode):
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return None if stat.S_ISREG(mode) else "not a regular file"


def read(path, what, fix, default_limit):
    """The bytes of `path`, or InputFileError naming what is wrong with it."""
    try:
        st = os.stat(path)
    except OSError as e:
        if e.errno == errno.ELOOP:
            raise InputFileError(f"{path}: the {what} is a symlink loop; {fix}") from None
        if e.errno in (errno.ENOENT, errno.ENOTDIR):
            if os.path.islink(path):
                raise InputFileError(f"{path}: the {what} is a symlink to a missing file; "
                                     f"{fix}") from None
            raise InputFileError(f"{path}: {what} not found; {fix}") from None
        raise InputFileError(f"{path}: cannot read the {what} ({e.strerror}); check its "
                             f"permissions") from None
    kind = _kind(st.st_mode)
    if kind:
        if os.path.islink(path):
            kind = f"a symlink to {os.readlink(path)}, {kind}"
        raise InputFileError(f"{path}: is {kind}, not a {what}; {fix}")
    cap = limit(default_limit)

    def too_big(size):
        return InputFileError(f"{path}: the {what} has {size} bytes, more than the limit of "
                              f"{cap}; set {SETTING} to a larger number of bytes if it is really "
                              f"that big (docs/limits.md)")
    if st.st_size > cap:
        raise too_big(st.st_size)
    try:
        # O_NONBLOCK: if the path became a FIFO since stat, open must not wait for a writer.
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as e:
        raise InputFileError(f"{path}: cannot open the {what} ({e.strerror}); check its "
                             f"permissions") from None
    with os.fdopen(fd, "rb") as f:
        kind = _kind(os.fstat(f.fileno()).st_mode)
        if kind:
            raise InputFileError(f"{path}: is {kind}, not a {what}; {fix}")
        # In chunks, never one read of cap + 1: Python reserves the whole buffer up front, so an
        # 8 GiB cap failed a 10 KB model under `ulimit -v 6000000`. A file that grew past its stat
        # size is still caught, one chunk past the cap.
        chunks, total = [], 0
        try:
            while chunk := f.read(min(_CHUNK_BYTES, cap + 1 - total)):
                chunks.append(chunk)
                total += len(chunk)
                if total > cap:
                    raise too_big(total)
        except OSError as e:
            raise InputFileError(f"{path}: cannot read the {what} ({e.strerror})") from None
    return b"".join(chunks)
