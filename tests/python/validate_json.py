"""Validates JSON documents against a JSON Schema with the `jsonschema` package.

Exit status 0 when every document is valid; 2 when the module is missing (the caller decides
whether that is a failure); 1 otherwise, with the first error of each invalid document.

Usage: python3 validate_json.py SCHEMA.json DOCUMENT.json...
"""

import json
import sys

try:
    import jsonschema
except ImportError as e:
    print(f"missing module: {e.name}", file=sys.stderr)
    sys.exit(2)


def main(schema_path, documents):
    with open(schema_path) as f:
        schema = json.load(f)
    validator_class = jsonschema.validators.validator_for(schema)
    validator_class.check_schema(schema)
    validator = validator_class(schema)
    bad = 0
    for path in documents:
        with open(path) as f:
            document = json.load(f)
        error = jsonschema.exceptions.best_match(validator.iter_errors(document))
        if error is not None:
            bad += 1
            where = "/".join(str(p) for p in error.absolute_path)
            print(f"{path}: at /{where}: {error.message}", file=sys.stderr)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        sys.exit(1)
    main(sys.argv[1], sys.argv[2:])
