use cushion::contact::{statics::solve_static, ContactSystem};
use cushion::io::design_file::reference_design;
use cushion::materials::MaterialLibrary;
use cushion::occupant::Occupant;
#[test]
fn timing_scratch() {
    let occ = Occupant::reference();
    let lib = MaterialLibrary::embedded();
    for name in ["shaped-3mat", "flat-2mat", "flat-homogeneous"] {
    let d = reference_design(name).unwrap();
    let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
    let t = std::time::Instant::now();
    let n = 20000;
    let mut s = 0.0;
    for _ in 0..n { s += solve_static(&sys).unwrap().x2_m; }
    println!("{name} {:.2} us per solve {s}", t.elapsed().as_secs_f64() / n as f64 * 1e6);
    }
}
