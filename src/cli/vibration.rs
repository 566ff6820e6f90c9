//! `cushion vibration RECORD.csv [--seat-axes z|x,y,z] [--floor FLOOR.csv]
//! [--json FILE|-] [--plot DIR]`: the ISO 2631-1 evaluation of a measured
//! seat acceleration record ([`cushion::comfort::record`]).

use super::common::check_range;
use super::output::{Console, OutputTarget};
use anyhow::Context;
use cushion::comfort::record::{evaluate, RecordEvaluation, RecordOptions, SeatAxis};
use cushion::io::record_csv::load_record_csv;
use cushion::report::measure_plots::vibration_plots;
use std::path::PathBuf;

/// Arguments of `cushion vibration`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Seat acceleration record: t_s plus any of ax_ms2, ay_ms2, az_ms2 (uniform sampling above 200 Hz).
    pub record: PathBuf,
    /// Seat axes to evaluate, comma-separated (default: every axis in the record).
    #[arg(long = "seat-axes", value_name = "z|x,y,z", value_delimiter = ',')]
    pub seat_axes: Vec<String>,
    /// Floor (seat-base) record of the same sampling: adds SEAT and the transmissibility H1 with coherence.
    #[arg(long, value_name = "FLOOR.csv")]
    pub floor: Option<PathBuf>,
    /// Start of the analysis window (s) (default 0: the whole record).
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub settle: f64,
    /// Welch segment length of the transmissibility (s).
    #[arg(
        long = "welch-segment",
        value_name = "S",
        default_value_t = 8.0,
        allow_negative_numbers = true
    )]
    pub welch_segment: f64,
    /// With --floor: write the transmissibility of the first seat axis as
    /// f_hz,modulus,phase_deg,coherence CSV (the input of `cushion calibrate`; - for standard output).
    #[arg(
        long = "write-transmissibility",
        value_name = "FILE.csv",
        requires = "floor"
    )]
    pub write_transmissibility: Option<OutputTarget>,
    /// Write the JSON report here (- for standard output).
    #[arg(long, value_name = "FILE")]
    pub json: Option<OutputTarget>,
    /// Write weighted_AXIS.svg (and transmissibility_AXIS.svg with --floor) into this directory.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<OutputTarget>,
}

fn text(file: &str, ev: &RecordEvaluation) -> String {
    let mut s = format!(
        "ISO 2631-1 evaluation of {file}: {:.3} s at {:.1} Hz (window from {:.3} s)\n",
        ev.duration_s, ev.sample_rate_hz, ev.settle_s
    );
    s += "  axis weighting  a_w m/s²  k_h·a_w   MTVV lin  MTVV exp  VDV m/s^1.75  crest  MTVV/a_w  VDV/(a_w T^¼)\n";
    for a in &ev.axes {
        s += &format!(
            "  {:<4} {:<9} {:<9.4} {:<9.4} {:<9.4} {:<9.4} {:<13.4} {:<6.2} {:<9.3} {:.3}{}\n",
            a.axis.name(),
            a.weighting,
            a.weighted_rms_ms2,
            a.health_ms2,
            a.mtvv_linear_ms2,
            a.mtvv_exponential_ms2,
            a.vdv_ms175,
            a.crest_factor,
            a.mtvv_ratio,
            a.vdv_ratio,
            if a.basic_method_sufficient {
                ""
            } else {
                "  (basic method not sufficient)"
            }
        );
    }
    s += &format!(
        "  vector sum: health {:.4} m/s², comfort {:.4} m/s²\n",
        ev.vector_sum_health_ms2, ev.vector_sum_comfort_ms2
    );
    if !ev.basic_method_sufficient {
        s += "  note: crest factor > 9, MTVV/a_w > 1.5 or VDV/(a_w T^¼) > 1.75 on some axis: report MTVV and VDV as well as a_w (ISO 2631-1 §6.3)\n";
    }
    if let Some(fl) = &ev.floor {
        for f in fl {
            let peak = f
                .transmissibility
                .iter()
                .max_by(|a, b| a.modulus.total_cmp(&b.modulus));
            s += &format!(
                "  floor axis {}: a_w,floor {:.4} m/s², SEAT {:.2} %{}\n",
                f.axis.name(),
                f.floor_weighted_rms_ms2,
                f.seat_percent,
                peak.map(|p| format!(
                    ", |H1| peak {:.3} at {:.2} Hz (coherence {:.3})",
                    p.modulus, p.f_hz, p.coherence
                ))
                .unwrap_or_default()
            );
        }
    }
    s
}

