use cushion::contact::statics::solve_static;
use cushion::contact::LinearModel;
use cushion::io::defaults::*;
use cushion::surface::system::*;
use cushion::surface::*;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (shape, mut grid) = reference_surface_shape();
    let p: f64 = args[1].parse::<f64>().unwrap() * 1e-3;
    grid.lateral_pitch_m = p;
    grid.fore_aft_pitch_m = p;
    grid.columns = (0.240 / p).round() as usize;
    grid.rows = (0.456 / p).round() as usize;
    if args[0] == "cal" {
        println!(
            "{:?}",
            shape.calibrate_thigh_clearance(grid, 0.6, 0.0, 0.02)
        );
        return;
    }
    let surf = shape.on(grid).unwrap();
    let mut d = reference_surface_design(&args[0]).unwrap();
    if d.grid != grid {
        d = SurfaceDesign::extruded(
            &reference_design(args[0].trim_start_matches("surface-")).unwrap(),
            grid,
            0.012,
        );
    }
    let sys = surface_system(&surf, &d, &embedded_library()).unwrap();
    let t = std::time::Instant::now();
    let st = solve_static(&sys).unwrap();
    let el = t.elapsed();
    let share = strip_band_share(&surf, &st.column_forces_n, 0.048);
    let lm = LinearModel::new(&sys, &st);
    let t2 = std::time::Instant::now();
    let sw = lm.sweep(0.25, 20.0, 0.25).unwrap();
    let el2 = t2.elapsed();
    let m = pressure_map(&surf, &st.column_forces_n)
        .measures(surf.thigh_from_m)
        .unwrap();
    println!(
        "cols {} sink {:.3} mm share {:.4} res {:?} peak@{} static {:?} linear {:?}",
        sys.n_columns(),
        -st.x2_m * 1e3,
        share,
        sw.resonance_hz,
        sw.peak_frequency_hz,
        el,
        el2
    );
    println!("{:?}", m);
    for i in [131usize, 200] {
        let col = &sys.columns[i];
        let t = cushion::contact::elements::tissue_force(col, st.tissue_compression_m[i], 0.0);
        print!(
            "col {i} F {:.4} N tissue k {:.1} c {:.1} δ {:.5} D {:.5}",
            st.column_forces_n[i],
            t.stiffness_n_per_m,
            t.damping_ns_per_m,
            st.tissue_compression_m[i],
            col.clearance_m
        );
        for (j, p) in col.pieces().iter().enumerate() {
            let e = cushion::contact::elements::foam_force(
                &sys,
                col,
                p,
                st.piece_strain[i][j] * p.thickness_m,
                0.0,
            );
            print!(
                " | piece {j} ε {:.4} k {:.1} c {:.2} m {:.5} L {:.4}",
                st.piece_strain[i][j],
                e.stiffness_n_per_m,
                e.damping_ns_per_m,
                p.mass_kg,
                p.thickness_m
            );
        }
        println!();
    }
    for (f, row) in sw
        .frequencies_hz
        .iter()
        .zip(&sw.column_amplitude_n_per_ms2)
        .step_by(4)
    {
        let (i, mx) = row
            .iter()
            .enumerate()
            .fold((0, 0.0), |b, (i, &a)| if a > b.1 { (i, a) } else { b });
        let tot: f64 = lm.response(*f).total_force().norm();
        println!(
            "{f} {mx:.4} col {i} cell {:?} total {tot:.3}",
            surf.grid.row_column(surf.cell_of_column[i])
        );
    }
}
#[allow(dead_code)]
fn unused() {}
