//! Times the static solve of the reference cushions (quick look; benches/contact.rs is the benchmark).
use cushion::contact::{statics::solve_static, ContactSystem};
use cushion::io::defaults::reference_designs;
use std::time::Instant;

fn main() {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    for d in reference_designs() {
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let n = 2000;
        let t = Instant::now();
        let mut it = 0;
        for _ in 0..n {
            it = std::hint::black_box(solve_static(&sys).unwrap()).iterations;
        }
        println!(
            "{:20} {:8.2} us  outer iterations {}",
            d.name,
            t.elapsed().as_secs_f64() / n as f64 * 1e6,
            it
        );
    }
}
