"""The run folder's records: one JSON line per finished trial, which ``--resume`` reads back."""

from __future__ import annotations

import json
import os
from pathlib import Path

from drake_ferl.cli import UsageError

RECORDS_FILE = "records.jsonl"
SETTINGS_FILE = "settings.json"
SUMMARY_FILE = "summary.json"


def read_records(path: Path, *, repair: bool = False) -> list[dict]:
    """The records of ``path``. A partial last line (a write cut short) is dropped, and with
    ``repair`` cut off the file, so appending goes on cleanly."""
    if not path.is_file():
        return []
    data = path.read_bytes()
    complete_end = data.rfind(b"\n") + 1
    records = []
    for number, line in enumerate(data[:complete_end].splitlines(), 1):
        if not line.strip():
            continue
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            raise UsageError(f"{path}:{number} is not a JSON record; repair or remove it") from None
    tail = data[complete_end:]
    if tail.strip():
        try:
            records.append(json.loads(tail))
            complete = True
        except json.JSONDecodeError:
            complete = False
        if repair:
            with open(path, "r+b") as handle:
                if complete:  # a whole record without its newline
                    handle.seek(0, os.SEEK_END)
                    handle.write(b"\n")
                else:
                    handle.truncate(complete_end)
    return records


class RecordWriter:
    """Appends one JSON line per record, flushed and synced, so a crash loses no finished one."""

    def __init__(self, path: Path) -> None:
        self._handle = open(path, "a", encoding="utf-8")  # closed in close()

    def write(self, record: dict) -> None:
        self._handle.write(json.dumps(record) + "\n")
        self._handle.flush()
        os.fsync(self._handle.fileno())

    def close(self) -> None:
        self._handle.close()
