"""Load and validate model files (TOML, ``schema = "gearframe/1"``) into a :class:`Model`."""

from __future__ import annotations

import copy
import hashlib
import importlib.resources
import json
import os
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from .. import plugins
from ..errors import InputError, suggest
from .bind import check_references
from .planetary_schema import drop_unset_fields
from .schema import SCHEMA_VERSION, ModelSpec


@dataclass
class Model:
    """A validated model: typed fields in SI (``spec``), the raw input, provenance.

    ``raw`` is the mapping as read (quantity strings kept) so that sweeps can
    change one field and re-validate; ``content_hash`` is a SHA-256 of the
    normalised SI content, stable across formatting and unit spelling.
    """

    spec: ModelSpec
    raw: dict[str, Any]
    source: str = "<dict>"
    base_dir: str | None = None  # folder of the model file: relative file references resolve here
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def content_hash(self) -> str:
        if "hash" not in self._cache:
            data = self.spec.model_dump(mode="json", by_alias=True)
            # fields added after the first release hash only when set, so that existing hashes
            # (sweep stores, provenance) stay valid
            for table, defaults in (("gears", {"min_tip_thickness": None, "allow_undercut": False}),
                                    ("meshes", {"allow_interference": False}),
                                    ("bearings", {"ktorsion": 0.0, "cxy": 0.0, "cyx": 0.0})):
                for row in data.get(table, []):
                    for k, v in defaults.items():
                        if k in row and row[k] == v:
                            del row[k]
            if not data.get("planetary_sets"):  # added by issue 15: absent tables keep old hashes
                data.pop("planetary_sets", None)
            drop_unset_fields(data.get("planetary_sets", []))  # later planetary fields hash only when set
            for i, ps in enumerate(self.spec.planetary_sets):  # plugin parameters in SI, as for meshes
                for part in ("sun_planet", "ring_planet"):
                    pm = getattr(ps, part)
                    data["planetary_sets"][i][part]["stiffness"] = {"model": pm.stiffness.model,
                                                                    **_jsonable(pm.stiffness.params)}
                    data["planetary_sets"][i][part]["deviations"] = [
                        {"model": d.model, **_jsonable(d.params)} for d in pm.deviations]
            if data.get("operation", {}).get("gyroscopic") is True:  # issue 18: default on, hashed when off
                del data["operation"]["gyroscopic"]
            if data.get("solver", {}).get("residual_vectors") is False:  # #13/#18 session 4: hashed when on
                del data["solver"]["residual_vectors"]
            if data.get("solver", {}).get("gyroscopic_partners") == "auto":  # #18 session 5: hashed when not
                del data["solver"]["gyroscopic_partners"]
            if data.get("solver", {}).get("bearing_modes") == "ritz":  # #18 session 5: hashed when "recompute"
                del data["solver"]["bearing_modes"]
            for i, m in enumerate(self.spec.meshes):
                data["meshes"][i]["stiffness"] = {"model": m.stiffness.model,
                                                  **_hash_params("stiffness", m.stiffness)}
                data["meshes"][i]["deviations"] = [
                    {"model": d.model, **_jsonable(d.params)} for d in m.deviations
                ]
            data["excitations"] = [{"model": x.model, **_jsonable(x.params)} for x in self.spec.excitations]
            if not data["excitations"]:  # (added in issue #18: older models keep their hash)
                del data["excitations"]
            text = json.dumps(data, sort_keys=True, separators=(",", ":"))
            self._cache["hash"] = hashlib.sha256(text.encode()).hexdigest()[:16]
        return self._cache["hash"]

    def replace(self, changes: Mapping[str, Any]) -> Model:
        """A new validated model with fields changed, by path (``meshes[0].deviations[0].depth``)."""
        raw = copy.deepcopy(self.raw)
        for path, value in changes.items():
            set_field(raw, path, value, self.source)
        return load(raw, source=self.source, base_dir=self.base_dir)

    def __repr__(self) -> str:
        s = self.spec
        return (
            f"<gearframe.Model {s.name!r}: {len(s.shafts)} shafts, {len(s.gears)} gears, "
            f"{len(s.meshes)} meshes, hash {self.content_hash}>"
        )


def _jsonable(params: Mapping[str, Any]) -> dict[str, Any]:
    out = {}
    for k, v in params.items():
        if hasattr(v, "tolist"):
            v = v.tolist()
        out[k] = v
    return out


def _hash_params(group: str, cfg: Any) -> dict[str, Any]:
    """A plugin row's parameters for the content hash: those declared ``hashed_at_default=False``
    are left out while they hold their default (see :class:`gearframe.plugins.Param`)."""
    out = _jsonable(cfg.params)
    try:
        declared = plugins.get(group, cfg.model).parameters
    except Exception:  # an unknown plugin is reported at load; hash what is there
        return out
    for k, p in declared.items():
        if not p.hashed_at_default and k in out and out[k] == p.default:
            del out[k]
    return out


_PLAIN_KEY = re.compile(r"[\w\-]+")


def _loc_to_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        elif part in ("function-after", "function-before", "list", "float", "str", "int"):
            continue
        elif isinstance(part, str) and ("[" in part or part.startswith("function")):
            continue
        elif isinstance(part, str) and not _PLAIN_KEY.fullmatch(part):
            out += f"[{part!r}]"  # a user-supplied key with spaces, newlines, …
        else:
            out += ("." if out else "") + str(part)
    return out.replace("schema_", "schema")


