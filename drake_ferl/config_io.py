"""Loading and saving the config dataclasses as YAML, and the atomic file writes that every
output of the package goes through.

Why ``from_dict`` and not Drake's ``yaml_load_typed`` (tried with drake 1.58.0): it fills a
default instance field by field with ``setattr``, so it cannot load a frozen dataclass
(FrozenInstanceError), and it never runs ``__post_init__``, so ``x: -2.0`` loads where
``x`` must be > 0; its errors also lack the dotted field name (``could not convert string to
float: 'abc'``, not ``ppo.learning_rate: ...``) that the CLIs print.
"""

from __future__ import annotations

import dataclasses
import os
import tempfile
import types
import typing
from pathlib import Path
from typing import Any

import yaml


class ConfigError(ValueError):
    """A configuration value or file is invalid; the message names it."""


def require(condition: bool, message: str) -> None:
    """A config's check in ``__post_init__``: ConfigError(message) unless ``condition``."""
    if not condition:
        raise ConfigError(message)


def from_dict[T](cls: type[T], data: Any, where: str = "") -> T:
    """Build dataclass ``cls`` from a mapping, checking every key and type by name."""
    prefix = f"{where}." if where else ""
    if not isinstance(data, dict):
        raise ConfigError(f"{where or 'config'} must be a mapping, got {type(data).__name__}")
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - set(fields))
    if unknown:
        raise ConfigError(f"unknown config field {prefix}{unknown[0]} "
                          f"(known: {', '.join(sorted(fields))})")
    missing = [n for n, f in fields.items() if n not in data and f.default is dataclasses.MISSING
               and f.default_factory is dataclasses.MISSING]
    if missing:
        raise ConfigError(f"config field {prefix}{missing[0]} is missing")
    kwargs = {}
    for name, value in data.items():
        kwargs[name] = _coerce(hints[name], value, f"{prefix}{name}")
    try:
        return cls(**kwargs)
    except ConfigError as error:
        raise ConfigError(f"{error}" if not where else f"{where}: {error}") from None


def _coerce(hint: Any, value: Any, where: str) -> Any:
    if dataclasses.is_dataclass(hint):
        return from_dict(hint, value, where)
    origin = typing.get_origin(hint)
    if origin in (typing.Union, types.UnionType):
        options = [h for h in typing.get_args(hint) if h is not type(None)]
        if value is None:
            return None
        return _coerce(options[0], value, where)
    if origin in (list, tuple):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"config field {where} must be a list, got {value!r}")
        (item,) = typing.get_args(hint)[:1]
        return origin(_coerce(item, v, f"{where}[{i}]") for i, v in enumerate(value))
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"config field {where} must be true or false, got {value!r}")
        return value
    if hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"config field {where} must be an integer, got {value!r}")
        return value
    if hint is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"config field {where} must be a number, got {value!r}")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"config field {where} must be a string, got {value!r}")
        return value
    return value


def to_dict(config: Any) -> dict[str, Any]:
    """The plain-data form of a config dataclass, ready for YAML."""
    return dataclasses.asdict(config)


BASE_KEY = "base"  # a config file's key naming the file it extends (relative to itself)


def load_config[T](cls: type[T], path: str | os.PathLike[str]) -> T:
    """Load dataclass ``cls`` from a YAML file; a bad field is reported with the file's name.

    A file may extend another: ``base: other.yaml`` (relative to the file) loads that one
    first, and this file's fields replace its fields, section by section (a nested mapping
    merges into the base's; anything else replaces it). Bases may have bases."""
    path = Path(path)
    try:
        return from_dict(cls, _load_yaml_with_bases(path, ()))
    except ConfigError as error:
        if str(error).startswith("config file "):
            raise
        raise ConfigError(f"{path}: {error}") from None


def _load_yaml_with_bases(path: Path, chain: tuple[Path, ...]) -> dict[str, Any]:
    if not path.is_file():
        where = f" (the base of {chain[-1]})" if chain else ""
        raise ConfigError(f"config file {path} does not exist{where}")
    if path.resolve() in chain:
        raise ConfigError(f"config file {path}: its bases form a loop "
                          f"({' -> '.join(str(p) for p in (*chain, path.resolve()))})")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as error:
        raise ConfigError(f"config file {path} is not valid YAML: {error}") from None
    if not isinstance(data, dict) or BASE_KEY not in data:
        return data
    base = data.pop(BASE_KEY)
    if not isinstance(base, str):
        raise ConfigError(f"config file {path}: {BASE_KEY} must be a file name, got {base!r}")
    return _merged(_load_yaml_with_bases(path.parent / base, (*chain, path.resolve())), data)


def _merged(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``changes`` laid over it: mappings merge key by key, the rest replaces."""
    out = dict(base)
    for key, value in changes.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merged(out[key], value)
        else:
            out[key] = value
    return out


def with_overrides[T](config: T, **changes: Any) -> T:
    """A validated copy of ``config`` with some fields replaced (None values are ignored)."""
    changes = {k: v for k, v in changes.items() if v is not None}
    return dataclasses.replace(config, **changes)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file and a rename: never half-written."""
    atomic_write_bytes(path, text.encode())


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def save_yaml(path: str | os.PathLike[str], config: Any) -> None:
    """Write a config dataclass as YAML, atomically."""
    atomic_write_text(path, yaml.safe_dump(to_dict(config), sort_keys=False))
