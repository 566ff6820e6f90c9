//! Prints the static and linearised results of the seven reference cushions.
//! `cargo run --release --example reference_cushions`
use cushion::contact::{statics::solve_static, ContactSystem, LinearModel};
use cushion::io::defaults::reference_designs;

fn main() {
    let occ = cushion::io::defaults::reference_occupant();
    let lib = cushion::io::defaults::embedded_library();
    for d in reference_designs() {
        let sys = ContactSystem::new(&occ, &d, &lib).unwrap();
        let st = solve_static(&sys).unwrap();
        let r = st.report(&sys, 0.8);
        let lin = LinearModel::new(&sys, &st);
        let res = lin.contact_resonance(0.25, 20.0, 0.25).unwrap();
        let (fr, pk) = (res.peak_frequency_hz(), res.peak());
        println!(
            "{:20} sink {:6.2} mm  PMR {:.3} CV {:.3} contact {:2} peak {:6.2} N  res {:.2} Hz  peak dyn {:6.2} N/(m/s2) iters {}",
            d.name, r.sink_mm, r.pmr, r.cv, r.contact_columns, r.peak_n, fr, pk, st.iterations
        );
        println!(
            "   forces {:?}",
            r.column_forces_n
                .iter()
                .map(|f| (f * 100.0).round() / 100.0)
                .collect::<Vec<_>>()
        );
        println!(
            "   strain upper {:?} lower {:?} flags {:?}",
            r.max_strain_upper,
            r.max_strain_lower,
            r.flags.labels()
        );
    }
}
