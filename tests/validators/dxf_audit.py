"""Audits a DXF file with ezdxf (pip package: ezdxf).

usage: dxf_audit.py DRAWING.dxf
Exit 0 when ezdxf reads the file without a warning, its audit finds no error
and makes no fix, $INSUNITS is 4 (millimetres), $MEASUREMENT is 1 (metric),
and $EXTMIN/$EXTMAX are the bounds of the modelspace: every LWPOLYLINE
vertex, every TEXT insertion point and the point a text height above it.
Exit 1 with every problem on stderr otherwise.
"""
import logging
import sys

import ezdxf


class Recorder(logging.Handler):
    """Keeps ezdxf's warnings (the repairs its loader makes while reading)."""

    def __init__(self):
        super().__init__(logging.WARNING)
        self.messages = []

    def emit(self, record):
        self.messages.append(record.getMessage())


def main() -> int:
    path = sys.argv[1]
    rec = Recorder()
    logging.getLogger("ezdxf").addHandler(rec)
    problems = []
    doc = ezdxf.readfile(path)
    problems += [f"while reading: {m}" for m in rec.messages]
    auditor = doc.audit()
    problems += [f"audit error: {e.message}" for e in auditor.errors]
    problems += [f"audit fix: {f.message}" for f in auditor.fixes]
    if doc.header.get("$INSUNITS") != 4:
        problems.append(f"$INSUNITS = {doc.header.get('$INSUNITS')}, not 4 (mm)")
    if doc.header.get("$MEASUREMENT") != 1:
        problems.append(f"$MEASUREMENT = {doc.header.get('$MEASUREMENT')}, not 1 (metric)")
    xs, ys = [], []
    for e in doc.modelspace():
        if e.dxftype() == "LWPOLYLINE":
            for x, y in e.get_points("xy"):
                xs.append(x)
                ys.append(y)
        elif e.dxftype() == "TEXT":
            x, y = e.dxf.insert.x, e.dxf.insert.y
            xs += [x, x]
            ys += [y, y + e.dxf.height]
    if not xs:
        problems.append("the modelspace holds no polyline or text")
    else:
        lo, hi = doc.header.get("$EXTMIN"), doc.header.get("$EXTMAX")
        want_lo, want_hi = (min(xs), min(ys)), (max(xs), max(ys))
        for name, got, want in [("$EXTMIN", lo, want_lo), ("$EXTMAX", hi, want_hi)]:
            if got is None or abs(got[0] - want[0]) > 1e-6 or abs(got[1] - want[1]) > 1e-6:
                problems.append(f"{name} = {got}, the drawing's bounds give {want}")
    for p in problems:
        print(f"{path}: {p}", file=sys.stderr)
    if problems:
        return 1
    print(f"{path}: clean under ezdxf {ezdxf.__version__} audit, mm, extents {lo} to {hi}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
