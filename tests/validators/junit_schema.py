"""Validates a JUnit XML file against an XML schema (pip package: xmlschema).

usage: junit_schema.py SCHEMA.xsd REPORT.xml
Exit 0 when the report is valid; 1 with every violation on stderr otherwise.
"""
import sys

import xmlschema


def main() -> int:
    schema_path, report_path = sys.argv[1], sys.argv[2]
    schema = xmlschema.XMLSchema(schema_path)
    errors = list(schema.iter_errors(report_path))
    for e in errors:
        print(f"{report_path}: {e.path}: {e.reason}", file=sys.stderr)
    if errors:
        return 1
    print(f"{report_path}: valid against {schema_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
