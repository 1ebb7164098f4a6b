"""Model files: schema, validation, loading."""

from .load import Model, catalog_names, catalog_path, get_field, json_schema, load, set_field
from .schema import SCHEMA_VERSION, ModelSpec

__all__ = ["Model", "ModelSpec", "SCHEMA_VERSION", "load", "json_schema", "catalog_names", "catalog_path",
           "get_field", "set_field"]
