//! The DXF drawings under `ezdxf`'s audit (`tests/validators/dxf_audit.py`):
//! read without a repair, audited without an error or a fix, in millimetres,
//! with the extents of the drawing's geometry.

use cushion::io::defaults::{embedded_library, reference_design, reference_occupant};
use cushion::report::cutting_list::{cutting_list, CuttingSpec};
use cushion::report::dxf_drawing::{design_drawing, drawing_to_string};

#[test]
fn reference_drawings_are_clean_under_the_ezdxf_audit() {
    let Some(py) = crate::util::validators("DXF drawings under the ezdxf audit") else {
        return;
    };
    let occ = reference_occupant();
    let lib = embedded_library();
    let dir = tempfile::tempdir().unwrap();
    for name in ["shaped-3mat", "flat-3mat", "shaped-2mat"] {
        let d = reference_design(name).unwrap();
        let spec = CuttingSpec::default();
        let blocks = cutting_list(&d, &occ, &lib, &[], &spec).unwrap();
        let text = drawing_to_string(&design_drawing(&d, &occ, &blocks, &spec)).unwrap();
        let p = dir.path().join(format!("{name}.dxf"));
        std::fs::write(&p, text).unwrap();
        crate::util::run_validator(&py, "dxf_audit.py", &[p.as_os_str()]);
    }
}
