"""Files written whole or not at all: a temporary name beside the target (hidden, naming the host
and process that writes it), renamed over the target once complete; and the clean-up of the
temporaries that killed processes of this host left behind."""
import os
import re
import socket
from pathlib import Path


def temporary_name(path):
    path = Path(path)
    hidden = path.name if path.name.startswith(".") else f".{path.name}"
    return path.with_name(f"{hidden}.{socket.gethostname()}.{os.getpid()}.tmp")


def write_text_atomic(path, text):
    path = Path(path)
    tmp = temporary_name(path)
    tmp.write_text(text)
    os.replace(tmp, path)
    return path


def remove_stale_temporaries(directory):
    """Delete this host's temporaries in directory whose writing process is gone."""
    host = socket.gethostname()
    for tmp in Path(directory).glob(".*.tmp"):
        m = re.search(r"\.(\d+)\.tmp$", tmp.name)
        if m is None or not tmp.name.endswith(f".{host}.{m.group(1)}.tmp"):
            continue   # another host's, or not ours
        try:
            os.kill(int(m.group(1)), 0)
        except ProcessLookupError:
            tmp.unlink(missing_ok=True)
        except PermissionError:
            pass
