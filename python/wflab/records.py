"""wflab's run records checked against their JSON Schemas (docs/schemas/): summary.json of a run
folder (run-summary.schema.json), results.json of a bench folder (bench-results.schema.json) and
results.json of a sweep folder (sweep-results.schema.json).

Validation uses the `jsonschema` package (Debian: python3-jsonschema, installed by
scripts/install_deps.sh). Without it (a plotting machine with only numpy and matplotlib) only the
schema version and the top-level keys the schema requires are checked, and check() says so once.
This module needs nothing of the compiled package (plots.py imports it directly).
"""

import json
import os
import sys

SCHEMA_FILES = {"run-summary": "run-summary.schema.json", "bench-results": "bench-results.schema.json",
                "sweep-results": "sweep-results.schema.json"}
_HERE = os.path.dirname(os.path.abspath(__file__))
# The package's copy (build/python/wflab/schemas, made by python/CMakeLists.txt), else the source tree's.
SCHEMA_DIRS = [os.path.join(_HERE, "schemas"), os.path.normpath(os.path.join(_HERE, "..", "..", "docs", "schemas"))]

_cache = {}
_warned = []


class RecordError(ValueError):
    """A file that is not a record of its schema: names the file, the key path and the problem."""


def schema(name):
    """The parsed schema `name` ("run-summary", "bench-results" or "sweep-results")."""
    if name not in _cache:
        for d in SCHEMA_DIRS:
            path = os.path.join(d, SCHEMA_FILES[name])
            if os.path.isfile(path):
                with open(path) as f:
                    _cache[name] = json.load(f)
                break
        else:
            raise FileNotFoundError(f"{SCHEMA_FILES[name]} not found in {', '.join(SCHEMA_DIRS)}")
    return _cache[name]


def _path(error_path):
    out = ""
    for p in error_path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(the document)"


def check(doc, name, source):
    """Raises RecordError unless `doc` is a record of schema `name`; `source` (the file) names it."""
    s = schema(name)
    version = s["properties"]["schema_version"]["const"]
    if not isinstance(doc, dict):
        raise RecordError(f"{source}: not a JSON object")
    if "schema_version" not in doc:
        raise RecordError(f"{source}: no schema_version (written by a wflab older than the typed run records, "
                          f"this one reads version {version}); rerun it")
    if doc["schema_version"] != version:
        raise RecordError(f"{source}: schema_version {doc['schema_version']!r}, this wflab reads version {version} "
                          f"only; rerun it with this wflab")
    try:
        import jsonschema
    except ImportError:
        if not _warned:
            _warned.append(True)
            print("records: jsonschema is not installed; only schema_version and the top-level keys are checked",
                  file=sys.stderr)
        missing = [k for k in s.get("required", []) if k not in doc]
        if missing:
            raise RecordError(f"{source}: missing {', '.join(missing)}")
        return
    validator = jsonschema.Draft202012Validator(s)
    errors = sorted(validator.iter_errors(doc), key=lambda e: list(e.absolute_path))
    if errors:
        e = errors[0]
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise RecordError(f"{source}: {_path(e.absolute_path)}: {e.message}{more}")


def read(path, name):
    """The checked record in file `path` (see check())."""
    with open(path) as f:
        try:
            doc = json.load(f)
        except ValueError as e:
            raise RecordError(f"{path} is not valid JSON ({e})") from None
    check(doc, name, path)
    return doc


RUN_COMPLETE_MARK = "summary.json"  # io::kRunCompleteMark: removed first when a run starts, written last


def read_run_folder(folder):
    """The checked summary.json of the complete run folder `folder` (a `wflab run`, a run of
    wflab.run_closed_loop(out=...), a sweep's scenario). Raises RecordError if the folder is
    not complete: no summary.json (its run was stopped, failed or is still going) or no
    timeseries.csv."""
    summary = os.path.join(folder, RUN_COMPLETE_MARK)
    if not os.path.isfile(summary):
        raise RecordError(f"{folder}: not a complete run folder (no {RUN_COMPLETE_MARK}: its run was stopped, failed "
                          f"or is still going; summary.json is written last)")
    if not os.path.isfile(os.path.join(folder, "timeseries.csv")):
        raise RecordError(f"{folder}: not a complete run folder (timeseries.csv is missing)")
    return read(summary, "run-summary")


def main(argv=None):
    """python3 records.py run-summary|bench-results|sweep-results FILE...: exit 0 if every file is a record."""
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) < 2 or argv[0] not in SCHEMA_FILES:
        print("usage: records.py run-summary|bench-results|sweep-results FILE...", file=sys.stderr)
        return 2
    bad = 0
    for f in argv[1:]:
        try:
            read(f, argv[0])
        except (RecordError, OSError) as e:
            print(e, file=sys.stderr)
            bad += 1
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