def _explain(err: Mapping[str, Any]) -> str:
    kind = err.get("type", "")
    msg = str(err.get("msg", "invalid value"))
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if kind == "missing":
        return "missing required field"
    if kind == "extra_forbidden":
        return "unknown field (not part of schema gearframe/1)"
    if kind == "literal_error" and err.get("loc", ("",))[0] == "schema":
        return f"unsupported schema {err.get('input')!r}; expected {SCHEMA_VERSION!r}"
    inp = err.get("input")
    if kind not in ("missing",) and not isinstance(inp, (dict, list)) and repr(inp) not in msg:
        msg += f" (got {inp!r})"
    return msg


def _read(path_or_dict: str | os.PathLike | Mapping[str, Any]) -> tuple[dict[str, Any], str]:
    if isinstance(path_or_dict, Mapping):
        try:
            return copy.deepcopy(dict(path_or_dict)), "<dict>"
        except Exception as exc:  # a mapping that cannot be copied is still user input
            raise InputError(f"cannot read the model mapping: {exc}", "<dict>") from None
    if not isinstance(path_or_dict, (str, os.PathLike)):
        raise InputError(
            f"expected a model file path or a mapping, got {type(path_or_dict).__name__}", "<input>")
    path = Path(path_or_dict)
    src = path.name
    if not path.exists():
        raise InputError(f"file not found: {path}", src)
    if path.is_dir():
        raise InputError(f"is a directory, expected a .toml model file: {path}", src)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read file: {exc}", src) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"TOML syntax error: {exc}", src) from None
    return data, src


def load(path_or_dict: str | os.PathLike | Mapping[str, Any] | Model, source: str | None = None,
         base_dir: str | os.PathLike | None = None) -> Model:
    """Parse and validate a model file or mapping; every user error is an :class:`InputError`.

    Relative file references (a flank topography's ``file``) resolve against the model
    file's folder, or ``base_dir`` (default for a mapping: the working directory).
    """
    if isinstance(path_or_dict, Model):
        return path_or_dict
    if isinstance(path_or_dict, str) and "\n" not in path_or_dict and path_or_dict in catalog_names():
        path_or_dict = catalog_path(path_or_dict)
    raw, src = _read(path_or_dict)
    if base_dir is None and isinstance(path_or_dict, (str, os.PathLike)):
        base_dir = Path(path_or_dict).resolve().parent
    base_dir = str(base_dir) if base_dir is not None else None
    src = source or src
    if "schema" not in raw:
        raise InputError(f"missing field 'schema' (expected schema = {SCHEMA_VERSION!r})", f"{src}: schema")
    if raw.get("schema") != SCHEMA_VERSION:
        raise InputError(
            f"unsupported schema {raw.get('schema')!r}; this gearframe reads {SCHEMA_VERSION!r}", f"{src}: schema"
        )
    try:
        spec = ModelSpec.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = _loc_to_path(err["loc"])
        cause = (err.get("ctx") or {}).get("error")
        if isinstance(cause, InputError):  # raised by a model validator naming its sub-field
            sub = InputError(cause.message, cause.path).at(loc) if loc else cause
            raise InputError(cause.message, f"{src}: {sub.path}" if sub.path else src) from None
        raise InputError(_explain(err), f"{src}: {loc}" if loc else src) from None
    except InputError as exc:  # raised inside a validator without a location
        raise exc.at(src) from None
    except (TypeError, ValueError) as exc:
        raise InputError(str(exc), src) from None
    try:
        check_references(spec)
        from .checks import check_model

        check_model(spec, base_dir)
    except InputError as exc:
        raise exc.at(src) from None
    return Model(spec=spec, raw=raw, source=src, base_dir=base_dir)


def set_field(raw: dict[str, Any], path: str, value: Any, source: str = "") -> None:
    """Set ``raw[path] = value`` for a dotted/indexed field path like ``meshes[0].cells``."""
    import re

    tokens = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    if not tokens:
        raise InputError(f"invalid field path {path!r}", source)
    obj: Any = raw
    for k, tok in enumerate(tokens):
        last = k == len(tokens) - 1
        key: Any = int(tok[1:-1]) if tok.startswith("[") else tok
        where = f"{source}: {path}" if source else path
        if isinstance(key, int):
            if not isinstance(obj, list) or key >= len(obj):
                raise InputError(f"index {key} out of range in field path", where)
        elif not isinstance(obj, dict):
            raise InputError(f"cannot descend into {tok!r}", where)
        elif not last and key not in obj:
            raise InputError(f"no field {tok!r} in the model; {suggest(tok, obj)}", where)
        if last:
            obj[key] = value
        else:
            obj = obj[key]


def get_field(raw: Mapping[str, Any], path: str) -> Any:
    import re

    obj: Any = raw
    for tok in re.findall(r"[^.\[\]]+|\[\d+\]", path):
        obj = obj[int(tok[1:-1])] if tok.startswith("[") else obj[tok]
    return obj


def json_schema() -> dict[str, Any]:
    """JSON Schema of model files, for editors' autocompletion."""
    schema = ModelSpec.model_json_schema(by_alias=True, mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = "https://gearframe.org/schema/gearframe-1.json"
    return schema


#: the reference model files, shipped inside the package (``gearframe/catalog``; the repository's
#: top-level ``catalog`` links there), so that catalog names work from an installed wheel
CATALOG_DIR = Path(str(importlib.resources.files("gearframe") / "catalog"))


def catalog_names() -> list[str]:
    """Names of the reference model files shipped with gearframe (``gearframe/catalog``)."""
    if not CATALOG_DIR.is_dir():
        return []
    return sorted(p.stem for p in CATALOG_DIR.glob("*.toml"))


def catalog_path(name: str) -> Path:
    p = CATALOG_DIR / f"{name}.toml"
    if not p.exists():
        raise InputError(f"no catalog system {name!r}; {suggest(name, catalog_names())}", "catalog")
    return p