/// Runs `cushion vibration`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let console = Console::new(&[
        ("--json", args.json.as_ref()),
        (
            "--write-transmissibility",
            args.write_transmissibility.as_ref(),
        ),
    ])?;
    let plot_dir = args.plot.as_ref().map(|d| d.dir("--plot")).transpose()?;
    let file = args.record.display().to_string();
    let seat = load_record_csv(&args.record)?;
    let fs = 1.0 / seat.dt_s;
    if fs <= 2.0 * cushion::comfort::weighting::F2_HZ {
        anyhow::bail!("{file}: field 't_s': sample rate {fs:.3} Hz is too low for the digital weighting: it must exceed 200 Hz (twice f2)");
    }
    let axes: Vec<SeatAxis> = if args.seat_axes.is_empty() {
        seat.channels.iter().map(|c| c.0).collect()
    } else {
        let mut v = Vec::new();
        for s in &args.seat_axes {
            let a = SeatAxis::parse(s).context("--seat-axes")?;
            if seat.channel(a).is_none() {
                anyhow::bail!(
                    "--seat-axes: {file} has no {} column for axis {}",
                    a.column(),
                    a.name()
                );
            }
            if !v.contains(&a) {
                v.push(a);
            }
        }
        v
    };
    let floor = match &args.floor {
        Some(p) => {
            let f = load_record_csv(p)?;
            for &a in &axes {
                if f.channel(a).is_none() {
                    anyhow::bail!(
                        "{}: field 'header': no {} column for axis {} of the seat record",
                        p.display(),
                        a.column(),
                        a.name()
                    );
                }
            }
            if (f.dt_s - seat.dt_s).abs() > 1e-6 * seat.dt_s || f.len() != seat.len() {
                anyhow::bail!(
                    "{}: field 't_s': {} samples every {} s; the seat record {file} has {} every {} s (they must match)",
                    p.display(),
                    f.len(),
                    f.dt_s,
                    seat.len(),
                    seat.dt_s
                );
            }
            Some(f)
        }
        None => None,
    };
    if !(args.welch_segment.is_finite() && args.welch_segment > 0.0) {
        anyhow::bail!("--welch-segment: {} s must be positive", args.welch_segment);
    }
    // The analysis window needs 16 samples after the settling time.
    let max_settle_s = (seat.len().saturating_sub(16)) as f64 * seat.dt_s;
    check_range("--settle", args.settle, 0.0, max_settle_s, true, "s").map_err(|e| {
        anyhow::anyhow!(
            "{e}: the record {file} lasts {:.3} s ({} samples) and the analysis window needs at least 16 samples after the settling time",
            seat.len() as f64 * seat.dt_s,
            seat.len()
        )
    })?;
    let opts = RecordOptions {
        settle_s: args.settle,
        welch_segment_s: args.welch_segment,
        ..Default::default()
    };
    let ev = evaluate(&seat, &axes, floor.as_ref(), &opts).with_context(|| file.clone())?;
    console.print(&text(&file, &ev))?;
    if let (Some(p), Some(fl)) = (&args.write_transmissibility, &ev.floor) {
        let mut s = String::from("f_hz,modulus,phase_deg,coherence\n");
        for t in &fl[0].transmissibility {
            s += &format!("{},{},{},{}\n", t.f_hz, t.modulus, t.phase_deg, t.coherence);
        }
        p.write_csv("--write-transmissibility", &s)?;
        p.note_written();
    }
    if let Some(p) = &args.json {
        let mut v = serde_json::to_value(&ev)?;
        v["record"] = serde_json::Value::String(file.clone());
        if let Some(f) = &args.floor {
            v["floor_record"] = serde_json::Value::String(f.display().to_string());
        }
        p.write_json("--json", &v)?;
        p.note_written();
    }
    if let Some(dir) = plot_dir {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("{}: cannot create directory", dir.display()))?;
        for f in vibration_plots(dir, &ev)? {
            eprintln!("wrote {}", f.display());
        }
    }
    Ok(())
}
